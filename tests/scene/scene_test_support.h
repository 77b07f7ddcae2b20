#pragma once
// Shared helpers for the scene tests: temporary folders, the shipped catalog, cached scenes.
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "twin/data_paths.h"
#include "twin/object_catalog.h"
#include "twin/scene.h"

namespace twinpick::twin::testing {

// A fresh folder under the system temp dir, removed at scope exit.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("twinpick_scene_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline std::string CatalogPath() { return AssetsDir() + "/objects/catalog.json"; }

inline const ObjectCatalog& ShippedCatalog() {
  static const ObjectCatalog catalog = LoadObjectCatalog(CatalogPath());
  return catalog;
}

// GenerateScene with default options, cached per (scenario, seed) for the whole test binary.
inline const Scene& CachedScene(int scenario, std::uint64_t seed) {
  static std::map<std::pair<int, std::uint64_t>, Scene> cache;
  const auto key = std::make_pair(scenario, seed);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, GenerateScene(scenario, seed, ShippedCatalog(), MjcfDir())).first;
  return it->second;
}

}  // namespace twinpick::twin::testing
