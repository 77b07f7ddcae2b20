// An installed twinpick: `cmake --install` to a temporary prefix, the prefix moved elsewhere,
// then `twinpick demo --no-video` and one eval scene run from the moved copy without touching
// the source tree (checked with strace where it can trace); and the Debian package from CPack
// with its runtime dependencies, unpacked and run the same way.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/app/run_twinpick.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;
using testing::RunShell;

class InstalledCopyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("twinpick_install_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "work");
    can_trace_ = RunShell("strace -f -o /dev/null true").exit_code == 0;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  // Runs an installed program in root_/work with a clean environment (no TWINPICK_* paths);
  // under strace when it works, failing on any file access inside the source tree.
  RunResult RunInstalled(const fs::path& exe, const std::string& args, const std::string& name) {
    const fs::path trace = root_ / (name + ".strace");
    const std::string prefix = can_trace_ ? "strace -f -qq -e trace=%file -o " + trace.string() + " " : std::string();
    const RunResult r = RunShell("cd " + (root_ / "work").string() + " && env -u TWINPICK_DATA_DIR -u TWINPICK_MODULE_DIR " +
                                 prefix + exe.string() + " " + args);
    if (can_trace_) {
      std::ifstream in(trace);
      std::string line;
      const std::string source = std::string(TWINPICK_SOURCE_DIR) + "/";
      while (std::getline(in, line)) {
        if (line.find("\"" + source) != std::string::npos) {
          ADD_FAILURE() << name << ": the installed program touched the source tree: " << line;
          break;
        }
      }
    }
    return r;
  }

  fs::path root_;
  bool can_trace_ = false;
};

TEST_F(InstalledCopyTest, MovedInstallRunsTheDemoAndAnEvalScene) {
  if (!can_trace_) std::cerr << "[ note ] strace cannot trace here: the source-tree check is skipped, the runs are not\n";
  // Install, then move the prefix: nothing may point back at the build or the first prefix.
  const RunResult install = RunShell(std::string(TWINPICK_CMAKE_COMMAND) + " --install " + TWINPICK_BINARY_DIR +
                                     " --prefix " + (root_ / "prefix").string());
  ASSERT_EQ(install.exit_code, 0) << install.output;
  fs::rename(root_ / "prefix", root_ / "moved");
  const fs::path exe = root_ / "moved" / "bin" / "twinpick";
  ASSERT_TRUE(fs::is_regular_file(root_ / "moved" / "share" / "twinpick" / "mjcf" / "cell.xml"));
  ASSERT_TRUE(fs::is_regular_file(root_ / "moved" / "lib" / "twinpick" / "libtwinpick_torch.so"));

  const RunResult demo = RunInstalled(exe, "demo --no-video", "demo");
  ASSERT_EQ(demo.exit_code, 0) << demo.output;
  // Recordings go to the working folder (the share folder is the program's data, read-only).
  ASSERT_TRUE(fs::is_directory(root_ / "work" / "recordings")) << demo.output;

  const RunResult eval = RunInstalled(exe,
                                      "eval --planner diffusion --scenario 1 --scenes 1 --seed 7 --min-objects 1 "
                                      "--max-objects 1 --threads 1 --out eval1",
                                      "eval");
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  const nlohmann::json results = nlohmann::json::parse(testing::ReadText(root_ / "work" / "eval1" / "results.json"));
  EXPECT_GE(results.at("summary").at("trials").get<int>(), 1);
  // The weights came from the moved copy, and the provenance says so.
  EXPECT_EQ(results.at("provenance").at("weights").get<std::string>().rfind((root_ / "moved").string(), 0), 0u)
      << results.at("provenance").dump();
}

TEST_F(InstalledCopyTest, DebianPackageDependsOnTheRuntimeLibrariesAndRunsUnpacked) {
  // cpack from the build's own configuration, into a temporary folder.
  const RunResult pack = RunShell("cd " + root_.string() + " && cpack --config " + TWINPICK_BINARY_DIR +
                                  "/CPackConfig.cmake -G DEB -B " + (root_ / "pkg").string());
  ASSERT_EQ(pack.exit_code, 0) << pack.output;
  fs::path deb;
  for (const auto& e : fs::directory_iterator(root_ / "pkg"))
    if (e.path().extension() == ".deb") deb = e.path();
  ASSERT_FALSE(deb.empty()) << pack.output;

  // Its dependencies: the runtime packages of what the README installs (shlibdeps) + Mesa EGL.
  const RunResult depends = RunShell("dpkg-deb -f " + deb.string() + " Depends");
  ASSERT_EQ(depends.exit_code, 0) << depends.output;
  for (const char* package : {"libmujoco", "libtorch", "libopencv-core", "libompl", "libfcl", "libassimp", "libegl-mesa0"})
    EXPECT_NE(depends.output.find(package), std::string::npos) << package << " missing from Depends: " << depends.output;

  // Unpacked anywhere, it runs: version and a validate of the demo's plan.
  const RunResult unpack = RunShell("dpkg-deb -x " + deb.string() + " " + (root_ / "root").string());
  ASSERT_EQ(unpack.exit_code, 0) << unpack.output;
  const fs::path exe = root_ / "root" / "usr" / "bin" / "twinpick";
  const RunResult version = RunInstalled(exe, "--version", "version");
  ASSERT_EQ(version.exit_code, 0) << version.output;
  EXPECT_NE(version.output.find("commit"), std::string::npos) << version.output;
  const RunResult demo = RunInstalled(exe, "demo --no-video", "deb_demo");
  EXPECT_EQ(demo.exit_code, 0) << demo.output;
}

}  // namespace
}  // namespace twinpick
