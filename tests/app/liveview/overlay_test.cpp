// The live view's overlay by itself: what draw_overlay puts on a uniform
// frame, where, and in which colour, found by comparing pixels against the
// same copy drawn without its detections.

#include "overlay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "firetrack/app/records/snapshot_marks.hpp"

namespace firetrack::app::liveview {
namespace {

namespace colours = records::colours;

// 480 lines: scale 1, so lines are 2 px and the landing disc has radius 8.
constexpr int kRows = 480;
constexpr int kCols = 640;
// A grey none of the marks is drawn in, and the caption's black is not.
constexpr int kBackground = 100;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

CycleCopy ir_copy(int rows = kRows, int cols = kCols) {
  CycleCopy copy;
  copy.has_frame = true;
  copy.pixels = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(kBackground));
  copy.frame_sequence = 41;
  copy.frame_filter = hal::FilterPosition::ir_in;
  copy.status.state = control::SupervisorState::scan;
  return copy;
}

CycleCopy visible_copy(int rows = kRows, int cols = kCols) {
  CycleCopy copy;
  copy.has_frame = true;
  copy.pixels = cv::Mat(rows, cols, CV_8UC3, cv::Scalar::all(kBackground));
  copy.frame_sequence = 42;
  copy.frame_filter = hal::FilterPosition::visible;
  copy.status.state = control::SupervisorState::spray_track;
  return copy;
}

// The same copy with nothing detected: only the frame and the caption.
CycleCopy without_detections(CycleCopy copy) {
  copy.flames.clear();
  copy.jet_found = false;
  copy.jet_points.clear();
  copy.splash_radius_px = 0.0;
  copy.predicted_nozzle_px.reset();
  return copy;
}

cv::Mat drawn(const CycleCopy& copy) {
  cv::Mat canvas;
  draw_overlay(copy, canvas);
  return canvas;
}

cv::Mat as_bgr(const cv::Mat& pixels) {
  cv::Mat bgr;
  if (pixels.channels() == 1) {
    cv::cvtColor(pixels, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = pixels.clone();
  }
  return bgr;
}

// Every pixel where two canvases differ.
std::vector<cv::Point> differences(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  // A difference in any channel, however small, counts.
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat any = channels[0] > 0;
  for (std::size_t c = 1; c < channels.size(); ++c) any |= channels[c] > 0;
  std::vector<cv::Point> points;
  if (cv::countNonZero(any) > 0) cv::findNonZero(any, points);
  return points;
}

// Within `tolerance` of `colour` in every channel: anti-aliased lines blend
// their edges into the background, their middles keep the colour.
bool has_colour(const cv::Vec3b& pixel, const cv::Scalar& colour, int tolerance) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(pixel[c] - static_cast<int>(colour[c])) > tolerance) return false;
  }
  return true;
}

// Some pixel within `radius` (a square) of `at` shows `colour`.
bool shows(const cv::Mat& canvas, cv::Point at, const cv::Scalar& colour, int radius = 0,
           int tolerance = 40) {
  for (int y = at.y - radius; y <= at.y + radius; ++y) {
    for (int x = at.x - radius; x <= at.x + radius; ++x) {
      if (x < 0 || y < 0 || x >= canvas.cols || y >= canvas.rows) continue;
      if (has_colour(canvas.at<cv::Vec3b>(y, x), colour, tolerance)) return true;
    }
  }
  return false;
}

// The caption's black box at the top left: black along the first row and
// the first column as far as it reaches (the background is grey).
cv::Rect caption_box(const cv::Mat& canvas) {
  const cv::Vec3b black(0, 0, 0);
  int width = 0;
  while (width < canvas.cols && canvas.at<cv::Vec3b>(0, width) == black) ++width;
  int height = 0;
  while (height < canvas.rows && canvas.at<cv::Vec3b>(height, 0) == black) ++height;
  return {0, 0, width, height};
}

// How far (in whole pixels, the larger of x and y) `point` is from the
// outline cv::rectangle draws for `box`, from tl() to br() - (1, 1).
int outline_distance(const cv::Rect& box, cv::Point point) {
  const int x0 = box.x;
  const int y0 = box.y;
  const int x1 = box.x + box.width - 1;
  const int y1 = box.y + box.height - 1;
  const bool inside = point.x >= x0 && point.x <= x1 && point.y >= y0 && point.y <= y1;
  if (inside) {
    return std::min({point.x - x0, x1 - point.x, point.y - y0, y1 - point.y});
  }
  const int dx = std::max({x0 - point.x, 0, point.x - x1});
  const int dy = std::max({y0 - point.y, 0, point.y - y1});
  return std::max(dx, dy);
}

int chebyshev(cv::Point a, cv::Point b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y));
}

double segment_distance(cv::Point2d a, cv::Point2d b, cv::Point2d p) {
  const cv::Point2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
  return cv::norm(p - (a + t * ab));
}

cv::Point rounded(const cv::Point2d& point) {
  return {static_cast<int>(std::lround(point.x)), static_cast<int>(std::lround(point.y))};
}

// Differences from `plain` are allowed only where `allowed` says; the
// first few strays are named.
void expect_only_where(const cv::Mat& canvas, const cv::Mat& plain,
                       const std::function<bool(cv::Point)>& allowed) {
  int strays = 0;
  for (const cv::Point& point : differences(canvas, plain)) {
    if (allowed(point)) continue;
    if (++strays <= 5) ADD_FAILURE() << "stray mark at " << point;
  }
  EXPECT_EQ(strays, 0);
}

// --- IR frames: the flame candidates ---------------------------------------

TEST(Overlay, FlameBoxOutlineAndBaseMarkAreDrawnInFireColourAndNowhereElse) {
  CycleCopy copy = ir_copy();
  const cv::Rect box(300, 250, 80, 60);
  const cv::Point2d base(340, 309);  // the middle of the bottom edge
  copy.flames.push_back({box, base});
  const cv::Mat canvas = drawn(copy);
  const cv::Mat plain = drawn(without_detections(copy));

  // The outline itself is drawn, all the way round, in the exact colour
  // (rectangles are not anti-aliased).
  for (int x = box.x; x < box.br().x; ++x) {
    EXPECT_TRUE(shows(canvas, {x, box.y}, colours::fire, 0, 0)) << "top " << x;
    EXPECT_TRUE(shows(canvas, {x, box.br().y - 1}, colours::fire, 0, 0)) << "bottom " << x;
  }
  for (int y = box.y; y < box.br().y; ++y) {
    EXPECT_TRUE(shows(canvas, {box.x, y}, colours::fire, 0, 0)) << "left " << y;
    EXPECT_TRUE(shows(canvas, {box.br().x - 1, y}, colours::fire, 0, 0)) << "right " << y;
  }
  // The base's tilted cross: its centre and its diagonal arms, below the
  // bottom edge where only the cross reaches.
  EXPECT_TRUE(shows(canvas, rounded(base), colours::fire, 0, 0));
  EXPECT_TRUE(shows(canvas, rounded(base) + cv::Point(-3, 3), colours::fire, 1, 0));
  EXPECT_TRUE(shows(canvas, rounded(base) + cv::Point(3, 3), colours::fire, 1, 0));
  // An outline, not a filled box: the inside keeps the frame.
  EXPECT_EQ(canvas.at<cv::Vec3b>(280, 340), cv::Vec3b::all(kBackground));

  // Nothing but the 2 px outline and the 10 px cross (5 px arms plus the
  // line's width) differs from the same copy drawn without the flame.
  expect_only_where(canvas, plain, [&](cv::Point p) {
    return outline_distance(box, p) <= 2 || chebyshev(p, rounded(base)) <= 7;
  });
}

TEST(Overlay, EveryFlameIsBoxedAndAFlameWithoutABaseGetsNoCross) {
  CycleCopy copy = ir_copy();
  const cv::Rect first(100, 300, 40, 40);
  const cv::Rect second(400, 200, 60, 90);
  // Only x is missing: a cross drawn anyway would show at some x on the
  // bottom edge's line, not under the caption.
  copy.flames.push_back({first, cv::Point2d(kNaN, 339)});
  copy.flames.push_back({second, cv::Point2d(430, 289)});
  const cv::Mat canvas = drawn(copy);
  const cv::Mat plain = drawn(without_detections(copy));

  for (const cv::Rect& box : {first, second}) {
    EXPECT_TRUE(shows(canvas, box.tl(), colours::fire, 0, 0));
    EXPECT_TRUE(shows(canvas, box.br() - cv::Point(1, 1), colours::fire, 0, 0));
  }
  // The first flame's marks stay on its outline: no cross anywhere.
  expect_only_where(canvas, plain, [&](cv::Point p) {
    return outline_distance(first, p) <= 2 || outline_distance(second, p) <= 2 ||
           chebyshev(p, {430, 289}) <= 7;
  });
}

TEST(Overlay, LinesGetThickerOnLargerFrames) {
  // The top edge's thickness, counted down the box's middle column.
  const auto edge_thickness = [](int rows, int cols) {
    CycleCopy copy = ir_copy(rows, cols);
    const cv::Rect box(cols / 2, rows / 2, 100, 100);
    copy.flames.push_back({box, cv::Point2d(kNaN, kNaN)});
    const cv::Mat canvas = drawn(copy);
    int thickness = 0;
    for (int y = box.y - 10; y <= box.y + 10; ++y) {
      thickness += shows(canvas, {box.x + 50, y}, colours::fire, 0, 0) ? 1 : 0;
    }
    return thickness;
  };
  const int at_480 = edge_thickness(480, 640);
  const int at_960 = edge_thickness(960, 1280);
  EXPECT_GE(at_480, 2);
  EXPECT_GE(at_960, 2 * at_480 - 1);
}

// --- Visible frames: the jet, its landing point, the splash, the nozzle ----

// A jet's points as the fit returns them, nozzle first: a parabola sagging
// upwards (towards smaller y) between the nozzle and the landing point,
// kept below the caption.
std::vector<cv::Point2d> jet_path(cv::Point2d nozzle, cv::Point2d landing, int count) {
  std::vector<cv::Point2d> points;
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / (count - 1);
    const cv::Point2d straight = nozzle + t * (landing - nozzle);
    points.emplace_back(straight.x, straight.y - 600.0 * t * (1.0 - t));
  }
  return points;
}

struct JetScene {
  CycleCopy copy = visible_copy();
  cv::Point2d nozzle{80, 420};
  cv::Point2d landing{520, 380};
  cv::Point2d predicted_nozzle{200, 440};
  double splash_radius = 30.0;

  JetScene() {
    copy.jet_found = true;
    copy.jet_points = jet_path(nozzle, landing, 23);
    copy.landing_px = landing;
    copy.splash_centre_px = landing;
    copy.splash_radius_px = splash_radius;
    copy.predicted_nozzle_px = predicted_nozzle;
  }
};

TEST(Overlay, JetPathIsDrawnAlongTheFittedPoints) {
  const JetScene scene;
  const cv::Mat canvas = drawn(scene.copy);
  const cv::Mat plain = drawn(without_detections(scene.copy));
  const std::vector<cv::Point2d>& points = scene.copy.jet_points;
  // Away from the nozzle and the landing marks: the fitted points and the
  // middles of the segments between them show the jet's colour, where the
  // plain frame does not.
  for (std::size_t i = 2; i + 3 < points.size(); ++i) {
    const cv::Point2d middle = 0.5 * (points[i] + points[i + 1]);
    for (const cv::Point2d& sample : {points[i], middle}) {
      EXPECT_TRUE(shows(canvas, rounded(sample), colours::water, 1)) << sample;
      EXPECT_FALSE(shows(plain, rounded(sample), colours::water, 1)) << sample;
    }
  }
  // Beside the path (20 px below the vertex of the parabola) stays plain.
  const cv::Point2d top = points[points.size() / 2];
  EXPECT_EQ(canvas.at<cv::Vec3b>(rounded(top) + cv::Point(0, 20)), cv::Vec3b::all(kBackground));
}

TEST(Overlay, FoundLandingPointIsAFilledDiscAtTheLandingPixel) {
  const JetScene scene;
  const cv::Mat canvas = drawn(scene.copy);
  const cv::Mat plain = drawn(without_detections(scene.copy));
  const cv::Point landing = rounded(scene.landing);
  // The disc (radius 8) is filled: every pixel within 6 px of the landing
  // point has the jet's colour, where the plain frame has the background.
  for (int dy = -6; dy <= 6; ++dy) {
    for (int dx = -6; dx <= 6; ++dx) {
      if (dx * dx + dy * dy > 36) continue;
      const cv::Point p = landing + cv::Point(dx, dy);
      EXPECT_TRUE(shows(canvas, p, colours::water, 0, 10)) << p;
      EXPECT_EQ(plain.at<cv::Vec3b>(p), cv::Vec3b::all(kBackground)) << p;
    }
  }
  // And no further than the disc's edge: 12 px off, between the disc and
  // the splash ring (radius 30), the frame shows, on the side away from the
  // arriving jet.
  for (const cv::Point offset : {cv::Point(12, 0), cv::Point(0, 12), cv::Point(9, 9)}) {
    EXPECT_EQ(canvas.at<cv::Vec3b>(landing + offset), cv::Vec3b::all(kBackground)) << offset;
  }
}

TEST(Overlay, LandingCandidateWithoutAFoundJetIsARingNotADisc) {
  CycleCopy copy = visible_copy();
  copy.jet_found = false;
  // The best candidate's points, away from the landing point.
  copy.jet_points = {{100, 300}, {120, 290}, {140, 285}};
  copy.landing_px = {400, 300};
  const cv::Mat canvas = drawn(copy);
  EXPECT_EQ(canvas.at<cv::Vec3b>(300, 400), cv::Vec3b::all(kBackground)) << "the ring's middle";
  for (const cv::Point offset :
       {cv::Point(8, 0), cv::Point(-8, 0), cv::Point(0, 8), cv::Point(0, -8)}) {
    EXPECT_TRUE(shows(canvas, cv::Point(400, 300) + offset, colours::water, 1)) << offset;
  }
}

TEST(Overlay, SplashRingAndPredictedNozzleAreDrawnWhereTheCopySays) {
  const JetScene scene;
  const cv::Mat canvas = drawn(scene.copy);
  const cv::Point centre = rounded(scene.landing);
  const int r = static_cast<int>(scene.splash_radius);
  // On the ring (1 px, anti-aliased), on the sides away from the jet.
  for (const cv::Point offset : {cv::Point(r, 0), cv::Point(0, r), cv::Point(-r, 0)}) {
    EXPECT_TRUE(shows(canvas, centre + offset, colours::water, 1, 60)) << offset;
  }
  // The ring is not filled: half way out is the frame.
  EXPECT_EQ(canvas.at<cv::Vec3b>(centre + cv::Point(r / 2 + 4, r / 2)),
            cv::Vec3b::all(kBackground));

  // The predicted nozzle's upright cross (14 px) in the estimate colour.
  const cv::Point nozzle = rounded(scene.predicted_nozzle);
  EXPECT_TRUE(shows(canvas, nozzle, colours::estimate, 0, 0));
  for (const cv::Point offset :
       {cv::Point(5, 0), cv::Point(-5, 0), cv::Point(0, 5), cv::Point(0, -5)}) {
    EXPECT_TRUE(shows(canvas, nozzle + offset, colours::estimate, 0, 0)) << offset;
  }
  // Upright, not tilted: the diagonals stay plain.
  EXPECT_EQ(canvas.at<cv::Vec3b>(nozzle + cv::Point(5, 5)), cv::Vec3b::all(kBackground));
}

TEST(Overlay, JetMarksStayOnThePathTheLandingPointTheSplashAndTheNozzle) {
  const JetScene scene;
  const cv::Mat canvas = drawn(scene.copy);
  const cv::Mat plain = drawn(without_detections(scene.copy));
  const std::vector<cv::Point2d>& points = scene.copy.jet_points;
  expect_only_where(canvas, plain, [&](cv::Point p) {
    const cv::Point2d at(p.x, p.y);
    // The segments join the rounded points; a 2 px anti-aliased line
    // blends up to 2 px either side of its middle.
    for (std::size_t i = 1; i < points.size(); ++i) {
      const cv::Point2d from = rounded(points[i - 1]);
      const cv::Point2d to = rounded(points[i]);
      if (segment_distance(from, to, at) <= 3.0) return true;
    }
    const double from_landing = cv::norm(at - scene.landing);
    return from_landing <= 9.5 || std::abs(from_landing - scene.splash_radius) <= 1.5 ||
           chebyshev(p, rounded(scene.predicted_nozzle)) <= 8;
  });
}

TEST(Overlay, JetPathSkipsSegmentsWithANonFinitePoint) {
  CycleCopy copy = visible_copy();
  copy.jet_found = true;
  copy.jet_points = {{100, 300}, {200, 300}, {kNaN, 300}, {300, 300}, {400, 300}};
  copy.landing_px = {400, 300};
  const cv::Mat canvas = drawn(copy);
  EXPECT_TRUE(shows(canvas, {150, 300}, colours::water, 1));
  EXPECT_TRUE(shows(canvas, {350, 300}, colours::water, 1));
  // Nothing joins 200 to 300 around the missing point.
  for (int x = 205; x <= 295; x += 5) {
    EXPECT_EQ(canvas.at<cv::Vec3b>(300, x), cv::Vec3b::all(kBackground)) << x;
  }
}

// --- The caption -------------------------------------------------------------

TEST(Overlay, CaptionIsABlackBoxWithWhiteTextAtTheTopLeft) {
  const CycleCopy copy = visible_copy();
  const cv::Mat canvas = drawn(copy);
  const cv::Rect box = caption_box(canvas);
  // A line of text at 0.5 of the font's size: tens of pixels high, some
  // hundreds wide.
  EXPECT_GT(box.width, 100);
  EXPECT_GT(box.height, 10);
  EXPECT_LT(box.height, 40);
  const cv::Mat inside = canvas(box);
  int white = 0;
  for (int y = 0; y < inside.rows; ++y) {
    for (int x = 0; x < inside.cols; ++x) {
      white += has_colour(inside.at<cv::Vec3b>(y, x), colours::info, 60) ? 1 : 0;
    }
  }
  // Anti-aliased strokes: count the nearly white pixels.
  EXPECT_GT(white, 50) << "the text in the info colour";
  // Just below it the frame shows.
  EXPECT_EQ(canvas.at<cv::Vec3b>(box.height + 2, 2), cv::Vec3b::all(kBackground));
}

// Two copies that differ in what the caption says draw differently, and
// only inside the caption.
void expect_caption_alone_differs(const CycleCopy& first, const CycleCopy& second) {
  const cv::Mat a = drawn(first);
  const cv::Mat b = drawn(second);
  const cv::Rect boxes = caption_box(a) | caption_box(b);
  const std::vector<cv::Point> changed = differences(a, b);
  EXPECT_FALSE(changed.empty()) << "the captions should differ";
  for (const cv::Point& p : changed) {
    ASSERT_TRUE(boxes.contains(p)) << p;
  }
}

TEST(Overlay, CaptionChangesWithTheStateAndOnlyThere) {
  CycleCopy scanning = visible_copy();
  scanning.status.state = control::SupervisorState::scan;
  CycleCopy spraying = scanning;
  spraying.status.state = control::SupervisorState::spray_track;
  expect_caption_alone_differs(scanning, spraying);
}

TEST(Overlay, CaptionChangesWithTheFilterAndTheFrameNumber) {
  // The same pixels, once said to be IR and once visible.
  CycleCopy visible = visible_copy();
  CycleCopy infrared = visible;
  infrared.frame_filter = hal::FilterPosition::ir_in;
  expect_caption_alone_differs(visible, infrared);
  CycleCopy next = visible;
  next.frame_sequence += 1;
  expect_caption_alone_differs(visible, next);
}

TEST(Overlay, CaptionNamesWaterAndFaultWhenPresent) {
  const CycleCopy quiet = visible_copy();
  CycleCopy water = quiet;
  water.status.valve_open = true;
  CycleCopy fault = quiet;
  fault.status.fault = control::TransitionReason::flow_lost;
  // "  WATER" and "  FAULT" each lengthen the line.
  const int quiet_width = caption_box(drawn(quiet)).width;
  EXPECT_GT(caption_box(drawn(water)).width, quiet_width);
  EXPECT_GT(caption_box(drawn(fault)).width, quiet_width);
}

// --- Nothing detected --------------------------------------------------------

TEST(Overlay, NothingDetectedLeavesTheFrameExceptForTheCaption) {
  CycleCopy visible = visible_copy();
  // Left over from an earlier cycle: copy_frame does not clear the landing
  // and splash points, only jet_found, the points and the splash radius.
  visible.landing_px = {320, 300};
  visible.splash_centre_px = {320, 300};
  for (const CycleCopy& copy : {ir_copy(), visible}) {
    const cv::Mat canvas = drawn(copy);
    ASSERT_EQ(canvas.size(), copy.pixels.size());
    ASSERT_EQ(canvas.type(), CV_8UC3);
    const cv::Rect box = caption_box(canvas);
    ASSERT_GT(box.area(), 0);
    const std::vector<cv::Point> changed = differences(canvas, as_bgr(copy.pixels));
    EXPECT_FALSE(changed.empty());
    for (const cv::Point& p : changed) {
      ASSERT_TRUE(box.contains(p)) << "stray mark at " << p;
    }
  }
}

// --- Formats and the canvas buffer ------------------------------------------

TEST(Overlay, GreyFramesBecomeGreyBgrAndBgrFramesKeepTheirChannelOrder) {
  // Distinct values per row, column and channel, so that a transposed or
  // swapped copy shows; rows below the caption are compared.
  CycleCopy ir = ir_copy();
  CycleCopy visible = visible_copy();
  for (int y = 0; y < kRows; ++y) {
    for (int x = 0; x < kCols; ++x) {
      ir.pixels.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((x + 2 * y) % 256);
      visible.pixels.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>(x % 256), static_cast<std::uint8_t>(y % 256), 7);
    }
  }
  const cv::Mat grey = drawn(ir);
  const cv::Mat colour = drawn(visible);
  ASSERT_EQ(grey.type(), CV_8UC3);
  ASSERT_EQ(colour.type(), CV_8UC3);
  for (int y = 100; y < kRows; y += 7) {
    for (int x = 0; x < kCols; x += 5) {
      const std::uint8_t value = ir.pixels.at<std::uint8_t>(y, x);
      ASSERT_EQ(grey.at<cv::Vec3b>(y, x), cv::Vec3b(value, value, value)) << x << "," << y;
      ASSERT_EQ(colour.at<cv::Vec3b>(y, x), visible.pixels.at<cv::Vec3b>(y, x)) << x << "," << y;
    }
  }
}

TEST(Overlay, CanvasBufferIsReusedWhileTheSizeStaysAndResizedWhenItChanges) {
  cv::Mat canvas;
  draw_overlay(visible_copy(), canvas);
  const std::uint8_t* const buffer = canvas.data;
  // Held, so that a released buffer cannot come back from the allocator at
  // the same address and pass for a reused one.
  const cv::Mat held = canvas;
  // The filter alternates: IR and visible frames of one size share it.
  draw_overlay(ir_copy(), canvas);
  EXPECT_EQ(canvas.data, buffer);
  draw_overlay(visible_copy(), canvas);
  EXPECT_EQ(canvas.data, buffer);

  CycleCopy smaller = visible_copy(240, 320);
  smaller.pixels.setTo(cv::Scalar::all(30));
  draw_overlay(smaller, canvas);
  EXPECT_EQ(canvas.size(), cv::Size(320, 240));
  EXPECT_EQ(canvas.type(), CV_8UC3);
  // Below the caption, the new frame's pixels, not the old ones'.
  EXPECT_EQ(canvas.at<cv::Vec3b>(200, 300), cv::Vec3b::all(30));
  draw_overlay(ir_copy(960, 1280), canvas);
  EXPECT_EQ(canvas.size(), cv::Size(1280, 960));
}

TEST(Overlay, CopyWithoutPixelsLeavesAnEmptyCanvas) {
  // A cycle without a frame: the encoder does not draw it, but the overlay
  // must not fail on it either.
  CycleCopy copy;
  copy.flames.push_back({cv::Rect(10, 10, 20, 20), cv::Point2d(20, 29)});
  copy.jet_found = true;
  copy.landing_px = {5, 5};
  cv::Mat canvas = drawn(visible_copy());
  ASSERT_FALSE(canvas.empty());
  EXPECT_NO_THROW(draw_overlay(copy, canvas));
  EXPECT_TRUE(canvas.empty());
}

}  // namespace
}  // namespace firetrack::app::liveview
