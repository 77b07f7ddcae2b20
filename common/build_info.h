#pragma once
// What this binary was built from: written at build time by cmake/build_info.cmake (the git
// commit is re-read on every build, so it is never stale), recorded in every results file.

namespace twinpick {

struct BuildInfo {
  const char* version;     // the project version (CMakeLists.txt)
  const char* git_commit;  // full hash, "+dirty" appended when tracked files had changes; "unknown" outside git
  const char* build_type;  // CMAKE_BUILD_TYPE
  const char* compiler;    // compiler id and version
};

const BuildInfo& GetBuildInfo();

}  // namespace twinpick
