// Video and keyframes: the MP4 decodes with the frame count, size and colours written; no
// partial or temporary file survives a writer destroyed without Close() or bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/input_error.h"
#include "twin/render/video_writer.h"

namespace twinpick::render {
namespace {
namespace fs = std::filesystem;

// A fresh, empty folder per test, removed afterwards.
class VideoWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twinpick_video_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }
  // Frame i: a solid colour that changes with i.
  static cv::Mat Frame(int i, int w, int h) {
    return cv::Mat(h, w, CV_8UC3, cv::Scalar(20 + 10 * i, 200 - 8 * i, 90));
  }

  fs::path dir_;
};

// Write 15 frames with the given codec list, decode and compare.
void WriteAndDecode(const fs::path& path, const std::vector<std::string>& codecs, std::string* codec_used) {
  constexpr int kFrames = 15, kW = 320, kH = 240;
  {
    VideoWriter writer(path.string(), kW, kH, 15.0, codecs);
    *codec_used = writer.Codec();
    for (int i = 0; i < kFrames; ++i) {
      writer.Write(cv::Mat(kH, kW, CV_8UC3, cv::Scalar(20 + 10 * i, 200 - 8 * i, 90)));
    }
    EXPECT_EQ(writer.FramesWritten(), kFrames);
    EXPECT_FALSE(fs::exists(path));  // nothing at the target before Close()
    writer.Close();
    EXPECT_TRUE(writer.IsClosed());
  }
  ASSERT_TRUE(fs::exists(path));
  cv::VideoCapture capture(path.string());
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)), kW);
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT)), kH);
  int decoded = 0;
  cv::Mat frame;
  while (capture.read(frame)) {
    ASSERT_EQ(frame.size(), cv::Size(kW, kH));
    // Lossy, but a solid colour survives within a few levels.
    const cv::Scalar mean = cv::mean(frame);
    EXPECT_NEAR(mean[0], 20 + 10 * decoded, 8.0) << "frame " << decoded;
    EXPECT_NEAR(mean[1], 200 - 8 * decoded, 8.0) << "frame " << decoded;
    ++decoded;
  }
  EXPECT_EQ(decoded, kFrames);
}

TEST_F(VideoWriterTest, DefaultCodecDecodes) {
  std::string codec;
  WriteAndDecode(dir_ / "run.mp4", {"avc1", "mp4v"}, &codec);
  EXPECT_TRUE(codec == "avc1" || codec == "mp4v") << codec;
  EXPECT_EQ(Entries(), std::vector<std::string>{"run.mp4"});
  std::printf("default codec: %s\n", codec.c_str());
}

TEST_F(VideoWriterTest, Mpeg4Decodes) {
  std::string codec;
  WriteAndDecode(dir_ / "mp4v.mp4", {"mp4v"}, &codec);
  EXPECT_EQ(codec, "mp4v");
  EXPECT_EQ(Entries(), std::vector<std::string>{"mp4v.mp4"});
}

TEST_F(VideoWriterTest, H264Decodes) {
  std::string codec;
  WriteAndDecode(dir_ / "avc1.mp4", {"avc1"}, &codec);
  EXPECT_EQ(codec, "avc1");
  EXPECT_EQ(Entries(), std::vector<std::string>{"avc1.mp4"});
}

TEST_F(VideoWriterTest, H264ComesFromTheFasterEncoderWithTheIndexFirst) {
  // avc1 goes through libavcodec directly (libx264 "veryfast", +faststart): the MP4's index (moov)
  // precedes the media data, which OpenCV's own writer never does.
  std::string codec;
  WriteAndDecode(dir_ / "fast.mp4", {"avc1"}, &codec);
  std::ifstream in(dir_ / "fast.mp4", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t moov = bytes.find("moov"), mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
  // libx264's own record of its settings: the veryfast preset's one reference frame.
  EXPECT_NE(bytes.find("x264 - core"), std::string::npos);
  EXPECT_NE(bytes.find(" ref=1 "), std::string::npos);
}

TEST_F(VideoWriterTest, DestroyedWithoutCloseLeavesNothing) {
  {
    VideoWriter writer((dir_ / "partial.mp4").string(), 64, 48, 10.0);
    for (int i = 0; i < 5; ++i) writer.Write(Frame(i, 64, 48));
    EXPECT_EQ(Entries().size(), 1u);  // the temporary file, not the target
    EXPECT_FALSE(fs::exists(dir_ / "partial.mp4"));
  }
  EXPECT_TRUE(Entries().empty());
}

TEST_F(VideoWriterTest, UnclosedWriterKeepsAnExistingTarget) {
  const fs::path target = dir_ / "old.mp4";
  std::ofstream(target) << "previous run";
  {
    VideoWriter writer(target.string(), 64, 48, 10.0);
    writer.Write(Frame(0, 64, 48));
  }
  std::ifstream in(target);
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "previous run");
  EXPECT_EQ(Entries(), std::vector<std::string>{"old.mp4"});
}

TEST_F(VideoWriterTest, CloseWithoutFramesThrowsAndLeavesNothing) {
  VideoWriter writer((dir_ / "empty.mp4").string(), 64, 48, 10.0);
  EXPECT_THROW(writer.Close(), std::runtime_error);
  EXPECT_TRUE(Entries().empty());
}

TEST_F(VideoWriterTest, BadInputIsRejected) {
  EXPECT_THROW(VideoWriter((dir_ / "run.avi").string(), 64, 48, 10.0), twinpick::InputError);
  EXPECT_THROW(VideoWriter((dir_ / "missing" / "run.mp4").string(), 64, 48, 10.0), twinpick::InputError);
  EXPECT_THROW(VideoWriter((dir_ / "run.mp4").string(), 64, 48, 0.0), twinpick::InputError);
  EXPECT_THROW(VideoWriter((dir_ / "run.mp4").string(), 0, 48, 10.0), twinpick::InputError);
  EXPECT_THROW(VideoWriter((dir_ / "run.mp4").string(), 64, 48, 10.0, {"h264x"}), twinpick::InputError);
  {
    VideoWriter writer((dir_ / "run.mp4").string(), 64, 48, 10.0);
    EXPECT_THROW(writer.Write(Frame(0, 32, 48)), std::invalid_argument);
    EXPECT_THROW(writer.Write(cv::Mat(48, 64, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  }
  EXPECT_TRUE(Entries().empty());
}

TEST_F(VideoWriterTest, KeyframePngRoundTrips) {
  cv::Mat image(48, 64, CV_8UC3);
  cv::randu(image, 0, 255);
  const fs::path path = dir_ / "key.png";
  WriteKeyframePng(path.string(), image);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.size(), image.size());
  ASSERT_EQ(back.type(), image.type());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
  EXPECT_EQ(Entries(), std::vector<std::string>{"key.png"});
  EXPECT_THROW(WriteKeyframePng((dir_ / "missing" / "key.png").string(), image), twinpick::InputError);
  EXPECT_THROW(WriteKeyframePng(path.string(), cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace twinpick::render
