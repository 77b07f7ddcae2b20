#pragma once
// Image files and video through OpenCV's imgcodecs and videoio, which live in the module
// libtwinpick_media.so (twin/module_loader.h), opened on the first image or video: those two
// libraries pull in ~250 shared libraries (GDAL, Qt, FFmpeg, ...) and cost 0.2 s at start-up, and
// most commands (validate, replay without video, --version) never touch an image (issue 13).
// Only OpenCV's core types cross the boundary.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace twinpick::render {

inline constexpr int kMediaModuleVersion = 1;
inline constexpr const char* kMediaModuleName = "twinpick_media";
inline constexpr const char* kMediaModuleEntry = "twinpick_media_module";

// One open video file (cv::VideoWriter inside the module).
class VideoEncoder {
 public:
  virtual ~VideoEncoder() = default;
  virtual void Write(const cv::Mat& bgr) = 0;
  virtual void Release() = 0;  // finish the container; later calls do nothing
};

// The module's functions: cv::imencode, cv::imwrite, cv::imread (they may throw cv::Exception)
// and a video writer through FFmpeg (nullptr when the codec does not open).
struct MediaModuleTable {
  int version = kMediaModuleVersion;
  bool (*encode)(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes);
  bool (*write_image)(const std::string& path, const cv::Mat& image);
  cv::Mat (*read_image)(const std::string& path, int imread_flags);
  std::unique_ptr<VideoEncoder> (*open_video)(const std::string& path, const std::string& fourcc, double fps,
                                              int width_px, int height_px);
};

// The module's table, opened once per process; std::runtime_error when it cannot be.
const MediaModuleTable& MediaModule();

// imread flags (the values of OpenCV's cv::ImreadModes, which live in imgcodecs).
inline constexpr int kImreadUnchanged = -1;
inline constexpr int kImreadColor = 1;

}  // namespace twinpick::render

// The module's entry (defined in libtwinpick_media.so).
extern "C" const twinpick::render::MediaModuleTable* twinpick_media_module();
