#pragma once
// The snapshot thread's work: annotate, encode (JPEG or PNG), make room
// within the limits, write the file atomically. A snapshot that cannot be
// written is dropped and counted, never retried: the next one is due soon.

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "firetrack/app/records/record_files.hpp"
#include "firetrack/app/records/records_config.hpp"
#include "jobs.hpp"
#include "space_keeper.hpp"
#include "status_board.hpp"

namespace firetrack::app::records::detail {

class SnapshotWriter {
 public:
  SnapshotWriter(SnapshotFormat format, int jpeg_quality, RecordFiles& files, SpaceKeeper& space,
                 StatusBoard& status);

  // Draws the job's image into the writer's own canvas; after this the
  // pool's slot may be reused.
  void render(const cv::Mat& image, const SnapshotJob& job);
  // Encodes the canvas and writes the file.
  void write(const SnapshotJob& job);

 private:
  void dropped(const std::string& why, bool write_error);

  SnapshotFormat format_;
  int jpeg_quality_;
  RecordFiles& files_;
  SpaceKeeper& space_;
  StatusBoard& status_;
  cv::Mat canvas_;
  std::vector<unsigned char> encoded_;
  bool enospc_freed_ = false;
};

// The file extension for a format: "jpg" or "png".
const char* snapshot_extension(SnapshotFormat format);

}  // namespace firetrack::app::records::detail
