#pragma once
// What produced a results file (eval, grasp-eval, datagen, merged tables): program version and
// git commit, build type, the weights' and the object catalogue's SHA-256, thread counts, the
// machine's cores and name, the command and when. Merges refuse to join results whose
// provenance differs in a field that can change a result (ProvenanceDifference).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace twinpick::workflows {

struct ProvenanceInputs {
  std::string command;       // the command line that reproduces the run
  std::string weights_path;  // "" = the run used no network weights
  std::string catalog_arg;   // --objects / --catalog as given ("" = the shipped catalogue); "-" = none used
  int threads = 0;           // the run's planner threads as resolved (0 = not applicable)
};

// {"program_version", "git_commit", "build_type", "compiler", "weights", "weights_sha256",
//  "catalog", "catalog_sha256", "threads", "machine_cores", "host", "command", "written_utc"}.
// Hashing reads the weights file and every mesh of the catalogue (tens of ms).
nlohmann::json MakeProvenance(const ProvenanceInputs& inputs);

// The fields that must agree for two results to be joined (results depend on them):
// program_version, git_commit, build_type, weights_sha256, catalog_sha256.
const std::vector<std::string>& ProvenanceResultFields();

// "" when a and b agree on every result field; else a message naming the first field that
// differs and both values (a missing provenance block counts as differing).
std::string ProvenanceDifference(const nlohmann::json& a, const nlohmann::json& b);

// A checkpoint is resumed only by the same program with the same inputs (or its trials would mix
// results of two builds): InputError(path, "provenance", ...) naming the field that differs
// between the checkpoint header's "provenance" and `now`.
void RequireCheckpointProvenance(const nlohmann::json& header, const nlohmann::json& now, const std::string& path);

// Markdown lines for a results.md ("Provenance: ..." with commit, build, hashes, machine).
std::string ProvenanceMarkdown(const nlohmann::json& provenance);

}  // namespace twinpick::workflows
