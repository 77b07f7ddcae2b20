// `twinpick preflight`: one self-contained HTML file with the verdict; the page checked in
// headless Chromium (no console errors, the verdict element right, a non-blank screenshot).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/app/run_twinpick.h"
#include "tests/validate/chromium_page.h"
#include "tests/validate/crafted_plans.h"
#include "tests/validate/validate_fixture.h"

namespace twinpick::testing {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Two reports, made once: the oracle's plan planned now (approved), and the plan for scene A
// validated against scene B (rejected).
struct Reports {
  std::string approved_dir, rejected_dir, approved_html, rejected_html, robust_dir, robust_html;
  RunResult approved_run, rejected_run, robust_run;
  static Reports& Get() {
    static Reports* r = [] {
      ValidateWorld& w = ValidateWorld::Get();
      auto* p = new Reports();
      const std::string video = " --width 320 --height 240 --fps 10";
      p->approved_dir = w.dir + "/preflight_ok";
      p->rejected_dir = w.dir + "/preflight_bad";
      fs::create_directories(p->approved_dir);
      fs::create_directories(p->rejected_dir);
      p->approved_html = p->approved_dir + "/report.html";
      p->rejected_html = p->rejected_dir + "/report.html";
      p->approved_run = RunTwinpick("preflight --scene " + w.dir + "/scene_a.json -o " + p->approved_html + video);
      // Rejected: the plan for scene A against scene B (no physics: the checks run, the twin is skipped).
      p->rejected_run = RunTwinpick("preflight --scene " + w.SceneBFile() + " --plan " + w.dir + "/plan_a.json -o " +
                                    p->rejected_html + video);
      // Monte Carlo under a cell 4 cm off (issue 14): rejected, with the worst trial's video.
      p->robust_dir = w.dir + "/preflight_mc";
      fs::create_directories(p->robust_dir);
      p->robust_html = p->robust_dir + "/report.html";
      std::ofstream(w.dir + "/loose_cell.json") << R"({"object_position_sigma_m": 0.04})";
      p->robust_run = RunTwinpick("preflight --scene " + w.dir + "/scene_a.json --plan " + w.dir + "/plan_a.json --trials 6 " +
                                  "--threads 2 --uncertainty " + w.dir + "/loose_cell.json -o " + p->robust_html + video);
      return p;
    }();
    return *r;
  }
};

// The two files: exit codes, one file each, the verdict element, everything inline.
void CheckReportFiles() {
  Reports& r = Reports::Get();
  EXPECT_EQ(r.approved_run.exit_code, 0) << r.approved_run.output;
  EXPECT_EQ(r.rejected_run.exit_code, 1) << r.rejected_run.output;
  for (const auto& dir : {r.approved_dir, r.rejected_dir}) {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    EXPECT_EQ(n, 1u) << dir;
  }
  const std::string ok = ReadText(r.approved_html), bad = ReadText(r.rejected_html);
  EXPECT_NE(ok.find("id=\"verdict\" class=\"verdict approved\" data-verdict=\"approved\""), std::string::npos);
  EXPECT_NE(bad.find("id=\"verdict\" class=\"verdict rejected\" data-verdict=\"rejected\""), std::string::npos);
  // Self-contained: plots, keyframes, video inline; nothing fetched from outside.
  EXPECT_NE(ok.find("<svg"), std::string::npos);
  EXPECT_NE(ok.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(ok.find("data:video/mp4;base64,"), std::string::npos);
  // Nothing fetched: no src/href/url() outside the page (namespace strings in SVG and three.js are not fetches).
  for (const char* fetch : {"src=\"http", "href=\"http", "url(http", "src=\"//", "import(", "fetch("})
    EXPECT_EQ(ok.find(fetch), std::string::npos) << fetch;
  // The only scripts: the 3D replay's data and its viewer, both inline (issue 16).
  for (const std::string* page : {&ok, &bad}) {
    size_t scripts = 0;
    for (size_t p = page->find("<script"); p != std::string::npos; p = page->find("<script", p + 1)) ++scripts;
    EXPECT_EQ(scripts, 2u);
    EXPECT_EQ(page->find("<script src"), std::string::npos);
    EXPECT_NE(page->find("<section id=\"replay3d\""), std::string::npos);
  }
  EXPECT_NE(bad.find("recorded for another scene"), std::string::npos);
  // The robustness section: probability, classes, influences, outcome strips, the worst trial filmed.
  EXPECT_EQ(r.robust_run.exit_code, 1) << r.robust_run.output;
  const std::string mc = ReadText(r.robust_html);
  EXPECT_NE(mc.find("id=\"robustness\" data-approved=\"false\""), std::string::npos);
  EXPECT_NE(mc.find("id=\"mc-influences\""), std::string::npos);
  EXPECT_NE(mc.find("class=\"strip\""), std::string::npos);
  EXPECT_NE(mc.find("id=\"worst-video\""), std::string::npos);
  EXPECT_NE(mc.find("data-check=\"monte_carlo\" data-status=\"FAIL\""), std::string::npos);
  EXPECT_NE(bad.find("data-check=\"scene\" data-status=\"FAIL\""), std::string::npos);
}

TEST(Preflight, MalformedInputExitsTwoAndWritesNoReport) {
  ValidateWorld& w = ValidateWorld::Get();
  const std::string dir = w.dir + "/preflight_malformed";
  fs::create_directories(dir);
  std::ofstream(dir + "/bad.csv") << "t_s,q1\n";
  const RunResult r = RunTwinpick("preflight --scene " + w.dir + "/scene_a.json --plan " + dir + "/bad.csv -o " + dir +
                                  "/report.html");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
}

// The approved report, the rejected one, and a control page with deliberate console errors.
const std::vector<PageCheck>& ChromiumPages() {
  static const std::vector<PageCheck> pages = [] {
    Reports& r = Reports::Get();
    const std::string control = ValidateWorld::Get().dir + "/control.html";
    std::ofstream(control) << "<html><body><p>x</p><script>console.error('deliberate'); nosuchfn();</script></body></html>";
    return LoadInChromium({r.approved_html, r.rejected_html, control, r.robust_html});
  }();
  return pages;
}

// One test (ctest runs each test in its own process: the two preflight runs are made once).
TEST(Preflight, WritesOneSelfContainedHtmlThatLoadsCleanlyInChromium) {
  CheckReportFiles();
  if (!HaveChromium()) GTEST_SKIP() << "chromium not installed (apt-get install chromium): headless page checks skipped";
  const std::vector<PageCheck>& pages = ChromiumPages();
  // The detector itself: the control page's console error must be caught.
  EXPECT_NE(pages.at(2).console.find("deliberate"), std::string::npos) << pages.at(2).console;
  struct Case {
    size_t page;
    std::string word;
    int r, g, b;  // banner colour
  };
  for (const Case& c : {Case{0, "approved", 0x1e, 0x8e, 0x3e}, Case{1, "rejected", 0xc5, 0x22, 0x1f},
                        Case{3, "rejected", 0xc5, 0x22, 0x1f}}) {
    const PageCheck& p = pages.at(c.page);
    EXPECT_EQ(p.console, "") << c.word << ": console messages";
    EXPECT_NE(p.dom.find("id=\"verdict\""), std::string::npos) << c.word;
    EXPECT_NE(p.dom.find("data-verdict=\"" + c.word + "\""), std::string::npos) << c.word;
    ASSERT_FALSE(p.screenshot.empty()) << c.word << ": no screenshot";
    cv::Scalar mean, stddev;
    cv::meanStdDev(p.screenshot, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 15.0) << c.word << ": blank screenshot";
    EXPECT_GT(CountColour(p.screenshot, c.r, c.g, c.b), 5000) << c.word << ": verdict banner not visible";
    // The 3D replay started (WebGL in headless Chromium: SwiftShader) and drew its timeline.
    EXPECT_NE(p.dom.find("id=\"replay3d\" data-ready=\"yes\""), std::string::npos) << c.word << ": 3D replay not started";
    EXPECT_NE(p.dom.find("class=\"phase-band"), std::string::npos) << c.word;
  }
  // Markers: the approved plan's gripper events and closest clearance; the rejected plan's failed checks.
  const std::string& ok = pages.at(0).dom;
  for (const char* kind : {"close", "open", "clearance"})
    EXPECT_NE(ok.find(std::string("class=\"marker marker-") + kind + "\""), std::string::npos) << kind;
  EXPECT_EQ(ok.find("class=\"marker marker-violation\""), std::string::npos);
  EXPECT_NE(pages.at(1).dom.find("class=\"marker marker-violation\""), std::string::npos);
  EXPECT_NE(pages.at(3).dom.find("class=\"marker marker-violation\""), std::string::npos);
}

}  // namespace
}  // namespace twinpick::testing
