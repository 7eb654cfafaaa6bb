// firetrack-detect evaluate on a small set: the score adds up, is the same
// for the same seed and not for another, and stays within bounds just
// beyond what the single image, the water-off reference and the two as the
// controller uses them reach today on frames the simulator drew
// (docs/vision.md, "Figures": the full 300-frame run and its figures).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::run_process;
using nlohmann::json;

json evaluate(int frames, int seed, int reference_frames = 5) {
  const auto result =
      run_process({built_executable("firetrack-detect"), "evaluate", "--frames",
                   std::to_string(frames), "--seed", std::to_string(seed), "--reference-frames",
                   std::to_string(reference_frames), "--json"});
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  return json::parse(result.standard_output);
}

constexpr int kFrames = 40;

TEST(DetectEvaluate, ScoresEveryFrameAgainstItsTruthWithinBoundsJustBeyondTodaysFigures) {
  const json out = evaluate(kFrames, 3);
  EXPECT_EQ(out["seed"], 3);
  ASSERT_EQ(out["per_frame"].size(), static_cast<std::size_t>(kFrames));
  const json& summary = out["summary"];
  const int in_view = summary["in_view"]["frames"];
  const int found = summary["in_view"]["found"];
  EXPECT_EQ(in_view + summary["out_of_view"]["frames"].get<int>() +
                summary["no_water"]["frames"].get<int>() + summary["jet_not_in_view"].get<int>(),
            kFrames);
  // Every frame kind is drawn, and each found landing has its error.
  EXPECT_GE(in_view, 20);
  EXPECT_GE(summary["no_water"]["frames"].get<int>(), 3);
  int with_error = 0;
  for (const json& frame : out["per_frame"]) {
    if (frame["kind"] == "in_view" && frame["result"]["found"].get<bool>()) {
      ASSERT_TRUE(frame.contains("error_px"));
      ++with_error;
    }
  }
  EXPECT_EQ(with_error, found);
  // Bounds just beyond this set's figures (measured 2026-12-24: found 19 of
  // 27, 0.70; median 3.6 px, 0.50 % of the height; p90 5.8 px, 0.81 %; one
  // jet, no landing, on the 12 water-off frames).
  EXPECT_GE(summary["in_view"]["found_rate"].get<double>(), 0.65);
  ASSERT_FALSE(summary["in_view"]["median_error_px"].is_null());
  EXPECT_LE(summary["in_view"]["median_error_height_share"].get<double>(), 0.006);
  EXPECT_LE(summary["in_view"]["p90_error_height_share"].get<double>(), 0.01);
  EXPECT_EQ(summary["no_water"]["landings_reported"], 0);
  EXPECT_LE(summary["no_water"]["jets_reported"].get<int>(), 1);
  EXPECT_EQ(summary["out_of_view"]["landings_reported"], 0);

  // By change against the water-off reference (measured: found 19 of 27;
  // median 3.8 px, 0.52 %; p90 14.8 px, 2.05 %; no jet on the water-off
  // frames).
  const json& by_change = summary["reference"];
  EXPECT_EQ(by_change["frames_kept"], 5);
  EXPECT_EQ(by_change["in_view"]["frames"], in_view);
  EXPECT_GE(by_change["in_view"]["found_rate"].get<double>(), 0.65);
  ASSERT_FALSE(by_change["in_view"]["median_error_px"].is_null());
  EXPECT_LE(by_change["in_view"]["median_error_height_share"].get<double>(), 0.0065);
  EXPECT_LE(by_change["in_view"]["p90_error_height_share"].get<double>(), 0.025);
  EXPECT_EQ(by_change["no_water"]["jets_reported"], 0);
  EXPECT_EQ(by_change["no_water"]["landings_reported"], 0);
  EXPECT_EQ(by_change["out_of_view"]["landings_reported"], 0);

  // As the controller does, the reference and else the single image
  // (measured: found 22 of 27, 0.81; p90 14.2 px, 1.97 %): it finds every
  // landing either finds, and only those.
  const json& controller = summary["controller"];
  const int controller_found = controller["in_view"]["found"];
  EXPECT_GE(controller_found, found);
  EXPECT_GE(controller_found, by_change["in_view"]["found"].get<int>());
  EXPECT_LE(controller_found, found + by_change["in_view"]["found"].get<int>());
  EXPECT_GE(controller["in_view"]["found_rate"].get<double>(), 0.75);
  EXPECT_LE(controller["in_view"]["p90_error_height_share"].get<double>(), 0.025);
  int by_reference = 0;
  for (const json& frame : out["per_frame"]) {
    if (frame["kind"] != "in_view") continue;
    const bool reference_found = frame["reference"]["found"].get<bool>();
    EXPECT_EQ(frame["controller"]["method"],
              reference_found ? "water_off_reference" : "single_image");
    EXPECT_EQ(frame["controller"]["found"].get<bool>(),
              reference_found || frame["result"]["found"].get<bool>());
    by_reference += reference_found ? 1 : 0;
  }
  EXPECT_EQ(by_reference, by_change["in_view"]["found"].get<int>());
}

TEST(DetectEvaluate, WithoutReferenceFramesOnlyTheSingleImageIsScored) {
  const json out = evaluate(3, 3, 0);
  EXPECT_EQ(out["reference_frames"], 0);
  EXPECT_FALSE(out["summary"].contains("reference"));
  EXPECT_FALSE(out["summary"].contains("controller"));
  for (const json& frame : out["per_frame"]) EXPECT_FALSE(frame.contains("reference"));
  // The same frames are drawn as with the reference on.
  const json with = evaluate(3, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out["per_frame"][i]["draw"], with["per_frame"][i]["draw"]);
    EXPECT_EQ(out["per_frame"][i]["result"]["status"], with["per_frame"][i]["result"]["status"]);
  }
}

// Every frame's record but the detector's CPU time, which is the machine's.
json without_timing(json frames) {
  for (json& frame : frames) frame.erase("detect_cpu_ms");
  return frames;
}

TEST(DetectEvaluate, TheSameSeedDrawsTheSameFramesAndAnotherDoesNot) {
  const json first = evaluate(6, 11);
  const json again = evaluate(6, 11);
  const json other = evaluate(6, 12);
  int timed = 0;
  for (const json& frame : first["per_frame"]) timed += frame.contains("detect_cpu_ms") ? 1 : 0;
  EXPECT_GT(timed, 0);
  EXPECT_EQ(without_timing(first["per_frame"]), without_timing(again["per_frame"]));
  EXPECT_NE(first["per_frame"][0]["draw"], other["per_frame"][0]["draw"]);
}

}  // namespace
