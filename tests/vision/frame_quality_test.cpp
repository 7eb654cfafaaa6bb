// Frames that cannot be judged are reported as such, never as "no fire".

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::vision {
namespace {

cv::Mat noisy_frame(double mean, double sigma, int type = CV_8UC1) {
  cv::Mat frame(720, 1280, type);
  cv::RNG rng(7);
  rng.fill(frame, cv::RNG::NORMAL, cv::Scalar::all(mean), cv::Scalar::all(sigma));
  return frame;
}

FrameVerdict flame_verdict(const cv::Mat& frame) {
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(frame, detection);
  return detection.verdict;
}

TEST(FrameQuality, OrdinaryDimIrFrameIsUsable) {
  EXPECT_EQ(flame_verdict(noisy_frame(18, 3)), FrameVerdict::usable);
}

TEST(FrameQuality, BlindedCameraIsSaturated) {
  cv::Mat frame = noisy_frame(18, 3);
  frame(cv::Rect(0, 0, 1280, 360)).setTo(255);  // half the image at full scale
  EXPECT_EQ(flame_verdict(frame), FrameVerdict::saturated);
}

TEST(FrameQuality, BlackFrameIsUnderExposed) {
  EXPECT_EQ(flame_verdict(noisy_frame(1, 1)), FrameVerdict::under_exposed);
}

TEST(FrameQuality, TornFrameIsCorrupted) {
  cv::Mat frame = noisy_frame(18, 3);
  frame(cv::Rect(0, 400, 1280, 320)).setTo(128);  // the bottom rows never arrived
  EXPECT_EQ(flame_verdict(frame), FrameVerdict::corrupted);
}

TEST(FrameQuality, UnsupportedImagesAreInvalid) {
  EXPECT_EQ(flame_verdict(cv::Mat()), FrameVerdict::invalid);
  EXPECT_EQ(flame_verdict(cv::Mat(720, 1280, CV_16UC1, cv::Scalar(100))), FrameVerdict::invalid);
  EXPECT_EQ(flame_verdict(cv::Mat(720, 1280, CV_8UC4, cv::Scalar::all(100))),
            FrameVerdict::invalid);
  EXPECT_EQ(flame_verdict(cv::Mat(720, 1280, CV_32FC1, cv::Scalar(0.5))), FrameVerdict::invalid);
}

TEST(FrameQuality, UnusableFrameYieldsNoCandidates) {
  cv::Mat frame = noisy_frame(18, 3);
  frame(cv::Rect(0, 0, 1280, 360)).setTo(255);
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(frame, detection);
  EXPECT_TRUE(detection.candidates.empty());
}

TEST(FrameQuality, JetDetectorJudgesVisibleFramesToo) {
  LandingPointDetector detector;
  JetDetection detection;
  detector.detect(noisy_frame(10, 2, CV_8UC3), {640, 700}, detection);
  EXPECT_EQ(detection.verdict, FrameVerdict::under_exposed);
  EXPECT_FALSE(detection.found);
  detector.detect(cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(255)), {640, 700}, detection);
  EXPECT_EQ(detection.verdict, FrameVerdict::saturated);
  detector.detect(cv::Mat(), {640, 700}, detection);
  EXPECT_EQ(detection.verdict, FrameVerdict::invalid);
}

TEST(FrameQuality, TinyFramesDoNotCrash) {
  FlameDetector detector;
  FlameDetection detection;
  detector.detect(cv::Mat(1, 1, CV_8UC1, cv::Scalar(200)), detection);
  detector.detect(cv::Mat(3, 2, CV_8UC3, cv::Scalar::all(200)), detection);
  LandingPointDetector jet;
  JetDetection jet_detection;
  jet.detect(cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(200)), {0, 0}, jet_detection);
  jet.detect(cv::Mat(5, 5, CV_8UC3, cv::Scalar::all(90)), {-100, 1e9}, jet_detection);
  EXPECT_FALSE(jet_detection.found);
}

}  // namespace
}  // namespace firetrack::vision
