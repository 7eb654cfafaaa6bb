#include "binary_morphology.hpp"

#include <algorithm>
#include <cstdint>

namespace firetrack::vision {

namespace {

// Separable: a horizontal pass into scratch, then a vertical pass.
template <typename Pick>
void filter_3x3(const cv::Mat& source, cv::Mat& destination, cv::Mat& scratch, Pick pick) {
  CV_Assert(source.type() == CV_8UC1);
  scratch.create(source.size(), CV_8UC1);
  destination.create(source.size(), CV_8UC1);
  const int rows = source.rows;
  const int columns = source.cols;
  for (int row = 0; row < rows; ++row) {
    const std::uint8_t* in = source.ptr<std::uint8_t>(row);
    std::uint8_t* out = scratch.ptr<std::uint8_t>(row);
    if (columns == 1) {
      out[0] = in[0];
      continue;
    }
    out[0] = pick(in[0], in[1]);
    // Branch-free interior, so that the compiler vectorises it.
    for (int column = 1; column + 1 < columns; ++column) {
      out[column] = pick(pick(in[column - 1], in[column]), in[column + 1]);
    }
    out[columns - 1] = pick(in[columns - 2], in[columns - 1]);
  }
  for (int row = 0; row < rows; ++row) {
    const std::uint8_t* above = scratch.ptr<std::uint8_t>(std::max(0, row - 1));
    const std::uint8_t* middle = scratch.ptr<std::uint8_t>(row);
    const std::uint8_t* below = scratch.ptr<std::uint8_t>(std::min(rows - 1, row + 1));
    std::uint8_t* out = destination.ptr<std::uint8_t>(row);
    for (int column = 0; column < columns; ++column) {
      out[column] = pick(pick(above[column], middle[column]), below[column]);
    }
  }
}

}  // namespace

void dilate_3x3(const cv::Mat& source, cv::Mat& destination, cv::Mat& scratch) {
  filter_3x3(source, destination, scratch,
             [](std::uint8_t a, std::uint8_t b) { return std::max(a, b); });
}

void erode_3x3(const cv::Mat& source, cv::Mat& destination, cv::Mat& scratch) {
  filter_3x3(source, destination, scratch,
             [](std::uint8_t a, std::uint8_t b) { return std::min(a, b); });
}

}  // namespace firetrack::vision
