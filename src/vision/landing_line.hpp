#pragma once
// The coherent jet once traced: eq 13's least-squares line through its
// points, and its own width and contrast over the ground. Internal to the
// landing detector.

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "landing_trace.hpp"

namespace firetrack::vision::detail {

// Eq 13: least squares cross = a0 + a1 * scan over points[0 .. count), in
// the scan's coordinates (for a jet scanned by rows, u = a0 + a1 v): the
// fit stays well conditioned for a jet in any image direction. False,
// leaving a0 and a1 as they were, with fewer than 8 points or a degenerate
// system.
bool fit_trace_line(const std::vector<cv::Point2d>& points, std::size_t count, bool by_rows,
                    double& a0, double& a1);

// The line's direction in the image, away from the nozzle.
cv::Point2d line_direction(const TracePlan& plan, double a1);

struct CoherentJet {
  double width_px = 0.0;       // across the jet (the scan crosses it obliquely), at least 1.5
  double contrast_grey = 0.0;  // the grey at M_i over the local ground
};

// Over the trace's first count steps: the width's width_quantile (the
// median by default) and the contrast's median; buffers.sorted is the
// scratch.
CoherentJet measure_coherent_jet(TraceBuffers& buffers, std::size_t count, double a1,
                                 double width_quantile = 0.5);

}  // namespace firetrack::vision::detail
