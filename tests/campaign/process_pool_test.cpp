// Worker processes: each ends as what happened to it (an exit status, a
// crash by signal, a hang killed at its wall bound, a program that could
// not run), every job is reported once, and the output goes to its log.

#include "firetrack/campaign/process_pool.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <map>
#include <sstream>

namespace {

using firetrack::campaign::ProcessEnd;
using firetrack::campaign::ProcessJob;
using firetrack::campaign::run_processes;

std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("firetrack_pool_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

ProcessJob shell(const std::string& script, const std::filesystem::path& log) {
  return {{"/bin/sh", "-c", script}, log};
}

TEST(ProcessPool, EachWorkerEndsAsWhatHappenedToIt) {
  const std::filesystem::path dir = scratch("ends");
  const std::vector<ProcessJob> jobs{
      shell("echo said; exit 0", dir / "0.log"), shell("exit 3", dir / "1.log"),
      shell("kill -SEGV $$", dir / "2.log"),     shell("exec sleep 60", dir / "3.log"),
      {{"/nonexistent/worker"}, dir / "4.log"},
  };
  std::map<std::size_t, ProcessEnd> ends;
  run_processes(jobs, 2, 1.0, [&](std::size_t index, const ProcessEnd& end) {
    EXPECT_FALSE(ends.contains(index)) << "job " << index << " reported twice";
    ends[index] = end;
  });
  ASSERT_EQ(ends.size(), jobs.size());
  EXPECT_EQ(ends[0].how, ProcessEnd::How::exited);
  EXPECT_EQ(ends[0].exit_code, 0);
  EXPECT_EQ(ends[1].how, ProcessEnd::How::exited);
  EXPECT_EQ(ends[1].exit_code, 3);
  EXPECT_EQ(ends[1].describe(), "exit status 3");
  EXPECT_EQ(ends[2].how, ProcessEnd::How::signalled);
  EXPECT_EQ(ends[2].signal_number, SIGSEGV);
  EXPECT_THAT(ends[2].describe(), testing::HasSubstr("signal 11"));
  EXPECT_EQ(ends[3].how, ProcessEnd::How::timed_out);
  EXPECT_GE(ends[3].wall_s, 1.0);
  EXPECT_THAT(ends[3].describe(), testing::HasSubstr("killed"));
  EXPECT_EQ(ends[4].how, ProcessEnd::How::not_started);
  std::ifstream log(dir / "0.log");
  std::stringstream said;
  said << log.rdbuf();
  EXPECT_EQ(said.str(), "said\n");
  std::filesystem::remove_all(dir);
}

TEST(ProcessPool, NoMoreThanTheGivenNumberRunAtOnce) {
  // Each worker counts itself in and out of a shared folder: none ever sees
  // more than two in it.
  const std::filesystem::path dir = scratch("parallel");
  std::filesystem::create_directories(dir / "in");
  std::vector<ProcessJob> jobs;
  for (int i = 0; i < 6; ++i) {
    const std::string me = (dir / "in" / std::to_string(i)).string();
    jobs.push_back(shell("touch " + me + "; ls " + (dir / "in").string() + " | wc -l > " +
                             (dir / std::to_string(i)).string() + ".count; sleep 0.2; rm " + me,
                         dir / (std::to_string(i) + ".log")));
  }
  std::size_t ended = 0;
  run_processes(jobs, 2, 30.0, [&](std::size_t, const ProcessEnd& end) {
    EXPECT_EQ(end.how, ProcessEnd::How::exited);
    ++ended;
  });
  EXPECT_EQ(ended, 6u);
  for (int i = 0; i < 6; ++i) {
    std::ifstream count(dir / (std::to_string(i) + ".count"));
    int seen = 0;
    count >> seen;
    EXPECT_GE(seen, 1) << i;
    EXPECT_LE(seen, 2) << i;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
