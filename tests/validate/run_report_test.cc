// `twinpick report`: the pre-flight page of a recorded run and the index of a folder of runs;
// the 3D replay checked in headless Chromium (no console errors, the slider's time moves the
// arm on screen, and the drawn TCP is where the run's log has it).
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/app/run_twinpick.h"
#include "tests/validate/chromium_page.h"
#include "tests/validate/validate_fixture.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::testing {
namespace {

namespace fs = std::filesystem;

// Two recorded runs of plan A (one with a small video, one without) and their reports, made once.
struct RecordedRuns {
  std::string folder, video_run, plain_run;
  RunResult replay_video, replay_plain, report_one, report_all;
  static RecordedRuns& Get() {
    static RecordedRuns* r = [] {
      ValidateWorld& w = ValidateWorld::Get();
      auto* p = new RecordedRuns();
      p->folder = w.dir + "/runs";
      fs::create_directories(p->folder);
      const std::string plan = w.dir + "/plan_a.json --scene " + w.dir + "/scene_a.json --recordings " + p->folder;
      p->replay_video = RunTwinpick("replay " + plan + " --video --width 320 --height 240 --fps 10");
      for (const auto& e : fs::directory_iterator(p->folder)) p->video_run = e.path().string();
      p->replay_plain = RunTwinpick("replay " + plan);
      for (const auto& e : fs::directory_iterator(p->folder))
        if (e.path().string() != p->video_run) p->plain_run = e.path().string();
      p->report_one = RunTwinpick("report " + p->video_run);
      p->report_all = RunTwinpick("report " + p->folder);
      return p;
    }();
    return *r;
  }
};

TEST(RunReport, OneRunGetsThePreflightPageWithTheReplayAndItsVideo) {
  RecordedRuns& r = RecordedRuns::Get();
  ASSERT_EQ(r.replay_video.exit_code, 0) << r.replay_video.output;
  ASSERT_EQ(r.report_one.exit_code, 0) << r.report_one.output;
  const std::string html = ReadText(r.video_run + "/report.html");
  EXPECT_NE(html.find("data-verdict=\"approved\""), std::string::npos);
  EXPECT_NE(html.find("<section id=\"replay3d\""), std::string::npos);
  EXPECT_NE(html.find("data:video/mp4;base64,"), std::string::npos);
  EXPECT_NE(html.find("data-check=\"physics\" data-status=\"PASS\""), std::string::npos);
  EXPECT_NE(html.find("the run recorded in"), std::string::npos) << "the physics must come from the recording";
}

TEST(RunReport, AFolderOfRunsGetsAnIndexWithThumbnailsAndLinks) {
  RecordedRuns& r = RecordedRuns::Get();
  ASSERT_EQ(r.report_all.exit_code, 0) << r.report_all.output;
  const std::string index = ReadText(r.folder + "/index.html");
  size_t rows = 0, thumbs = 0;
  for (size_t p = index.find("<tr class=\"run\""); p != std::string::npos; p = index.find("<tr class=\"run\"", p + 1)) ++rows;
  for (size_t p = index.find("data:image/png;base64,"); p != std::string::npos; p = index.find("data:image/png;base64,", p + 1))
    ++thumbs;
  EXPECT_EQ(rows, 2u);
  EXPECT_EQ(thumbs, 2u) << "the run without video gets a rendered thumbnail";
  EXPECT_NE(index.find("2 run(s): 2 approved"), std::string::npos);
  for (const auto& run : {r.video_run, r.plain_run}) {
    EXPECT_TRUE(fs::exists(run + "/report.html")) << run;
    EXPECT_NE(index.find("href=\"" + fs::path(run).filename().string() + "/report.html\""), std::string::npos) << run;
  }
}

TEST(RunReport, BadInputExitsTwoAndWritesNothing) {
  ValidateWorld& w = ValidateWorld::Get();
  const std::string empty = w.dir + "/no_runs_here";
  fs::create_directories(empty);
  const RunResult none = RunTwinpick("report " + empty);
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("holds no run directory"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(empty + "/index.html"));
  const RunResult missing = RunTwinpick("report " + w.dir + "/does_not_exist");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

// The viewer's canvas in a screenshot: the bounding box of its background colour.
cv::Rect CanvasRegion(const cv::Mat& shot) {
  cv::Mat mask;
  cv::inRange(shot, cv::Scalar(238, 234, 230), cv::Scalar(242, 238, 234), mask);  // #e8ecf0 in BGR, +-2
  return cv::boundingRect(mask);
}

std::array<double, 3> ParseTcp(const std::string& dom) {
  const std::string key = "data-tcp=\"";
  const size_t p = dom.find(key);
  std::array<double, 3> xyz{1e9, 1e9, 1e9};
  if (p == std::string::npos) return xyz;
  std::istringstream in(dom.substr(p + key.size(), 64));
  in >> xyz[0] >> xyz[1] >> xyz[2];
  return xyz;
}


// A page that loads the report in an iframe, moves its time slider to t_s (an "input" event, as a
// drag does) and copies the viewer's state read-out into its own <body> attributes.
std::string SliderDriverPage(const std::string& dir, const std::string& report_name, double t_s) {
  const std::string path = dir + "/slider_" + std::to_string(static_cast<int>(t_s * 1000)) + ".html";
  std::ofstream(path) << "<!DOCTYPE html><html><body style=\"margin:0\"><iframe id=\"f\" src=\"" << report_name
                      << "\" style=\"width:1260px;height:1380px;border:0\"></iframe><script>\n"
                      << "const f = document.getElementById('f');\n"
                      << "f.addEventListener('load', () => {\n"
                      << "  const doc = f.contentDocument, slider = doc.getElementById('replay-slider');\n"
                      << "  slider.value = " << t_s << "; slider.dispatchEvent(new Event('input'));\n"
                      << "  const st = doc.getElementById('replay-state');\n"
                      << "  document.body.dataset.ready = doc.getElementById('replay3d').dataset.ready;\n"
                      << "  document.body.dataset.t = st.dataset.t; document.body.dataset.tcp = st.dataset.tcp;\n"
                      << "});\n</script></body></html>\n";
  return path;
}

// An attribute of the driver page's <body> (a copy of the viewer's state read-out).
std::string BodyAttr(const std::string& dom, const std::string& name) {
  const size_t body = dom.find("<body");
  const std::string key = name + "=\"";
  const size_t p = dom.find(key, body);
  if (body == std::string::npos || p == std::string::npos) return "";
  return dom.substr(p + key.size(), dom.find('"', p + key.size()) - p - key.size());
}

TEST(RunReport, TheReplaySliderMovesTheArmToTheLoggedPoses) {
  RecordedRuns& r = RecordedRuns::Get();
  ASSERT_EQ(r.report_one.exit_code, 0) << r.report_one.output;
  if (!HaveChromium()) GTEST_SKIP() << "chromium not installed (apt-get install chromium): headless page checks skipped";
  const twin::TrajectoryLog log = twin::ReadLogJson(r.video_run + "/log.json");
  const double t_a = 0.5, t_b = 0.5 * log.planned.back().t_s;
  // Two pages drive the slider; a third opens the report at t_b through the address (#t=).
  const std::vector<std::string> pages = {SliderDriverPage(r.video_run, "report.html", t_a),
                                          SliderDriverPage(r.video_run, "report.html", t_b),
                                          r.video_run + "/report.html#t=" + std::to_string(t_b)};
  const auto loaded = LoadInChromium(pages, "--allow-file-access-from-files");
  std::array<std::array<double, 3>, 2> tcp{};
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(loaded[i].console, "") << "console messages at page " << i;
    ASSERT_EQ(BodyAttr(loaded[i].dom, "data-ready"), "yes") << "3D replay not started\n" << loaded[i].dom.substr(0, 600);
    // The drawn TCP is the log's at the frame shown (float32 joint values: well under a millimetre).
    const double t_shown = std::stod(BodyAttr(loaded[i].dom, "data-t"));
    EXPECT_NEAR(t_shown, i == 0 ? t_a : t_b, 0.05);
    std::istringstream in(BodyAttr(loaded[i].dom, "data-tcp"));
    in >> tcp[i][0] >> tcp[i][1] >> tcp[i][2];
    const twin::ExecutedSample* nearest = &log.executed.front();
    for (const auto& s : log.executed)
      if (std::abs(s.t_s - t_shown) < std::abs(nearest->t_s - t_shown)) nearest = &s;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(tcp[i][k], nearest->X_WT.p_m[k], 0.002) << "page " << i << " axis " << k;
  }
  // The address opens the same moment the slider shows.
  EXPECT_EQ(loaded[2].console, "");
  const std::array<double, 3> by_address = ParseTcp(loaded[2].dom);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(by_address[k], tcp[1][k], 1e-4);
  // The arm moved between the two times, on the page and on screen.
  const double moved_m = std::hypot(tcp[0][0] - tcp[1][0], tcp[0][1] - tcp[1][1], tcp[0][2] - tcp[1][2]);
  EXPECT_GT(moved_m, 0.05);
  ASSERT_FALSE(loaded[0].screenshot.empty());
  ASSERT_FALSE(loaded[1].screenshot.empty());
  const cv::Rect canvas = CanvasRegion(loaded[0].screenshot);
  ASSERT_GT(canvas.area(), 400 * 200) << "viewer canvas not found in the screenshot";
  cv::Mat diff, changed;
  cv::absdiff(loaded[0].screenshot(canvas), loaded[1].screenshot(canvas), diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  cv::threshold(diff, changed, 30, 255, cv::THRESH_BINARY);
  EXPECT_GT(cv::countNonZero(changed), 2000) << "the arm did not move on screen";
  // Above the canvas the page is the same (same report, only the time differs).
  cv::Mat top;
  cv::absdiff(loaded[0].screenshot(cv::Rect(0, 0, loaded[0].screenshot.cols, std::max(1, canvas.y - 2))),
              loaded[1].screenshot(cv::Rect(0, 0, loaded[1].screenshot.cols, std::max(1, canvas.y - 2))), top);
  EXPECT_EQ(cv::countNonZero(top.reshape(1)), 0);
}

}  // namespace
}  // namespace twinpick::testing
