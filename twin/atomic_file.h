#pragma once
// Atomic output files: write under a unique temporary name in the target's directory, flush
// and fsync, then rename onto the final name. A reader (or a crash) never sees a half file.
#include <string>

namespace twinpick::twin {

// Write bytes to path atomically. On any failure the temporary file is removed, the target is
// left untouched, and std::runtime_error naming path is thrown.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// For writers that insist on opening a path themselves (cv::VideoWriter, cv::imwrite):
//   AtomicOutputPath out("run/video.mp4");
//   cv::VideoWriter w(out.temp_path(), ...); ... w.release();
//   out.Commit();
// The temporary name lives in the same directory and keeps the final extension (writers
// choose the container from it): "run/.video.tmp-<random>.mp4". It is reserved (created
// empty) at construction. Commit() fsyncs and renames it onto the final path; the destructor
// removes it when Commit() was not called or failed.
class AtomicOutputPath {
 public:
  // Throws std::runtime_error naming final_path when the temporary name cannot be reserved
  // (e.g. the directory does not exist).
  explicit AtomicOutputPath(std::string final_path);
  ~AtomicOutputPath();
  AtomicOutputPath(const AtomicOutputPath&) = delete;
  AtomicOutputPath& operator=(const AtomicOutputPath&) = delete;

  const std::string& temp_path() const { return temp_path_; }
  const std::string& final_path() const { return final_path_; }
  bool committed() const { return committed_; }

  // fsync the temporary file and rename it onto final_path. Throws std::runtime_error naming
  // final_path when the temporary file is missing or the rename fails (the destructor then
  // removes the temporary file).
  void Commit();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool committed_ = false;
};

// A temporary name next to final_path that does not exist yet, keeping final_path's extension:
// "<dir>/.<stem>.tmp-<16 hex>.<ext>". Exposed for tests and for RunDir.
std::string TempSiblingName(const std::string& final_path);

}  // namespace twinpick::twin
