#pragma once
// Run identifiers and the run directory recordings/<run-id>/ that one execution writes.
//
// Crash safety: a run is written into recordings/.<run-id>.partial and renamed to
// recordings/<run-id> only by Commit(). A run that crashes or throws therefore never leaves a
// half-written directory under its final name; a leftover ".<run-id>.partial" directory is
// debris of a crashed run and may be deleted. An uncommitted RunDir removes its partial
// directory when destroyed.
#include <string>

namespace twinpick::twin {

// Current UTC time as ISO 8601 with milliseconds, e.g. "2024-05-01T12:34:56.789Z".
std::string UtcNowIso8601();

// A fresh run id: "<UTC yyyymmddThhmmssZ>_<label>_<6 hex>", e.g. "20240501T123456Z_pick_3fa9c1".
// The label is made filesystem-safe (characters other than [A-Za-z0-9_-] become '-', at most
// 40 characters, empty -> "run"); the random suffix keeps ids made in the same second apart.
std::string NewRunId(const std::string& label);

// The run directory. Files are written into path() (the partial directory) and published
// together by Commit().
class RunDir {
 public:
  // Creates recordings_dir (if needed) and recordings_dir/.<run_id>.partial. Throws
  // std::runtime_error naming the directory when run_id is not filesystem-safe, when
  // recordings_dir/<run_id> (or the partial directory) already exists, or when creation fails.
  RunDir(const std::string& recordings_dir, const std::string& run_id);
  ~RunDir();
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;

  const std::string& run_id() const { return run_id_; }
  // Where files go now: the partial directory before Commit(), the final one after.
  const std::string& path() const { return committed_ ? final_path_ : partial_path_; }
  // path()/name.
  std::string File(const std::string& name) const;
  const std::string& final_path() const { return final_path_; }
  const std::string& partial_path() const { return partial_path_; }
  bool committed() const { return committed_; }

  // Rename the partial directory to recordings_dir/<run_id>. Throws std::runtime_error naming
  // the final path when it exists meanwhile or the rename fails (the partial directory is then
  // kept until destruction, which removes it).
  void Commit();

 private:
  std::string run_id_;
  std::string final_path_;
  std::string partial_path_;
  bool committed_ = false;
};

}  // namespace twinpick::twin
