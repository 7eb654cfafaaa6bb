#pragma once
// 3x3 dilation and erosion of 8-bit masks into caller-owned buffers.
// OpenCV's morphologyEx builds a filter engine on every call (18 heap
// allocations each, measured with OpenCV 4.6); the detectors run these per
// frame and must not allocate once warm. Out-of-image neighbours are
// ignored, as OpenCV's default border does for erosion and dilation.

#include <opencv2/core.hpp>

namespace firetrack::vision {

void dilate_3x3(const cv::Mat& source, cv::Mat& destination, cv::Mat& scratch);
void erode_3x3(const cv::Mat& source, cv::Mat& destination, cv::Mat& scratch);

}  // namespace firetrack::vision
