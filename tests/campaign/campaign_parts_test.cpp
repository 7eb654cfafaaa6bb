// The campaign's smaller parts: its progress for a person (a bar on a
// terminal, a line per trial otherwise), the histogram's bins and picture,
// the trial folders' names.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "firetrack/campaign/campaign_pictures.hpp"
#include "firetrack/campaign/campaign_progress.hpp"
#include "firetrack/campaign/campaign_run.hpp"

namespace {

using namespace firetrack::campaign;
using testing::HasSubstr;
using testing::Not;

TEST(CampaignProgress, ABarOnATerminalRedrawnInPlace) {
  std::ostringstream out;
  CampaignProgress progress(out, 4, true);
  TrialResult done;
  done.cause = kExtinguished;
  progress.trial_ended(done);
  progress.trial_ended(done);
  progress.finish();
  const std::string text = out.str();
  EXPECT_THAT(text, HasSubstr("\r[###############...............] 2/4 trials, 2 extinguished"));
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
}

TEST(CampaignProgress, APlainLinePerTrialElsewhere) {
  std::ostringstream out;
  CampaignProgress progress(out, 3, false);
  TrialResult crashed;
  crashed.index = 2;
  crashed.seed = 77;
  crashed.cause = kCrashed;
  crashed.detail = "killed by signal 6 (Aborted)";
  progress.trial_ended(crashed);
  progress.finish();
  EXPECT_EQ(out.str(), "trial 1/3 (index 2, seed 77): crashed: killed by signal 6 (Aborted)\n");
  EXPECT_THAT(out.str(), Not(HasSubstr("\r")));
}

TEST(CampaignPictures, HistogramBinsCountEachValueOnce) {
  const std::vector<std::size_t> bins = histogram_bins({0.05, 0.15, 0.19, 0.2, 0.75}, 0.1);
  ASSERT_EQ(bins.size(), 8u);
  EXPECT_EQ(bins[0], 1u);
  EXPECT_EQ(bins[1], 2u);
  EXPECT_EQ(bins[2], 1u);
  EXPECT_EQ(bins[7], 1u);
  EXPECT_EQ(histogram_bins({}, 1.0), std::vector<std::size_t>{0});
  EXPECT_DOUBLE_EQ(round_bin_width({0.0, 4.3}, 30), 0.2);
  EXPECT_DOUBLE_EQ(round_bin_width({120.0}, 30), 5.0);
}

TEST(CampaignPictures, TheTallestBinIsDrawnToTheTop) {
  const cv::Mat picture = histogram_picture({1.5, 1.5, 1.5, 8.5}, {"t", "x, m", 1.0, false});
  ASSERT_EQ(picture.type(), CV_8UC3);
  // Nine bins over the plot's 760 pixels from x = 70 (84.4 each), 400
  // pixels tall above y = 450: bin 1 (three values) reaches the top, bin 8
  // (one) a third of the way up, bin 4 (none) is blank. (The median's
  // dashed line is at x = 197, the p90's at 610.)
  const cv::Vec3b bar(180, 120, 40);
  const int near_top = 100;  // below the markers' labels
  const int near_bottom = 440;
  EXPECT_EQ(picture.at<cv::Vec3b>(near_top, 215), bar);
  EXPECT_EQ(picture.at<cv::Vec3b>(near_bottom, 788), bar);
  EXPECT_NE(picture.at<cv::Vec3b>(near_top, 788), bar);
  EXPECT_NE(picture.at<cv::Vec3b>(near_bottom, 450), bar);
}

TEST(CampaignRun, TrialFoldersSortByIndex) {
  EXPECT_EQ(trial_dir("/out", 7, 20), std::filesystem::path("/out/trial-007"));
  EXPECT_EQ(trial_dir("/out", 12, 2000), std::filesystem::path("/out/trial-0012"));
}

}  // namespace
