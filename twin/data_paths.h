#pragma once
// Where the shipped data lives: mjcf/ and assets/ under the data directory.
#include <string>

namespace twinpick::twin {

// $TWINPICK_DATA_DIR when set, else the source tree the binary was built from.
std::string DataDir();
std::string MjcfDir();    // DataDir()/mjcf
std::string AssetsDir();  // DataDir()/assets

}  // namespace twinpick::twin
