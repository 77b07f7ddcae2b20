#pragma once
// Test helper: load pages in headless Chromium (Debian's `chromium`, WebGL through SwiftShader):
// the DOM after load, a screenshot, and the console lines.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace twinpick::testing {

namespace chromium_detail {
inline std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
// "a/report.html#t=2.5" -> work folder "a/report.html.chromium_t-2.5" (no fragment: ".chromium").
inline std::string WorkFolder(const std::string& page) {
  const size_t hash = page.find('#');
  if (hash == std::string::npos) return page + ".chromium";
  std::string tag = page.substr(hash + 1);
  for (char& c : tag)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.') c = '-';
  return page.substr(0, hash) + ".chromium_" + tag;
}
}  // namespace chromium_detail

inline bool HaveChromium() { return std::system("command -v chromium >/dev/null 2>&1") == 0; }

struct PageCheck {
  std::string console;  // Chromium's console lines (errors and any other message)
  std::string dom;
  cv::Mat screenshot;
};

// One Chromium run per page: the DOM after load (--dump-dom, stdout), a screenshot, and the
// console logged to stderr; all pages at once (Chromium's ~4 s start-up is mostly waiting).
// pages[i] may carry a fragment ("report.html#t=2.5"); each page gets its own work folder.
// extra_flags: more Chromium flags (e.g. --allow-file-access-from-files for a page that drives
// another one in an iframe).
inline std::vector<PageCheck> LoadInChromium(const std::vector<std::string>& pages, const std::string& extra_flags = "") {
  namespace fs = std::filesystem;
  std::vector<std::thread> runs;
  for (size_t i = 0; i < pages.size(); ++i) {
    const std::string work = chromium_detail::WorkFolder(pages[i]);
    fs::create_directories(work);
    const std::string flags = "--headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --no-first-run " +
                              extra_flags + " --user-data-dir=" + work;
    const size_t hash = pages[i].find('#');
    const std::string url = "file://" + fs::absolute(pages[i].substr(0, hash)).string() +
                            (hash == std::string::npos ? "" : pages[i].substr(hash));
    runs.emplace_back([=] {
      std::system(("chromium " + flags + " --enable-logging=stderr --v=0 --window-size=1280,1400 --screenshot=" + work +
                   "/shot.png --dump-dom '" + url + "' >" + work + "/dom.html 2>" + work + "/console.log").c_str());
    });
  }
  for (auto& t : runs) t.join();
  std::vector<PageCheck> out(pages.size());
  for (size_t i = 0; i < pages.size(); ++i) {
    const std::string work = chromium_detail::WorkFolder(pages[i]);
    std::istringstream lines(chromium_detail::Slurp(work + "/console.log"));
    for (std::string line; std::getline(lines, line);)
      // Every console line and uncaught error, except the GL driver's performance notes that
      // software WebGL (SwiftShader) logs when the compositor reads the canvas back: they come from
      // Chromium, not from the page (a WebGL error such as INVALID_OPERATION is still caught).
      if ((line.find("CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) &&
          line.find("GL Driver Message (OpenGL, Performance") == std::string::npos)
        out[i].console += line + "\n";
    out[i].screenshot = cv::imread(work + "/shot.png", cv::IMREAD_COLOR);
    out[i].dom = chromium_detail::Slurp(work + "/dom.html");
  }
  return out;
}

// Pixels within 40 of an RGB colour.
inline int CountColour(const cv::Mat& bgr, int r, int g, int b) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(std::max(0, b - 40), std::max(0, g - 40), std::max(0, r - 40)),
              cv::Scalar(std::min(255, b + 40), std::min(255, g + 40), std::min(255, r + 40)), mask);
  return cv::countNonZero(mask);
}

}  // namespace twinpick::testing
