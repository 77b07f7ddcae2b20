// Provenance in results files (workflows/report/provenance.h): what it records, merges that
// refuse results of another build or other inputs (unless told), checkpoints that refuse to
// be resumed by another build, and grasp-eval shards merged to the single run's table.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "tests/app/run_twinpick.h"
#include "twin/atomic_file.h"
#include "workflows/evaluation/eval_merge.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/report/provenance.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("twinpick_prov_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool IsSha256(const std::string& s) { return s.size() == 64 && s.find_first_not_of("0123456789abcdef") == std::string::npos; }

TEST(Provenance, RecordsBuildHashesMachineAndCommand) {
  workflows::EvaluationConfig config;
  config.planner = "diffusion";
  config.threads = 1;
  const nlohmann::json p = config.Provenance();
  EXPECT_EQ(p.at("program_version"), TWINPICK_VERSION);
  EXPECT_FALSE(p.at("git_commit").get<std::string>().empty());
  EXPECT_TRUE(IsSha256(p.at("weights_sha256"))) << p.dump();
  EXPECT_TRUE(IsSha256(p.at("catalog_sha256"))) << p.dump();
  EXPECT_EQ(p.at("threads"), 1);
  EXPECT_GE(p.at("machine_cores").get<int>(), 1);
  EXPECT_EQ(p.at("command"), config.Command());
  // The oracle loads no weights; another catalogue changes the catalogue hash.
  workflows::EvaluationConfig oracle;
  oracle.planner = "oracle";
  const nlohmann::json q = oracle.Provenance();
  EXPECT_EQ(q.at("weights_sha256"), "none");
  oracle.catalog = std::string(TWINPICK_SOURCE_DIR) + "/assets/objects/wide/catalog.json";
  EXPECT_NE(oracle.Provenance().at("catalog_sha256"), q.at("catalog_sha256"));
}

TEST(Provenance, DifferenceNamesTheFieldAndIgnoresMachineFields) {
  const nlohmann::json a = {{"program_version", "0.1.0"}, {"git_commit", "abc"}, {"build_type", "Release"},
                            {"weights_sha256", "w1"},      {"catalog_sha256", "c1"}, {"host", "node1"}, {"threads", 2}};
  nlohmann::json b = a;
  b["host"] = "node7";
  b["threads"] = 16;
  b["command"] = "another shard";
  EXPECT_EQ(workflows::ProvenanceDifference(a, b), "");
  b["weights_sha256"] = "w2";
  EXPECT_NE(workflows::ProvenanceDifference(a, b).find("provenance.weights_sha256"), std::string::npos);
  EXPECT_NE(workflows::ProvenanceDifference(a, nlohmann::json()).find("missing"), std::string::npos);
}

// Two shards of one evaluation written as results files with the given provenances.
void WriteShard(const fs::path& dir, int shard, const nlohmann::json& provenance) {
  workflows::EvaluationConfig config;
  config.planner = "oracle";
  config.scenes = 2;
  config.seed = 11;
  config.shard_index = shard;
  config.shard_count = 2;
  workflows::TrialRecord t;
  t.scene_index = shard;
  t.scene_objects = 1;
  t.outcome = shard == 0 ? "success" : "drop";
  fs::create_directories(dir);
  twin::WriteFileAtomic((dir / "results.json").string(), workflows::ResultsJson(config, {t}, provenance).dump());
}

TEST(EvalMerge, RefusesAnotherBuildUnlessAllowedAndSaysSo) {
  const fs::path root = FreshDir("merge");
  workflows::EvaluationConfig oracle;
  oracle.planner = "oracle";
  const nlohmann::json ours = oracle.Provenance();
  nlohmann::json theirs = ours;
  theirs["git_commit"] = "0000000000000000000000000000000000000000";
  theirs["host"] = "elsewhere";
  WriteShard(root / "a", 0, ours);
  WriteShard(root / "b", 1, theirs);
  try {
    workflows::MergeEvaluations({(root / "a").string(), (root / "b").string()});
    ADD_FAILURE() << "merged results of two commits";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("b/results.json"), std::string::npos) << what;
    EXPECT_NE(what.find("provenance.git_commit"), std::string::npos) << what;
    EXPECT_NE(what.find("--allow-provenance-mismatch"), std::string::npos) << what;
  }
  // Told to, it joins them and writes the difference above the group.
  const auto groups = workflows::MergeEvaluations({(root / "a").string(), (root / "b").string()}, true);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_TRUE(groups[0].complete);
  ASSERT_EQ(groups[0].provenance_differences.size(), 1u);
  workflows::WriteMergedResults((root / "merged").string(), groups);
  const std::string md = testing::ReadText(root / "merged" / "results.md");
  EXPECT_NE(md.find("Provenance differs"), std::string::npos) << md;
  EXPECT_NE(md.find("Provenance: twinpick"), std::string::npos) << md;
  // Only the host differs: merged without a word.
  nlohmann::json host_only = ours;
  host_only["host"] = "elsewhere";
  WriteShard(root / "c", 1, host_only);
  EXPECT_NO_THROW(workflows::MergeEvaluations({(root / "a").string(), (root / "c").string()}));
  fs::remove_all(root);
}

TEST(EvalCheckpoint, AnotherBuildDoesNotResumeIt) {
  const fs::path root = FreshDir("checkpoint");
  workflows::EvaluationConfig config;
  config.planner = "oracle";
  config.scenes = 1;
  config.out_dir = root.string();
  nlohmann::json provenance = config.Provenance();
  provenance["git_commit"] = "1111111111111111111111111111111111111111";
  const nlohmann::json header = {{"schema", "twinpick.eval_checkpoint"}, {"version", 2},
                                 {"config", config.Identity()}, {"provenance", provenance}};
  twin::WriteFileAtomic((root / "checkpoint.jsonl").string(), header.dump() + "\n");
  std::ostringstream log;
  try {
    workflows::RunEvaluation(config, log);
    ADD_FAILURE() << "resumed another build's checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("provenance.git_commit"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root / "results.json"));
  fs::remove_all(root);
}

TEST(GraspEvalMerge, ShardsMergeToTheSingleRunsTable) {
  const fs::path root = FreshDir("grasp");
  const std::string flags = "grasp-eval --detector ff --scenes 3 --seed 21 --untrained-seed 3";
  for (const char* shard : {"0/2", "1/2"}) {
    const std::string name = std::string("shard") + shard[0];
    const auto r = testing::RunTwinpick(flags + " --shard " + shard + " --out " + (root / name).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto single = testing::RunTwinpick(flags + " --out " + (root / "single").string());
  ASSERT_EQ(single.exit_code, 0) << single.output;
  const auto merge = testing::RunTwinpick("grasp-eval --merge " + (root / "shard0").string() + " " + (root / "shard1").string() +
                                          " --out " + (root / "merged").string());
  ASSERT_EQ(merge.exit_code, 0) << merge.output;
  const nlohmann::json a = nlohmann::json::parse(testing::ReadText(root / "merged" / "results.json"));
  const nlohmann::json b = nlohmann::json::parse(testing::ReadText(root / "single" / "results.json"));
  EXPECT_TRUE(a.at("complete").get<bool>());
  ASSERT_EQ(a.at("trials").size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    for (const char* key : {"scene_index", "target_name", "outcome", "has_grasp"})
      EXPECT_EQ(a["trials"][i].at(key), b["trials"][i].at(key)) << i << " " << key;
  EXPECT_EQ(a.at("summary").at("successes"), b.at("summary").at("successes"));
  EXPECT_NE(testing::ReadText(root / "merged" / "results.md").find("95 % interval"), std::string::npos);
  // A shard of another configuration is refused, naming the field.
  const auto other = testing::RunTwinpick("grasp-eval --detector ff --scenes 3 --seed 22 --untrained-seed 3 --shard 1/2 --out " +
                                          (root / "other").string());
  ASSERT_EQ(other.exit_code, 0) << other.output;
  const auto bad = testing::RunTwinpick("grasp-eval --merge " + (root / "shard0").string() + " " + (root / "other").string() +
                                        " --out " + (root / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("config.seed"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(root / "bad" / "results.json"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace twinpick
