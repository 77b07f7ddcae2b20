#pragma once
// Where the shipped data lives: mjcf/ and assets/ under the data directory.
#include <string>

namespace twinpick::twin {

// $TWINPICK_DATA_DIR when set; else <prefix>/share/twinpick when the running program is an
// installed copy (<prefix>/bin/twinpick, `cmake --install` or the Debian package); else the
// source tree the binary was built from.
std::string DataDir();
std::string MjcfDir();    // DataDir()/mjcf
std::string AssetsDir();  // DataDir()/assets

// The running executable's folder ("" when /proc/self/exe cannot be read).
std::string ExecutableDir();
// <exe>/../share/twinpick when it holds mjcf/cell.xml, else "".
std::string InstalledDataDir();

}  // namespace twinpick::twin
