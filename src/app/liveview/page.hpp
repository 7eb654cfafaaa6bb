#pragma once
// The live view's one page: self-contained (no external resources), it
// shows the stream and draws the rest from status.json.

#include <string_view>

namespace firetrack::app::liveview {

std::string_view page_html();

}  // namespace firetrack::app::liveview
