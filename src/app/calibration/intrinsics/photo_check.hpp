#pragma once
// Inside the intrinsics library: one photo's checks (size, board, blur) and
// the number formatting the reasons and the fragment share.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "firetrack/app/calibration/intrinsics.hpp"

namespace firetrack::app::calibration {

// `value` with `decimals` digits after the point.
std::string fixed_text(double value, int decimals);

// Judges one photo against the size the others share; fills `corners`
// (refined to sub-pixel) where it is usable, else leaves them empty.
ImageReport judge_photo(const NamedImage& input, const cv::Size& expected_size,
                        const IntrinsicsOptions& options, std::vector<cv::Point2f>& corners);

}  // namespace firetrack::app::calibration
