#include "snapshot_writer.hpp"

#include <cerrno>
#include <opencv2/imgcodecs.hpp>
#include <string_view>

#include "annotate.hpp"
#include "firetrack/common/durable_file.hpp"
#include "firetrack/common/errno_text.hpp"

namespace firetrack::app::records::detail {

const char* snapshot_extension(SnapshotFormat format) {
  return format == SnapshotFormat::png ? "png" : "jpg";
}

SnapshotWriter::SnapshotWriter(SnapshotFormat format, int jpeg_quality, RecordFiles& files,
                               SpaceKeeper& space, StatusBoard& status)
    : format_(format), jpeg_quality_(jpeg_quality), files_(files), space_(space), status_(status) {}

void SnapshotWriter::render(const cv::Mat& image, const SnapshotJob& job) {
  annotate(image, job.marks, job.caption, canvas_);
}

void SnapshotWriter::dropped(const std::string& why, bool write_error) {
  status_.snapshots_dropped.fetch_add(1, std::memory_order_relaxed);
  if (write_error) {
    status_.write_failed(why);
  } else {
    status_.problem(why);
  }
}

void SnapshotWriter::write(const SnapshotJob& job) {
  const std::filesystem::path path = job.folder / job.file_name;
  std::vector<int> parameters;
  if (format_ == SnapshotFormat::png) {
    parameters = {cv::IMWRITE_PNG_COMPRESSION, 3};  // quick: a fire is no time to squeeze bytes
  } else {
    parameters = {cv::IMWRITE_JPEG_QUALITY, jpeg_quality_};
  }
  const std::string extension = std::string(".") + snapshot_extension(format_);
  if (canvas_.empty() || !cv::imencode(extension, canvas_, encoded_, parameters)) {
    dropped("could not encode " + path.string(), false);
    return;
  }
  if (const int error = files_.make_directories(job.folder); error != 0) {
    dropped("create " + job.folder.string() + ": " + errno_text(error), true);
    return;
  }
  if (!space_.make_room(encoded_.size(), {job.folder.filename().string()})) {
    dropped(path.string() + " not written: the current incident alone exceeds max_total_mb", false);
    return;
  }
  const std::string_view bytes(reinterpret_cast<const char*>(encoded_.data()), encoded_.size());
  if (const auto failure = write_file_durably(files_, path, bytes)) {
    dropped(failure->message(), true);
    if (failure->error == ENOSPC && !enospc_freed_) {
      enospc_freed_ = true;
      space_.free_oldest({job.folder.filename().string()});
    }
    return;
  }
  enospc_freed_ = false;
  status_.snapshots_written.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace firetrack::app::records::detail
