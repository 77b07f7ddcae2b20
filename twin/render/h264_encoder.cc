#include "twin/render/h264_encoder.h"

#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace twinpick::render {
namespace {

class H264Encoder final : public VideoEncoder {
 public:
  H264Encoder(std::string path, int width_px, int height_px) : path_(std::move(path)), width_(width_px), height_(height_px) {}
  ~H264Encoder() override { Release(); }

  // Encoder, stream, container and colour conversion; false (everything freed) when any step fails.
  bool Open(double fps) {
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (codec == nullptr || width_ % 2 != 0 || height_ % 2 != 0) return false;
    if (avformat_alloc_output_context2(&format_, nullptr, "mp4", path_.c_str()) < 0 || format_ == nullptr) return Fail();
    stream_ = avformat_new_stream(format_, nullptr);
    codec_ = avcodec_alloc_context3(codec);
    if (stream_ == nullptr || codec_ == nullptr) return Fail();
    codec_->width = width_;
    codec_->height = height_;
    codec_->pix_fmt = AV_PIX_FMT_YUV420P;
    codec_->framerate = av_d2q(fps, 100000);
    codec_->time_base = av_inv_q(codec_->framerate);
    if (format_->oformat->flags & AVFMT_GLOBALHEADER) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* codec_options = nullptr;
    av_dict_set(&codec_options, "preset", "veryfast", 0);
    av_dict_set(&codec_options, "crf", "23", 0);
    const int opened = avcodec_open2(codec_, codec, &codec_options);
    av_dict_free(&codec_options);
    if (opened < 0 || avcodec_parameters_from_context(stream_->codecpar, codec_) < 0) return Fail();
    stream_->time_base = codec_->time_base;
    if (avio_open(&format_->pb, path_.c_str(), AVIO_FLAG_WRITE) < 0) return Fail();
    AVDictionary* mux_options = nullptr;
    av_dict_set(&mux_options, "movflags", "+faststart", 0);
    const int header = avformat_write_header(format_, &mux_options);
    av_dict_free(&mux_options);
    if (header < 0) return Fail();
    header_written_ = true;
    scaler_ = sws_getContext(width_, height_, AV_PIX_FMT_BGR24, width_, height_, AV_PIX_FMT_YUV420P, SWS_BILINEAR,
                             nullptr, nullptr, nullptr);
    frame_ = av_frame_alloc();
    packet_ = av_packet_alloc();
    if (scaler_ == nullptr || frame_ == nullptr || packet_ == nullptr) return Fail();
    frame_->format = AV_PIX_FMT_YUV420P;
    frame_->width = width_;
    frame_->height = height_;
    if (av_frame_get_buffer(frame_, 0) < 0) return Fail();
    open_ = true;
    return true;
  }

  void Write(const cv::Mat& bgr) override {
    if (!open_) throw std::runtime_error(path_ + ": H.264 encoder is closed");
    if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_)
      throw std::runtime_error(path_ + ": frame is not CV_8UC3 " + std::to_string(width_) + "x" + std::to_string(height_));
    // BGR -> YUV 4:2:0 into the frame, then encode and write what comes out.
    if (av_frame_make_writable(frame_) < 0) throw std::runtime_error(path_ + ": cannot reuse the video frame buffer");
    const uint8_t* src[1] = {bgr.data};
    const int src_stride[1] = {static_cast<int>(bgr.step[0])};
    sws_scale(scaler_, src, src_stride, 0, height_, frame_->data, frame_->linesize);
    frame_->pts = next_pts_++;
    if (avcodec_send_frame(codec_, frame_) < 0) throw std::runtime_error(path_ + ": libx264 refused frame " + std::to_string(frame_->pts));
    if (!WritePackets()) throw std::runtime_error(path_ + ": writing the MP4 failed");
  }

  void Release() override {
    // Flush the encoder and close the container once; then free everything. Never throws (it runs
    // in destructors): a failed flush loses the last frames (VideoWriter::Close still refuses an
    // empty file), as OpenCV's writer would.
    if (open_ && avcodec_send_frame(codec_, nullptr) >= 0) WritePackets();
    if (header_written_) av_write_trailer(format_);
    Free();
  }

 private:
  // Packets ready in the encoder, muxed in order; false when the muxer could not write one.
  bool WritePackets() {
    while (avcodec_receive_packet(codec_, packet_) == 0) {
      av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
      packet_->stream_index = stream_->index;
      const int written = av_interleaved_write_frame(format_, packet_);
      av_packet_unref(packet_);
      if (written < 0) return false;
    }
    return true;
  }

  bool Fail() {
    Free();
    return false;
  }

  void Free() {
    // Nothing is open after this: a later Release must not write a trailer into a freed container.
    open_ = false;
    header_written_ = false;
    if (scaler_) sws_freeContext(scaler_);
    scaler_ = nullptr;
    av_frame_free(&frame_);
    av_packet_free(&packet_);
    avcodec_free_context(&codec_);
    if (format_) {
      if (format_->pb) avio_closep(&format_->pb);
      avformat_free_context(format_);
      format_ = nullptr;
    }
  }

  std::string path_;
  int width_, height_;
  AVFormatContext* format_ = nullptr;
  AVStream* stream_ = nullptr;  // owned by format_
  AVCodecContext* codec_ = nullptr;
  SwsContext* scaler_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  int64_t next_pts_ = 0;
  bool header_written_ = false;
  bool open_ = false;
};

}  // namespace

std::unique_ptr<VideoEncoder> OpenH264Encoder(const std::string& path, double fps, int width_px, int height_px) {
  auto encoder = std::make_unique<H264Encoder>(path, width_px, height_px);
  if (!encoder->Open(fps)) return nullptr;
  return encoder;
}

}  // namespace twinpick::render
