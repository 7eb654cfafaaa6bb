#pragma once
// The live view's one secret: where a token is configured, every request
// must carry it, as ?token=... or as "Authorization: Bearer ...".

#include <optional>
#include <string>
#include <string_view>

namespace firetrack::app::liveview {

// True where `given` equals `expected`. The time taken depends on the
// length of `given` only, never on where the two differ, so that the
// token cannot be guessed a character at a time.
bool same_token(std::string_view given, std::string_view expected);

// The token of an "Authorization" header's value ("Bearer <token>", the
// scheme in any case); nullopt for any other scheme.
std::optional<std::string_view> bearer_token(std::string_view authorization);

}  // namespace firetrack::app::liveview
