#include "workflows/report/provenance.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <sstream>
#include <thread>

#include "common/build_info.h"
#include "common/input_error.h"
#include "common/sha256.h"
#include "twin/object_catalog.h"

namespace twinpick::workflows {
namespace {

// One hash over the catalogue as loaded: every descriptor's fields and its mesh file's bytes,
// train list then eval list, so a changed mesh or mass changes the hash.
std::string CatalogSha256(const twin::ObjectCatalog& catalog) {
  Sha256 h;
  for (const auto* list : {&catalog.train, &catalog.eval}) {
    h.Update(list == &catalog.train ? std::string("train\n") : std::string("eval\n"));
    for (const auto& d : *list) {
      std::ostringstream fields;
      fields.precision(17);
      fields << d.name << '\n' << d.category << '\n' << d.scale << ' ' << d.mass_kg << ' ' << d.friction << ' '
             << d.upright_axis_O.x() << ' ' << d.upright_axis_O.y() << ' ' << d.upright_axis_O.z() << '\n';
      h.Update(fields.str());
      h.Update(Sha256File(d.mesh_path) + "\n");
    }
  }
  return h.HexDigest();
}

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace

nlohmann::json MakeProvenance(const ProvenanceInputs& inputs) {
  const BuildInfo& build = GetBuildInfo();
  nlohmann::json j = {{"program_version", build.version},
                      {"git_commit", build.git_commit},
                      {"build_type", build.build_type},
                      {"compiler", build.compiler}};
  // The inputs that decide results: weights and objects, by content.
  j["weights"] = inputs.weights_path.empty() ? "none" : inputs.weights_path;
  j["weights_sha256"] = inputs.weights_path.empty() ? "none" : Sha256File(inputs.weights_path);
  if (inputs.catalog_arg == "-") {
    j["catalog"] = "none";
    j["catalog_sha256"] = "none";
  } else {
    j["catalog"] = inputs.catalog_arg.empty() ? "shipped (assets/objects/catalog.json)" : inputs.catalog_arg;
    j["catalog_sha256"] = CatalogSha256(twin::LoadObjectsArgument(inputs.catalog_arg));
  }
  // Where and how it ran (results do not depend on these).
  j["threads"] = inputs.threads;
  j["machine_cores"] = static_cast<int>(std::thread::hardware_concurrency());
  j["host"] = HostName();
  j["command"] = inputs.command;
  j["written_utc"] = NowUtc();
  return j;
}

const std::vector<std::string>& ProvenanceResultFields() {
  static const std::vector<std::string> fields = {"program_version", "git_commit", "build_type", "weights_sha256",
                                                  "catalog_sha256"};
  return fields;
}

std::string ProvenanceDifference(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_object() || !b.is_object()) return "provenance: missing (written by a twinpick without provenance)";
  for (const auto& field : ProvenanceResultFields()) {
    const nlohmann::json va = a.value(field, nlohmann::json()), vb = b.value(field, nlohmann::json());
    if (va != vb) return "provenance." + field + ": " + va.dump() + " vs " + vb.dump();
  }
  return "";
}

void RequireCheckpointProvenance(const nlohmann::json& header, const nlohmann::json& now, const std::string& path) {
  const std::string changed = ProvenanceDifference(header.value("provenance", nlohmann::json()), now);
  if (!changed.empty())
    throw InputError(path, "provenance",
                     "the checkpoint was written by another build or with other inputs (" + changed +
                         "); finish it with that build, or use another --out");
}

std::string ProvenanceMarkdown(const nlohmann::json& p) {
  if (!p.is_object()) return "Provenance: none recorded.\n";
  auto text = [&p](const char* key) { return p.contains(key) ? (p[key].is_string() ? p[key].get<std::string>() : p[key].dump()) : std::string("?"); };
  auto short_hash = [&](const char* key) { const std::string h = text(key); return h.size() > 12 ? h.substr(0, 12) : h; };
  std::ostringstream md;
  md << "Provenance: twinpick " << text("program_version") << ", commit `" << text("git_commit") << "`, "
     << text("build_type") << " build (" << text("compiler") << "); weights `" << text("weights") << "` (sha256 "
     << short_hash("weights_sha256") << "); objects " << text("catalog") << " (sha256 " << short_hash("catalog_sha256")
     << "); " << text("threads") << " planner thread(s) on " << text("machine_cores") << " core(s) of " << text("host")
     << "; written " << text("written_utc") << ".\n";
  return md.str();
}

}  // namespace twinpick::workflows
