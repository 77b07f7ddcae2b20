#pragma once
// `twinpick grasp-eval --merge DIR... --out OUT`: join the shards of one floating-hand grasp
// evaluation (run side by side or as a Slurm array) into one results.json / results.md, the
// same files a single run of all the scenes writes.
#include <string>
#include <vector>

namespace twinpick::workflows {

struct GraspEvalMergeSummary {
  int shards = 0;        // folders joined
  int shard_count = 1;   // N of the shards' i/N
  int trials = 0;
  bool complete = false; // every shard 0..N-1 present and each one finished
};

// Reads DIR/results.json of every folder (all shards of one configuration) and writes the joined
// results into out_dir. InputError naming the folder and field for a missing or malformed file,
// another configuration, a shard given twice or a different shard count, and -- unless
// allow_provenance_mismatch -- a provenance that differs in a field results depend on.
GraspEvalMergeSummary MergeGraspEvaluations(const std::vector<std::string>& dirs, const std::string& out_dir,
                                            bool allow_provenance_mismatch = false);

}  // namespace twinpick::workflows
