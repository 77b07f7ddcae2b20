// The media module: OpenCV's imgcodecs and videoio behind media_module.h's table. Built into
// libtwinpick_media.so only.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "twin/render/h264_encoder.h"
#include "twin/render/media_module.h"

namespace twinpick::render {
namespace {

class OpenCvVideoEncoder final : public VideoEncoder {
 public:
  explicit OpenCvVideoEncoder(std::unique_ptr<cv::VideoWriter> writer) : writer_(std::move(writer)) {}
  ~OpenCvVideoEncoder() override { Release(); }
  void Write(const cv::Mat& bgr) override { writer_->write(bgr); }
  void Release() override { writer_->release(); }

 private:
  std::unique_ptr<cv::VideoWriter> writer_;
};

bool Encode(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes) {
  return cv::imencode(extension, image, *bytes);
}
bool WriteImage(const std::string& path, const cv::Mat& image) { return cv::imwrite(path, image); }
cv::Mat ReadImage(const std::string& path, int flags) { return cv::imread(path, flags); }

std::unique_ptr<VideoEncoder> OpenVideo(const std::string& path, const std::string& fourcc, double fps, int width_px,
                                        int height_px) {
  // H.264: libx264 at a faster preset through libavcodec; OpenCV's writer if that cannot open.
  if (fourcc == "avc1") {
    if (auto h264 = OpenH264Encoder(path, fps, width_px, height_px)) return h264;
  }
  auto writer = std::make_unique<cv::VideoWriter>();
  const int code = cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
  if (!writer->open(path, cv::CAP_FFMPEG, code, fps, cv::Size(width_px, height_px), true) || !writer->isOpened())
    return nullptr;
  return std::make_unique<OpenCvVideoEncoder>(std::move(writer));
}

}  // namespace
}  // namespace twinpick::render

extern "C" const twinpick::render::MediaModuleTable* twinpick_media_module() {
  static const twinpick::render::MediaModuleTable table = {
      twinpick::render::kMediaModuleVersion, twinpick::render::Encode, twinpick::render::WriteImage,
      twinpick::render::ReadImage, twinpick::render::OpenVideo};
  return &table;
}
