#include "twin/render/video_writer.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "twin/input_error.h"

namespace twinpick::render {
namespace fs = std::filesystem;
namespace {

// Throw InputError unless path's folder exists.
void CheckFolderExists(const fs::path& target) {
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw twin::InputError(target.string(), "folder", "'" + folder.string() + "' does not exist");
  }
}

// Lower-case extension of path, e.g. ".mp4".
std::string LowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width_px, int height_px, double fps,
                         const std::vector<std::string>& codecs)
    : path_(path), width_px_(width_px), height_px_(height_px) {
  // Validate the request.
  const fs::path target(path);
  if (LowerExtension(target) != ".mp4") throw twin::InputError(path, "extension", "must be .mp4");
  CheckFolderExists(target);
  if (width_px < 1 || width_px > 8192) throw twin::InputError(path, "width_px", "must be in [1, 8192]");
  if (height_px < 1 || height_px > 8192) throw twin::InputError(path, "height_px", "must be in [1, 8192]");
  if (!(fps > 0.0 && fps <= 1000.0)) throw twin::InputError(path, "fps", "must be in (0, 1000]");
  if (codecs.empty()) throw twin::InputError(path, "codecs", "must name at least one FourCC");
  for (const std::string& codec : codecs) {
    if (codec.size() != 4) throw twin::InputError(path, "codecs", "'" + codec + "' is not a 4-character FourCC");
  }

  // Open the temporary file (same folder, .mp4 kept for the muxer) with the first codec that works.
  output_ = std::make_unique<twin::AtomicOutputPath>(path);
  std::string tried;
  for (const std::string& codec : codecs) {
    auto writer = std::make_unique<cv::VideoWriter>();
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    if (writer->open(output_->temp_path(), cv::CAP_FFMPEG, fourcc, fps, cv::Size(width_px, height_px), true) &&
        writer->isOpened()) {
      writer_ = std::move(writer);
      codec_ = codec;
      return;
    }
    tried += (tried.empty() ? "" : ", ") + codec;
  }
  throw std::runtime_error(path + ": no video codec opened (tried " + tried + ")");
}

VideoWriter::~VideoWriter() {
  // Finish the encoder first; output_'s destructor then removes the uncommitted temp file.
  if (writer_) writer_->release();
}

void VideoWriter::Write(const cv::Mat& bgr) {
  if (closed_ || !writer_) throw std::logic_error(path_ + ": Write after Close");
  if (bgr.type() != CV_8UC3 || bgr.cols != width_px_ || bgr.rows != height_px_) {
    throw std::invalid_argument(path_ + ": frame must be CV_8UC3 " + std::to_string(width_px_) + "x" +
                                std::to_string(height_px_) + ", got type " + std::to_string(bgr.type()) + " " +
                                std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  }
  writer_->write(bgr);
  ++frames_written_;
}

void VideoWriter::Close() {
  if (closed_) return;
  closed_ = true;
  // Finish the container; an empty video is not a result (the temp file goes with output_).
  writer_->release();
  writer_.reset();
  if (frames_written_ == 0) {
    output_.reset();
    throw std::runtime_error(path_ + ": no frames were written; no file made");
  }
  std::error_code ec;
  const auto size = fs::file_size(output_->temp_path(), ec);
  if (ec || size == 0) {
    output_.reset();
    throw std::runtime_error(path_ + ": encoder produced no output");
  }
  // fsync + rename onto the target.
  output_->Commit();
}

void WriteKeyframePng(const std::string& path, const cv::Mat& image) {
  CheckFolderExists(fs::path(path));
  if (image.empty()) throw std::invalid_argument(path + ": empty image");
  // Encode in memory, then write the bytes atomically.
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error(path + ": PNG encoding failed");
  twin::WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace twinpick::render
