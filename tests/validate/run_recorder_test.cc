// The run's video (issue 16): a caption with time and phase, a closing card with the verdict,
// the 2x2 layout; and the sizes and flags checked before anything is rendered.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/input_error.h"
#include "tests/render/skip_without_egl.h"
#include "tests/validate/crafted_plans.h"
#include "tests/validate/validate_fixture.h"
#include "twin/executor.h"
#include "workflows/validation/run_recorder.h"

namespace twinpick::testing {
namespace {

namespace fs = std::filesystem;

// Record a 1 s arm move of scene A with the given look; the last frame and the frame count.
struct Recording {
  cv::Mat first, last;
  int frames = 0;
};
Recording Record(const workflows::VideoOptions& look, const std::string& name, bool with_verdict) {
  ValidateWorld& w = ValidateWorld::Get();
  std::array<double, 7> q1 = Ready();
  q1[0] += 0.4;
  const twinpick::JointTrajectory plan = QuinticMove(Ready(), q1, 1.0, 0.01);
  const std::string dir = w.dir + "/rec_" + name;
  fs::create_directories(dir);
  workflows::RunRecorder recorder(w.scene_a, plan, look, dir + "/video.mp4", dir);
  twin::DataPtr d = twin::MakeData(*w.model);
  mj_forward(w.model.get(), d.get());
  twin::ExecuteTrajectory(*w.model, *d, w.idx, plan, twin::ExecutorOptions{},
                          [&recorder](const mjData& dd) { recorder.AddFrame(dd); }, 1.0 / look.fps);
  twin::Verdict verdict;
  verdict.success = false;
  verdict.reason = "crafted move, nothing picked";
  recorder.Finish(with_verdict ? &verdict : nullptr);
  Recording r;
  r.frames = recorder.frames();
  cv::VideoCapture video(dir + "/video.mp4");
  for (cv::Mat f; video.read(f);) {
    if (r.first.empty()) r.first = f.clone();
    r.last = f.clone();
  }
  return r;
}

// 320x240 at 10 fps: small and quick.
workflows::VideoOptions SmallLook() {
  workflows::VideoOptions look;
  look.width_px = 320;
  look.height_px = 240;
  look.fps = 10;
  return look;
}

TEST(RunRecorder, CaptionsAndTheVerdictCardAreDrawnAndCanBeTurnedOff) {
  SKIP_WITHOUT_EGL();
  workflows::VideoOptions look = SmallLook();
  const Recording with = Record(look, "captions", true);
  look.captions = false;
  const Recording without = Record(look, "plain", true);
  // The card holds the last frame 1.5 s; without captions there is no card.
  EXPECT_EQ(with.frames, without.frames + 15);
  ASSERT_FALSE(with.first.empty());
  ASSERT_FALSE(without.first.empty());
  // The caption (white text, top left) is in the captioned video only.
  const cv::Rect caption(0, 0, 200, 30);
  cv::Mat diff;
  cv::absdiff(with.first(caption), without.first(caption), diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(diff > 60), 100) << "no caption";
  // The card's red band (a failed verdict) at the bottom of the last frame.
  const cv::Mat band = with.last(cv::Rect(0, 200, 320, 40));
  const cv::Scalar mean = cv::mean(band);
  EXPECT_GT(mean[2], mean[1] + 40) << "no red verdict band";  // BGR: red above green
}

TEST(RunRecorder, QuadLayoutTilesFourViews) {
  SKIP_WITHOUT_EGL();
  workflows::VideoOptions look = SmallLook();
  look.layout = "quad";
  look.captions = false;
  const Recording quad = Record(look, "quad", false);
  ASSERT_FALSE(quad.first.empty());
  EXPECT_EQ(quad.first.cols, 320);
  EXPECT_EQ(quad.first.rows, 240);
  // Four different pictures: no two quadrants alike.
  std::vector<cv::Mat> tiles;
  for (int i = 0; i < 4; ++i) tiles.push_back(quad.first(cv::Rect((i % 2) * 160, (i / 2) * 120, 160, 120)));
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_GT(cv::norm(tiles[i], tiles[j], cv::NORM_L1) / (160.0 * 120 * 3), 8.0) << i << " " << j;
}

TEST(RunRecorder, BadLookFlagsAreRefused) {
  workflows::VideoOptions look;
  look.layout = "grid";
  EXPECT_THROW(look.Validate(), twinpick::InputError);
  look.layout = "quad";
  look.width_px = 322;  // even, but not divisible by 4
  EXPECT_THROW(look.Validate(), twinpick::InputError);
  look.width_px = 320;
  look.msaa_samples = 32;
  EXPECT_THROW(look.Validate(), twinpick::InputError);
  look.msaa_samples = 4;
  EXPECT_NO_THROW(look.Validate());
}

}  // namespace
}  // namespace twinpick::testing
