#pragma once
// MP4 video and PNG keyframes, written atomically: a temporary file next to the target is
// renamed onto it only when complete, so no partial output is ever left behind.
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "twin/atomic_file.h"
#include "twin/render/media_module.h"

namespace twinpick::render {

class VideoWriter {
 public:
  // Opens path (must end in .mp4; its folder must exist) for width x height BGR frames at fps,
  // trying the FourCC codecs in order: H.264 "avc1", then MPEG-4 part 2 "mp4v".
  // Throws twinpick::InputError for a bad path, size (1..8192 px) or fps ((0, 1000]), and
  // std::runtime_error when no codec opens.
  VideoWriter(const std::string& path, int width_px, int height_px, double fps,
              const std::vector<std::string>& codecs = {"avc1", "mp4v"});
  // Without a successful Close() the temporary file is removed and path is left untouched.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Append one frame: CV_8UC3 BGR, exactly width x height (else std::invalid_argument). The
  // frame is copied and encoded on the writer's own thread (at most kQueuedFrames wait), so the
  // caller renders the next frame while this one is encoded.
  void Write(const cv::Mat& bgr);
  static constexpr int kQueuedFrames = 4;
  // Finish the file and rename it onto path. Throws std::runtime_error (temp removed) when no
  // frame was written or the file cannot be finished; later calls do nothing.
  void Close();

  const std::string& Codec() const { return codec_; }  // FourCC that opened, e.g. "avc1"
  const std::string& Path() const { return path_; }
  int FramesWritten() const { return frames_written_; }
  bool IsClosed() const { return closed_; }

 private:
  std::string path_;
  std::unique_ptr<twin::AtomicOutputPath> output_;  // temp file next to path_, removed unless committed
  int width_px_;
  int height_px_;
  std::string codec_;
  int frames_written_ = 0;
  bool closed_ = false;
  std::unique_ptr<VideoEncoder> writer_;  // in the media module
  // The encoding thread and its queue; an encoder error is rethrown by Write or Close.
  void EncodeLoop();
  void StopEncoding();
  std::thread encoder_thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<cv::Mat> queue_;
  bool stopping_ = false;
  std::exception_ptr encode_error_;
};

// Encode image (CV_8UC1/3/4 or CV_16UC1) as PNG into path atomically (temp file + rename).
// Throws twinpick::InputError when the folder does not exist, std::runtime_error on write failure.
void WriteKeyframePng(const std::string& path, const cv::Mat& image);

}  // namespace twinpick::render
