// Snapshots: drawn and encoded on the log's own thread, readable by
// cv::imread, named by a "snapshot" line; dropped and counted when the
// pool is full or the image unusable.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "fake_record_files.hpp"
#include "firetrack/app/records/incident_log.hpp"
#include "test_support.hpp"

namespace firetrack::app::records {
namespace {

using namespace std::chrono_literals;
using testing::begin_now;
using testing::config_in;
using testing::FakeRecordFiles;
using testing::FileOp;
using testing::TempDir;
using testing::wait_until;

TEST(Snapshots, AJpegIsWrittenAndNamedInTheEvents) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  const cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(40, 80, 120));
  SnapshotMarks marks;
  marks.circles.push_back({{160, 120}, 30});
  marks.points.push_back({{100, 100}});
  marks.lines.push_back({{0, 0}, {320, 240}});
  marks.texts.push_back({{10, 20}, "fire 1"});
  ASSERT_TRUE(log.snapshot(frame, marks, "detection: 1 flame"));
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(log.status().snapshots_written, 1u);
  const cv::Mat written = cv::imread((dir.path() / folder / "snapshot-0001.jpg").string());
  ASSERT_FALSE(written.empty());
  EXPECT_EQ(written.cols, 320);
  EXPECT_GT(written.rows, 240);  // the caption's band below the frame
  const auto lines =
      testing::of_kind(testing::events_in(dir.path() / folder / "events.jsonl"), "snapshot");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["file"], "snapshot-0001.jpg");
  EXPECT_EQ(lines[0]["caption"], "detection: 1 flame");
}

TEST(Snapshots, APngOfAGreyFrameShowsTheMarksInColour) {
  TempDir dir;
  RecordsConfig config = config_in(dir.path());
  config.snapshot_format = SnapshotFormat::png;
  IncidentLog log(config);
  const std::string folder = begin_now(log);
  const cv::Mat grey(200, 200, CV_8UC1, cv::Scalar(0));
  SnapshotMarks marks;
  marks.circles.push_back({{100, 100}, 40, cv::Scalar(0, 0, 255)});
  ASSERT_TRUE(log.snapshot(grey, marks, "ir"));
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  const cv::Mat written = cv::imread((dir.path() / folder / "snapshot-0001.png").string());
  ASSERT_FALSE(written.empty());
  EXPECT_EQ(written.channels(), 3);
  const cv::Vec3b on_circle = written.at<cv::Vec3b>(100, 140);
  EXPECT_GT(on_circle[2], 200);  // red
  EXPECT_LT(on_circle[0], 60);
  EXPECT_EQ(written.at<cv::Vec3b>(100, 100), cv::Vec3b(0, 0, 0));  // inside, untouched
}

TEST(Snapshots, ThePoolFullDropsAndCountsNeverWaits) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLogSizes sizes;
  sizes.snapshot_slots = 3;
  sizes.snapshot_size_px = {160, 120};
  IncidentLog log(config_in(dir.path()), files, sizes);
  const std::string folder = begin_now(log);
  const cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(0, 128, 255));
  files.block(FileOp::write, ".jpg.tmp");
  ASSERT_TRUE(log.snapshot(frame, {}, "first"));
  ASSERT_TRUE(files.wait_until_blocked());  // drawn (its slot free again), stuck writing
  EXPECT_TRUE(log.snapshot(frame, {}, "second"));
  EXPECT_TRUE(log.snapshot(frame, {}, "third"));
  EXPECT_TRUE(log.snapshot(frame, {}, "fourth"));
  EXPECT_FALSE(log.snapshot(frame, {}, "fifth"));  // every slot taken
  EXPECT_EQ(log.status().snapshots_dropped, 1u);
  files.release();
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(log.status().snapshots_written, 4u);
  for (int index = 1; index <= 4; ++index) {
    const auto path = dir.path() / folder / ("snapshot-000" + std::to_string(index) + ".jpg");
    EXPECT_FALSE(cv::imread(path.string()).empty()) << path;
  }
  EXPECT_TRUE(log.snapshot(frame, {}, "after"));  // slots come back
}

TEST(Snapshots, UnusableImagesAreDroppedAndCounted) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  begin_now(log);
  EXPECT_FALSE(log.snapshot(cv::Mat(), {}, "empty"));
  EXPECT_FALSE(log.snapshot(cv::Mat(10, 10, CV_32FC1, cv::Scalar(0.5)), {}, "float"));
  EXPECT_FALSE(log.snapshot(cv::Mat(10, 10, CV_8UC2), {}, "two channels"));
  EXPECT_EQ(log.status().snapshots_dropped, 3u);
}

TEST(Snapshots, MarksOutsideTheFrameOrNotFiniteAreSkipped) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  const std::string folder = begin_now(log);
  SnapshotMarks marks;
  marks.circles.push_back({{NAN, 10}, 5});
  marks.circles.push_back({{10, 10}, INFINITY});
  marks.lines.push_back({{-1e12, 0}, {1e12, 5}});
  marks.points.push_back({{5e4, 5e4}});
  marks.texts.push_back({{10, 10}, "caf\xc3\xa9"});
  const cv::Mat bgra(60, 80, CV_8UC4, cv::Scalar(1, 2, 3, 4));
  ASSERT_TRUE(log.snapshot(bgra, marks, ""));
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(log.status().snapshots_written, 1u);
  EXPECT_FALSE(cv::imread((dir.path() / folder / "snapshot-0001.jpg").string()).empty());
}

TEST(Snapshots, AFailedWriteIsCountedAndTheNextOneWorks) {
  TempDir dir;
  FakeRecordFiles files;
  IncidentLog log(config_in(dir.path()), files);
  const std::string folder = begin_now(log);
  const cv::Mat frame(60, 80, CV_8UC3, cv::Scalar(9, 9, 9));
  files.fail(FileOp::write, ENOSPC, ".jpg.tmp");
  ASSERT_TRUE(log.snapshot(frame, {}, "lost"));
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(log.status().snapshots_dropped, 1u);
  EXPECT_GE(log.status().write_errors, 1u);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / folder / "snapshot-0001.jpg"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / folder / "snapshot-0001.jpg.tmp"));
  files.stop_failing();
  ASSERT_TRUE(log.snapshot(frame, {}, "kept"));
  ASSERT_TRUE(log.flush_for_shutdown(5s));
  EXPECT_EQ(log.status().snapshots_written, 1u);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / folder / "snapshot-0002.jpg"));
}

TEST(Snapshots, OutsideAnIncidentNothingIsTaken) {
  TempDir dir;
  IncidentLog log(config_in(dir.path()));
  EXPECT_FALSE(log.snapshot(cv::Mat(10, 10, CV_8UC3), {}, "idle"));
  EXPECT_EQ(log.status().calls_outside_incident, 1u);
}

}  // namespace
}  // namespace firetrack::app::records
