#include "twin/trajectory_log_io.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "twin/atomic_file.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Writing: every double is checked for finiteness; the field name is built only on failure.

class JsonWriter {
 public:
  explicit JsonWriter(std::string source) : source_(std::move(source)) {}

  json Num(double v, const std::string& prefix, const char* leaf) const {
    if (!std::isfinite(v)) Fail(v, Join(prefix, leaf));
    return v;
  }

  template <std::size_t N>
  json Arr(const std::array<double, N>& a, const std::string& prefix, const char* leaf) const {
    json out = json::array();
    for (std::size_t i = 0; i < N; ++i) {
      if (!std::isfinite(a[i])) Fail(a[i], Join(prefix, leaf) + "[" + std::to_string(i) + "]");
      out.push_back(a[i]);
    }
    return out;
  }

  json Pose(const PoseWxyz& X, const std::string& prefix) const {
    return json{{"p_m", Arr(X.p_m, prefix, "p_m")}, {"quat_wxyz", Arr(X.quat_wxyz, prefix, "quat_wxyz")}};
  }

  static std::string Join(const std::string& prefix, const char* leaf) {
    return prefix.empty() ? std::string(leaf) : prefix + "." + leaf;
  }

 private:
  [[noreturn]] void Fail(double v, const std::string& field) const {
    throw std::runtime_error(source_ + ": field '" + field + "': " + (std::isnan(v) ? "NaN" : "an infinite value") +
                             " cannot be stored in a twinpick.log (JSON has no NaN/Inf; a valid log never holds one)");
  }
  std::string source_;
};

json MetaToJson(const LogMetadata& m, const JsonWriter& w) {
  json timings = json::object();
  for (const auto& [name, secs] : m.timings_s) timings[name] = w.Num(secs, "meta.timings_s", name.c_str());
  json j{{"run_id", m.run_id},
              {"created_utc", m.created_utc},
              {"model_hash", m.model_hash},
              {"seed", m.seed},
              {"scenario", m.scenario},
              {"scene_file", m.scene_file},
              {"planner", m.planner},
              {"planner_version", m.planner_version},
              {"target_object", m.target_object},
              {"world", m.world},
              {"timings_s", timings}};
  if (!m.validation.empty()) j["validation"] = m.validation;  // optional (issue 14)
  return j;
}

json PlannedToJson(const JointTrajectory& plan, const JsonWriter& w) {
  json out = json::array();
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const std::string p = "planned[" + std::to_string(i) + "]";
    out.push_back(json{{"t_s", w.Num(plan[i].t_s, p, "t_s")},
                       {"q_rad", w.Arr(plan[i].q_rad, p, "q_rad")},
                       {"gripper", w.Num(plan[i].gripper, p, "gripper")}});
  }
  return out;
}

json ExecutedToJson(const std::vector<ExecutedSample>& executed, const JsonWriter& w) {
  json out = json::array();
  for (std::size_t i = 0; i < executed.size(); ++i) {
    const ExecutedSample& s = executed[i];
    const std::string p = "executed[" + std::to_string(i) + "]";
    json objects = json::array();
    for (std::size_t k = 0; k < s.X_WO.size(); ++k)
      objects.push_back(w.Pose(s.X_WO[k], p + ".X_WO[" + std::to_string(k) + "]"));
    json e{{"t_s", w.Num(s.t_s, p, "t_s")},
           {"q_rad", w.Arr(s.q_rad, p, "q_rad")},
           {"qd_rad_s", w.Arr(s.qd_rad_s, p, "qd_rad_s")},
           {"gripper_cmd", w.Num(s.gripper_cmd, p, "gripper_cmd")},
           {"gripper_opening_m", w.Num(s.gripper_opening_m, p, "gripper_opening_m")},
           {"X_WT", w.Pose(s.X_WT, p + ".X_WT")},
           {"X_WO", objects}};
    if (s.has_finger_q) e["finger_q_rad"] = w.Arr(s.finger_q_rad, p, "finger_q_rad");
    out.push_back(std::move(e));
  }
  return out;
}

json ContactsToJson(const std::vector<ContactEvent>& contacts, const JsonWriter& w) {
  json out = json::array();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactEvent& c = contacts[i];
    out.push_back(json{{"t_s", w.Num(c.t_s, "contacts[" + std::to_string(i) + "]", "t_s")},
                       {"body_a", c.body_a},
                       {"body_b", c.body_b},
                       {"begin", c.begin}});
  }
  return out;
}

json TrackingToJson(const TrackingError& t, const JsonWriter& w) {
  return json{{"max_rad", w.Num(t.max_rad, "verdict.tracking", "max_rad")},
              {"median_rad", w.Num(t.median_rad, "verdict.tracking", "median_rad")},
              {"p95_rad", w.Num(t.p95_rad, "verdict.tracking", "p95_rad")},
              {"worst_joint", t.worst_joint},
              {"t_at_max_s", w.Num(t.t_at_max_s, "verdict.tracking", "t_at_max_s")},
              {"ref_speed_at_max_rad_s", w.Num(t.ref_speed_at_max_rad_s, "verdict.tracking", "ref_speed_at_max_rad_s")}};
}

json VerdictToJson(const Verdict& v, const JsonWriter& w) {
  json out{{"evaluated", v.evaluated},
              {"success", v.success},
              {"reason", v.reason},
              {"tilt_deg", w.Num(v.tilt_deg, "verdict", "tilt_deg")},
              {"place_error_m", w.Num(v.place_error_m, "verdict", "place_error_m")},
              {"on_rack", v.on_rack},
              {"touching_gripper", v.touching_gripper},
              {"dropped", v.dropped},
              {"arm_contacts", v.arm_contacts},
              {"joint_limit_violations", v.joint_limit_violations},
              {"contact_buffer_overflows", v.contact_buffer_overflows},
              {"constraint_buffer_overflows", v.constraint_buffer_overflows},
              {"findings", v.findings}};
  // Joint tracking (issue 11): only when the execution measured it.
  if (v.tracking.measured) out["tracking"] = TrackingToJson(v.tracking, w);
  return out;
}

json ToJson(const TrajectoryLog& log, const std::string& source) {
  const JsonWriter w(source);
  return json{{"schema", log.schema},
              {"version", log.version},
              {"meta", MetaToJson(log.meta, w)},
              {"planned", PlannedToJson(log.planned, w)},
              {"executed", ExecutedToJson(log.executed, w)},
              {"contacts", ContactsToJson(log.contacts, w)},
              {"verdict", VerdictToJson(log.verdict, w)}};
}

// Readable layout: top-level keys in schema order on their own lines, each element of a
// top-level array on one line. ToJson's top level holds exactly these keys.
std::string DumpReadable(const json& j) {
  std::string out = "{\n";
  bool first_key = true;
  for (const char* key : {"schema", "version", "meta", "planned", "executed", "contacts", "verdict"}) {
    const auto it = j.find(key);
    if (it == j.end()) continue;
    if (!first_key) out += ",\n";
    first_key = false;
    out += "  " + json(key).dump() + ": ";
    if (it->is_array() && !it->empty()) {
      out += "[\n";
      for (std::size_t i = 0; i < it->size(); ++i) out += (i ? ",\n    " : "    ") + (*it)[i].dump();
      out += "\n  ]";
    } else {
      std::string nested = it->dump(2);
      // Indent nested lines by the two spaces of the top level.
      for (std::size_t pos = nested.find('\n'); pos != std::string::npos; pos = nested.find('\n', pos + 3))
        nested.replace(pos, 1, "\n  ");
      out += nested;
    }
  }
  return out + "\n}\n";
}

// ---------------------------------------------------------------------------------------------
// Reading: each accessor names the field path in its error.

class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(source_, field, message);
  }

  static std::string Join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  void RequireObject(const json& v, const std::string& field) const {
    if (!v.is_object()) Fail(field.empty() ? "<root>" : field, std::string("expected an object, got ") + v.type_name());
  }

  // A required member of an object.
  const json& Req(const json& obj, const char* key, const std::string& prefix) const {
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(Join(prefix, key), "missing required field");
    return *it;
  }

  // Reject members outside the schema (typos in hand-written files).
  void OnlyKeys(const json& obj, std::initializer_list<const char*> keys, const std::string& prefix) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (!known) {
        std::string list;
        for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
        Fail(Join(prefix, it.key()), "unknown field (allowed here: " + list + ")");
      }
    }
  }

  double Double(const json& v, const std::string& field) const {
    if (!v.is_number()) Fail(field, std::string("expected a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(field, "expected a finite number");
    return d;
  }

  int Int(const json& v, const std::string& field, int min_value) const {
    if (!v.is_number_integer()) Fail(field, std::string("expected an integer, got ") + v.type_name());
    constexpr std::int64_t kMax = std::numeric_limits<int>::max();
    const bool in_range = v.is_number_unsigned()
                              ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(kMax) &&
                                    v.get<std::int64_t>() >= min_value
                              : v.get<std::int64_t>() >= min_value && v.get<std::int64_t>() <= kMax;
    if (!in_range)
      Fail(field, "expected an integer in [" + std::to_string(min_value) + ", " + std::to_string(kMax) + "], got " +
                      v.dump());
    return v.get<int>();
  }

  std::uint64_t U64(const json& v, const std::string& field) const {
    const bool ok = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
    if (!ok) Fail(field, std::string("expected an unsigned integer in [0, 2^64-1], got ") + v.dump());
    return v.get<std::uint64_t>();
  }

  std::string String(const json& v, const std::string& field) const {
    if (!v.is_string()) Fail(field, std::string("expected a string, got ") + v.type_name());
    return v.get<std::string>();
  }

  bool Bool(const json& v, const std::string& field) const {
    if (!v.is_boolean()) Fail(field, std::string("expected true or false, got ") + v.type_name());
    return v.get<bool>();
  }

  const json& Array(const json& v, const std::string& field) const {
    if (!v.is_array()) Fail(field, std::string("expected an array, got ") + v.type_name());
    return v;
  }

  template <std::size_t N>
  std::array<double, N> Fixed(const json& v, const std::string& field, const char* what) const {
    Array(v, field);
    if (v.size() != N)
      Fail(field, std::string(what) + ": expected " + std::to_string(N) + " values, got " + std::to_string(v.size()));
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = Double(v[i], field + "[" + std::to_string(i) + "]");
    return out;
  }

  PoseWxyz Pose(const json& v, const std::string& field) const {
    RequireObject(v, field);
    OnlyKeys(v, {"p_m", "quat_wxyz"}, field);
    PoseWxyz X;
    X.p_m = Fixed<3>(Req(v, "p_m", field), Join(field, "p_m"), "wrong position length");
    X.quat_wxyz = Fixed<4>(Req(v, "quat_wxyz", field), Join(field, "quat_wxyz"), "wrong quaternion length");
    return X;
  }

 private:
  std::string source_;
};

LogMetadata MetaFromJson(const json& v, const JsonReader& r) {
  const std::string p = "meta";
  r.RequireObject(v, p);
  r.OnlyKeys(v, {"run_id", "created_utc", "model_hash", "seed", "scenario", "scene_file", "planner",
                 "planner_version", "target_object", "world", "validation", "timings_s"}, p);
  LogMetadata m;
  m.run_id = r.String(r.Req(v, "run_id", p), "meta.run_id");
  m.created_utc = r.String(r.Req(v, "created_utc", p), "meta.created_utc");
  m.model_hash = r.String(r.Req(v, "model_hash", p), "meta.model_hash");
  m.seed = r.U64(r.Req(v, "seed", p), "meta.seed");
  m.scenario = r.Int(r.Req(v, "scenario", p), "meta.scenario", 0);
  m.scene_file = r.String(r.Req(v, "scene_file", p), "meta.scene_file");
  m.planner = r.String(r.Req(v, "planner", p), "meta.planner");
  m.planner_version = r.String(r.Req(v, "planner_version", p), "meta.planner_version");
  m.target_object = r.Int(r.Req(v, "target_object", p), "meta.target_object", 0);
  // Optional (issue 10; older logs lack it).
  if (v.contains("world")) m.world = r.String(v.at("world"), "meta.world");
  if (v.contains("validation")) m.validation = r.String(v.at("validation"), "meta.validation");
  const json& timings = r.Req(v, "timings_s", p);
  r.RequireObject(timings, "meta.timings_s");
  for (auto it = timings.begin(); it != timings.end(); ++it)
    m.timings_s[it.key()] = r.Double(*it, "meta.timings_s." + it.key());
  return m;
}

JointTrajectory PlannedFromJson(const json& v, const JsonReader& r) {
  r.Array(v, "planned");
  JointTrajectory plan(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = "planned[" + std::to_string(i) + "]";
    const json& e = v[i];
    r.RequireObject(e, p);
    r.OnlyKeys(e, {"t_s", "q_rad", "gripper"}, p);
    plan[i].t_s = r.Double(r.Req(e, "t_s", p), p + ".t_s");
    plan[i].q_rad = r.Fixed<7>(r.Req(e, "q_rad", p), p + ".q_rad", "wrong joint count");
    plan[i].gripper = r.Double(r.Req(e, "gripper", p), p + ".gripper");
  }
  return plan;
}

std::vector<ExecutedSample> ExecutedFromJson(const json& v, const JsonReader& r) {
  r.Array(v, "executed");
  std::vector<ExecutedSample> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = "executed[" + std::to_string(i) + "]";
    const json& e = v[i];
    r.RequireObject(e, p);
    r.OnlyKeys(e, {"t_s", "q_rad", "qd_rad_s", "gripper_cmd", "gripper_opening_m", "finger_q_rad", "X_WT", "X_WO"}, p);
    ExecutedSample& s = out[i];
    s.t_s = r.Double(r.Req(e, "t_s", p), p + ".t_s");
    s.q_rad = r.Fixed<7>(r.Req(e, "q_rad", p), p + ".q_rad", "wrong joint count");
    s.qd_rad_s = r.Fixed<7>(r.Req(e, "qd_rad_s", p), p + ".qd_rad_s", "wrong joint count");
    s.gripper_cmd = r.Double(r.Req(e, "gripper_cmd", p), p + ".gripper_cmd");
    s.gripper_opening_m = r.Double(r.Req(e, "gripper_opening_m", p), p + ".gripper_opening_m");
    s.has_finger_q = e.contains("finger_q_rad");  // optional: logs before issue 16 have none
    if (s.has_finger_q) s.finger_q_rad = r.Fixed<8>(e["finger_q_rad"], p + ".finger_q_rad", "wrong joint count (8 finger joints)");
    s.X_WT = r.Pose(r.Req(e, "X_WT", p), p + ".X_WT");
    const json& objects = r.Array(r.Req(e, "X_WO", p), p + ".X_WO");
    // Every sample logs the same objects, in scene order.
    if (i > 0 && objects.size() != out[0].X_WO.size())
      r.Fail(p + ".X_WO", "expected " + std::to_string(out[0].X_WO.size()) + " object poses (as executed[0]), got " +
                              std::to_string(objects.size()));
    for (std::size_t k = 0; k < objects.size(); ++k)
      s.X_WO.push_back(r.Pose(objects[k], p + ".X_WO[" + std::to_string(k) + "]"));
  }
  return out;
}

std::vector<ContactEvent> ContactsFromJson(const json& v, const JsonReader& r) {
  r.Array(v, "contacts");
  std::vector<ContactEvent> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = "contacts[" + std::to_string(i) + "]";
    const json& e = v[i];
    r.RequireObject(e, p);
    r.OnlyKeys(e, {"t_s", "body_a", "body_b", "begin"}, p);
    out[i].t_s = r.Double(r.Req(e, "t_s", p), p + ".t_s");
    out[i].body_a = r.String(r.Req(e, "body_a", p), p + ".body_a");
    out[i].body_b = r.String(r.Req(e, "body_b", p), p + ".body_b");
    out[i].begin = r.Bool(r.Req(e, "begin", p), p + ".begin");
  }
  return out;
}

Verdict VerdictFromJson(const json& v, const JsonReader& r) {
  const std::string p = "verdict";
  r.RequireObject(v, p);
  r.OnlyKeys(v, {"evaluated", "success", "reason", "tilt_deg", "place_error_m", "on_rack", "touching_gripper",
                 "dropped", "arm_contacts", "joint_limit_violations", "contact_buffer_overflows",
                 "constraint_buffer_overflows", "findings", "tracking"}, p);
  Verdict out;
  out.evaluated = r.Bool(r.Req(v, "evaluated", p), "verdict.evaluated");
  out.success = r.Bool(r.Req(v, "success", p), "verdict.success");
  out.reason = r.String(r.Req(v, "reason", p), "verdict.reason");
  out.tilt_deg = r.Double(r.Req(v, "tilt_deg", p), "verdict.tilt_deg");
  out.place_error_m = r.Double(r.Req(v, "place_error_m", p), "verdict.place_error_m");
  out.on_rack = r.Bool(r.Req(v, "on_rack", p), "verdict.on_rack");
  out.touching_gripper = r.Bool(r.Req(v, "touching_gripper", p), "verdict.touching_gripper");
  out.dropped = r.Bool(r.Req(v, "dropped", p), "verdict.dropped");
  out.arm_contacts = r.Int(r.Req(v, "arm_contacts", p), "verdict.arm_contacts", 0);
  out.joint_limit_violations = r.Int(r.Req(v, "joint_limit_violations", p), "verdict.joint_limit_violations", 0);
  out.contact_buffer_overflows =
      r.Int(r.Req(v, "contact_buffer_overflows", p), "verdict.contact_buffer_overflows", 0);
  out.constraint_buffer_overflows =
      r.Int(r.Req(v, "constraint_buffer_overflows", p), "verdict.constraint_buffer_overflows", 0);
  const json& findings = r.Array(r.Req(v, "findings", p), "verdict.findings");
  for (std::size_t i = 0; i < findings.size(); ++i)
    out.findings.push_back(r.String(findings[i], "verdict.findings[" + std::to_string(i) + "]"));
  // Optional (logs before issue 11 have none).
  if (v.contains("tracking")) {
    const json& t = v["tracking"];
    const std::string tp = "verdict.tracking";
    r.RequireObject(t, tp);
    r.OnlyKeys(t, {"max_rad", "median_rad", "p95_rad", "worst_joint", "t_at_max_s", "ref_speed_at_max_rad_s"}, tp);
    out.tracking.measured = true;
    out.tracking.max_rad = r.Double(r.Req(t, "max_rad", tp), tp + ".max_rad");
    out.tracking.median_rad = r.Double(r.Req(t, "median_rad", tp), tp + ".median_rad");
    out.tracking.p95_rad = r.Double(r.Req(t, "p95_rad", tp), tp + ".p95_rad");
    out.tracking.worst_joint = r.Int(r.Req(t, "worst_joint", tp), tp + ".worst_joint", 1);
    out.tracking.t_at_max_s = r.Double(r.Req(t, "t_at_max_s", tp), tp + ".t_at_max_s");
    out.tracking.ref_speed_at_max_rad_s = r.Double(r.Req(t, "ref_speed_at_max_rad_s", tp), tp + ".ref_speed_at_max_rad_s");
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// CSV helpers.

// Shortest text that reads back as the same double.
void AppendNumber(std::string* out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, res.ptr);
}

void AppendRow(std::string* out, const std::vector<double>& row, const std::string& source, const std::string& what) {
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (!std::isfinite(row[i]))
      throw std::runtime_error(source + ": " + what + ", column " + std::to_string(i + 1) +
                               ": NaN/Inf cannot be exported (a valid log never holds one)");
    if (i) out->push_back(',');
    AppendNumber(out, row[i]);
  }
  out->push_back('\n');
}

std::string PlannedHeader() {
  std::string h = "t_s";
  for (int j = 1; j <= 7; ++j) h += ",q" + std::to_string(j) + "_rad";
  return h + ",gripper";
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

nlohmann::json LogToJson(const TrajectoryLog& log) { return ToJson(log, "trajectory log"); }

TrajectoryLog LogFromJson(const nlohmann::json& j, const std::string& source) {
  const JsonReader r(source);
  r.RequireObject(j, "");
  TrajectoryLog log;
  // Schema name and version first: a newer file fails on its version, not on new fields.
  log.schema = r.String(r.Req(j, "schema", ""), "schema");
  if (log.schema != kLogSchemaName)
    r.Fail("schema", "expected \"" + std::string(kLogSchemaName) + "\", got \"" + log.schema + "\"");
  const json& version = r.Req(j, "version", "");
  if (!version.is_number_integer() || version.get<std::int64_t>() != kLogSchemaVersion)
    r.Fail("version", "unsupported schema version " + version.dump() + "; this build reads version " +
                          std::to_string(kLogSchemaVersion) + " only");
  log.version = kLogSchemaVersion;
  r.OnlyKeys(j, {"schema", "version", "meta", "planned", "executed", "contacts", "verdict"}, "");
  log.meta = MetaFromJson(r.Req(j, "meta", ""), r);
  log.planned = PlannedFromJson(r.Req(j, "planned", ""), r);
  // A plan file may leave out what only an execution produces.
  if (j.contains("executed")) log.executed = ExecutedFromJson(j["executed"], r);
  if (j.contains("contacts")) log.contacts = ContactsFromJson(j["contacts"], r);
  if (j.contains("verdict")) log.verdict = VerdictFromJson(j["verdict"], r);
  return log;
}

void WriteLogJson(const TrajectoryLog& log, const std::string& path) {
  std::string text;
  try {
    text = DumpReadable(ToJson(log, path));
  } catch (const nlohmann::json::exception& e) {
    // Only invalid UTF-8 in a string can make dump() fail.
    throw std::runtime_error(path + ": cannot serialise the log: " + e.what());
  }
  WriteFileAtomic(path, text);
}

TrajectoryLog ReadLogJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  return LogFromJson(j, path);
}

std::string ExecutedToCsv(const TrajectoryLog& log) {
  const std::size_t n_obj = log.executed.empty() ? 0 : log.executed[0].X_WO.size();
  // Header.
  std::string out = "t_s";
  for (int j = 1; j <= 7; ++j) out += ",q" + std::to_string(j) + "_rad";
  for (int j = 1; j <= 7; ++j) out += ",qd" + std::to_string(j) + "_rad_s";
  out += ",gripper_cmd,gripper_opening_m,tcp_x_m,tcp_y_m,tcp_z_m,tcp_qw,tcp_qx,tcp_qy,tcp_qz";
  for (std::size_t k = 0; k < n_obj; ++k) {
    const std::string o = ",obj" + std::to_string(k);
    out += o + "_x_m" + o + "_y_m" + o + "_z_m" + o + "_qw" + o + "_qx" + o + "_qy" + o + "_qz";
  }
  out += '\n';
  // One row per sample.
  std::vector<double> row;
  for (std::size_t i = 0; i < log.executed.size(); ++i) {
    const ExecutedSample& s = log.executed[i];
    if (s.X_WO.size() != n_obj)
      throw std::runtime_error("executed CSV: executed[" + std::to_string(i) + "] has " + std::to_string(s.X_WO.size()) +
                               " object poses, executed[0] has " + std::to_string(n_obj));
    row.assign({s.t_s});
    row.insert(row.end(), s.q_rad.begin(), s.q_rad.end());
    row.insert(row.end(), s.qd_rad_s.begin(), s.qd_rad_s.end());
    row.push_back(s.gripper_cmd);
    row.push_back(s.gripper_opening_m);
    // TCP pose, then every object's pose: x, y, z [m], qw, qx, qy, qz.
    const auto append_pose = [&row](const PoseWxyz& X) {
      row.insert(row.end(), X.p_m.begin(), X.p_m.end());
      row.insert(row.end(), X.quat_wxyz.begin(), X.quat_wxyz.end());
    };
    append_pose(s.X_WT);
    for (const PoseWxyz& X : s.X_WO) append_pose(X);
    AppendRow(&out, row, "executed CSV", "executed[" + std::to_string(i) + "]");
  }
  return out;
}

std::string PlannedToCsv(const JointTrajectory& plan) {
  std::string out = PlannedHeader() + "\n";
  std::vector<double> row;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    row.assign({plan[i].t_s});
    row.insert(row.end(), plan[i].q_rad.begin(), plan[i].q_rad.end());
    row.push_back(plan[i].gripper);
    AppendRow(&out, row, "planned CSV", "planned[" + std::to_string(i) + "]");
  }
  return out;
}

JointTrajectory PlannedFromCsv(const std::string& text, const std::string& source) {
  static const char* kColumns[9] = {"t_s",    "q1_rad", "q2_rad", "q3_rad", "q4_rad",
                                    "q5_rad", "q6_rad", "q7_rad", "gripper"};
  // Split into lines; a trailing '\r' (CRLF files) is dropped.
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  // The final empty "line" after a closing newline is not a row.
  if (lines.size() > 1 && lines.back().empty()) lines.pop_back();
  const std::string header = PlannedHeader();
  if (lines.empty() || lines[0] != header)
    throw InputError(source, "line 1 (header)", "expected the header '" + header + "', got '" +
                                                    (lines.empty() ? std::string() : lines[0]) + "'");
  JointTrajectory plan;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const std::string line_name = "line " + std::to_string(li + 1);
    std::vector<std::string> cells;
    std::size_t pos = 0;
    for (;;) {
      const std::size_t comma = lines[li].find(',', pos);
      cells.push_back(lines[li].substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (cells.size() != 9)
      throw InputError(source, line_name, "expected 9 columns (" + header + "), got " +
                                              std::to_string(lines[li].empty() ? 0 : cells.size()));
    // Each cell is one finite number and nothing else.
    double v[9];
    for (int c = 0; c < 9; ++c) {
      const std::string cell = Trim(cells[c]);
      const char* b = cell.data();
      const char* e = b + cell.size();
      const auto res = std::from_chars(b, e, v[c]);
      const std::string field = line_name + ", column " + std::to_string(c + 1) + " (" + kColumns[c] + ")";
      if (cell.empty() || res.ec != std::errc() || res.ptr != e)
        throw InputError(source, field, "expected a number, got '" + cells[c] + "'");
      if (!std::isfinite(v[c])) throw InputError(source, field, "expected a finite number, got '" + cells[c] + "'");
    }
    TrajectoryPoint p;
    p.t_s = v[0];
    for (int j = 0; j < 7; ++j) p.q_rad[j] = v[1 + j];
    p.gripper = v[8];
    plan.push_back(p);
  }
  return plan;
}

}  // namespace twinpick::twin
