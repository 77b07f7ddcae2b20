#include "twin/render/video_writer.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "common/input_error.h"

namespace twinpick::render {
namespace fs = std::filesystem;
namespace {

// Throw InputError unless path's folder exists.
void CheckFolderExists(const fs::path& target) {
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw twinpick::InputError(target.string(), "folder", "'" + folder.string() + "' does not exist");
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
  if (LowerExtension(target) != ".mp4") throw twinpick::InputError(path, "extension", "must be .mp4");
  CheckFolderExists(target);
  if (width_px < 1 || width_px > 8192) throw twinpick::InputError(path, "width_px", "must be in [1, 8192]");
  if (height_px < 1 || height_px > 8192) throw twinpick::InputError(path, "height_px", "must be in [1, 8192]");
  if (!(fps > 0.0 && fps <= 1000.0)) throw twinpick::InputError(path, "fps", "must be in (0, 1000]");
  if (codecs.empty()) throw twinpick::InputError(path, "codecs", "must name at least one FourCC");
  for (const std::string& codec : codecs) {
    if (codec.size() != 4) throw twinpick::InputError(path, "codecs", "'" + codec + "' is not a 4-character FourCC");
  }

  // Open the temporary file (same folder, .mp4 kept for the muxer) with the first codec that works.
  output_ = std::make_unique<twin::AtomicOutputPath>(path);
  std::string tried;
  for (const std::string& codec : codecs) {
    auto writer = MediaModule().open_video(output_->temp_path(), codec, fps, width_px, height_px);
    if (writer) {
      writer_ = std::move(writer);
      codec_ = codec;
      encoder_thread_ = std::thread([this] { EncodeLoop(); });
      return;
    }
    tried += (tried.empty() ? "" : ", ") + codec;
  }
  throw std::runtime_error(path + ": no video codec opened (tried " + tried + ")");
}

VideoWriter::~VideoWriter() {
  // Finish the encoder first; output_'s destructor then removes the uncommitted temp file.
  StopEncoding();
  if (writer_) writer_->Release();
}

void VideoWriter::EncodeLoop() {
  // Encode queued frames in order until stopped and drained; the first error ends the loop.
  for (;;) {
    cv::Mat frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    try {
      writer_->Write(frame);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      encode_error_ = std::current_exception();
      queue_.clear();
      stopping_ = true;
      changed_.notify_all();
      return;
    }
  }
}

void VideoWriter::StopEncoding() {
  if (!encoder_thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  encoder_thread_.join();
}

void VideoWriter::Write(const cv::Mat& bgr) {
  if (closed_ || !writer_) throw std::logic_error(path_ + ": Write after Close");
  if (bgr.type() != CV_8UC3 || bgr.cols != width_px_ || bgr.rows != height_px_) {
    throw std::invalid_argument(path_ + ": frame must be CV_8UC3 " + std::to_string(width_px_) + "x" +
                                std::to_string(height_px_) + ", got type " + std::to_string(bgr.type()) + " " +
                                std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  }
  // Wait for room in the queue, then hand over a copy (the caller reuses its buffer).
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return encode_error_ || static_cast<int>(queue_.size()) < kQueuedFrames; });
  if (encode_error_) std::rethrow_exception(encode_error_);
  queue_.push_back(bgr.clone());
  lock.unlock();
  changed_.notify_all();
  ++frames_written_;
}

void VideoWriter::Close() {
  if (closed_) return;
  closed_ = true;
  // Drain the queue and finish the container; an empty video is not a result (the temp file
  // goes with output_).
  StopEncoding();
  writer_->Release();
  writer_.reset();
  if (encode_error_) {
    output_.reset();
    std::rethrow_exception(encode_error_);
  }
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
  if (!MediaModule().encode(".png", image, &png)) throw std::runtime_error(path + ": PNG encoding failed");
  twin::WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace twinpick::render
