// Catalog loader: YAML -> Motor / Gearbox records, every number validated (type, bounds, provenance).
// Offline, once per run. Errors are collected over the whole file and thrown together as one InputError.
#include "design/sizing/catalog.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "control/common/input_error.hpp"

namespace forcebot::sizing {
namespace {

struct Problems {
  std::vector<std::string> list;
  void Add(const std::string& file, const YAML::Mark& mark, const std::string& key, const std::string& why) {
    std::ostringstream os;
    os << file;
    if (mark.line >= 0) os << ":" << mark.line + 1 << ":" << mark.column + 1;
    os << ": " << key << ": " << why;
    list.push_back(os.str());
  }
};

enum class Bound { kPositive, kNonNegative, kEfficiency, kRatio, kPositiveOrInf };

const char* BoundText(Bound b) {
  switch (b) {
    case Bound::kPositive: return "must be > 0 and finite";
    case Bound::kNonNegative: return "must be >= 0 and finite";
    case Bound::kEfficiency: return "must be in (0, 1]";
    case Bound::kRatio: return "must be >= 1 and finite";
    case Bound::kPositiveOrInf: return "must be > 0 (.inf for no limit)";
  }
  return "";
}

bool InBounds(double v, Bound b) {
  if (std::isnan(v)) return false;
  switch (b) {
    case Bound::kPositive: return std::isfinite(v) && v > 0;
    case Bound::kNonNegative: return std::isfinite(v) && v >= 0;
    case Bound::kEfficiency: return v > 0 && v <= 1;
    case Bound::kRatio: return std::isfinite(v) && v >= 1;
    case Bound::kPositiveOrInf: return v > 0;
  }
  return false;
}

// Unit of a catalog key, from its suffix (the key names its unit, STYLE rule 3).
std::string UnitOf(const std::string& key) {
  auto ends = [&](const std::string& s) { return key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0; };
  if (ends("_Nm_per_A")) return "N·m/A";
  if (ends("_Nm")) return "N·m";
  if (ends("_rpm")) return "rpm";
  if (ends("_kgm2")) return "kg·m^2";
  if (ends("_W")) return "W";
  if (ends("_mps2")) return "m/s^2";
  if (ends("_mps")) return "m/s";
  if (ends("_N")) return "N";
  if (ends("_m")) return "m";
  return "1";
}

class Reader {
 public:
  Reader(std::string file, Problems& problems) : file_(std::move(file)), p_(problems) {}

  // Keys of `map` must all be in `allowed`.
  void CheckKeys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed) {
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) p_.Add(file_, kv.first.Mark(), path + "." + k, "unknown key");
    }
  }

  std::string String(const YAML::Node& map, const std::string& path, const std::string& key, bool required) {
    const YAML::Node n = map[key];
    if (!n) {
      if (required) p_.Add(file_, map.Mark(), path + "." + key, "missing key");
      return "";
    }
    if (!n.IsScalar() || n.Scalar().empty()) {
      p_.Add(file_, n.Mark(), path + "." + key, "must be a non-empty string");
      return "";
    }
    return n.Scalar();
  }

  // A {value, source, verified} map.
  Quantity Number(const YAML::Node& map, const std::string& path, const std::string& key, Bound bound) {
    const YAML::Node n = map[key];
    if (!n) {
      Quantity q;
      q.file = file_;
      q.key = path + "." + key;
      q.unit = UnitOf(key);
      p_.Add(file_, map.Mark(), q.key, "missing key (expected {value, source, verified})");
      q.value = std::nan("");
      return q;
    }
    return QuantityAt(n, path + "." + key, UnitOf(key), bound, {});
  }

  // The {value, source, verified} map n (plus the `extra` keys the caller reads itself), named `key`.
  Quantity QuantityAt(const YAML::Node& n, const std::string& key, const std::string& unit, Bound bound,
                      const std::set<std::string>& extra) {
    Quantity q;
    q.file = file_;
    q.key = key;
    q.unit = unit;
    if (!n.IsMap()) {
      p_.Add(file_, n.Mark(), q.key, "must be a map {value, source, verified}");
      q.value = std::nan("");
      return q;
    }
    std::set<std::string> allowed = {"value", "source", "verified"};
    allowed.insert(extra.begin(), extra.end());
    CheckKeys(n, q.key, allowed);
    const YAML::Node v = n["value"];
    if (!v) {
      p_.Add(file_, n.Mark(), q.key + ".value", "missing key");
      q.value = std::nan("");
    } else {
      try {
        if (!v.IsScalar()) throw YAML::BadConversion(v.Mark());
        q.value = v.as<double>();
        if (!InBounds(q.value, bound)) {
          p_.Add(file_, v.Mark(), q.key + ".value", std::string(BoundText(bound)) + ", got " + v.Scalar());
        }
      } catch (const YAML::BadConversion&) {
        p_.Add(file_, v.Mark(), q.key + ".value", "must be a number, got '" + (v.IsScalar() ? v.Scalar() : "?") + "'");
        q.value = std::nan("");
      }
    }
    q.source = String(n, q.key, "source", true);
    const YAML::Node ver = n["verified"];
    if (!ver) {
      p_.Add(file_, n.Mark(), q.key + ".verified", "missing key");
    } else {
      try {
        if (!ver.IsScalar()) throw YAML::BadConversion(ver.Mark());
        q.verified = ver.as<bool>();
      } catch (const YAML::BadConversion&) {
        p_.Add(file_, ver.Mark(), q.key + ".verified", "must be true or false");
      }
    }
    return q;
  }

  bool CheckId(const YAML::Node& map, const std::string& path, const std::string& id, std::set<std::string>& seen) {
    static const std::regex kId("[a-z0-9_]+");
    if (id.empty()) return false;
    if (!std::regex_match(id, kId)) {
      p_.Add(file_, map["id"].Mark(), path + ".id", "must match [a-z0-9_]+, got '" + id + "'");
      return false;
    }
    if (!seen.insert(id).second) {
      p_.Add(file_, map["id"].Mark(), path + ".id", "duplicate id '" + id + "'");
      return false;
    }
    return true;
  }

  void Add(const YAML::Node& at, const std::string& key, const std::string& why) { p_.Add(file_, at.Mark(), key, why); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  Problems& p_;
};

YAML::Node ParseText(const std::string& text, const std::string& name, Problems& problems) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    problems.Add(name, e.mark, "(yaml)", e.msg);
  }
  return YAML::Node();
}

// "path[id]" once the id is known, "path[index]" before.
std::string EntryPath(const std::string& list, std::size_t index, const std::string& id) {
  return list + "[" + (id.empty() ? std::to_string(index) : id) + "]";
}

std::vector<Motor> ReadMotors(const YAML::Node& root, Reader& r) {
  std::vector<Motor> out;
  if (!root || !root.IsMap()) {
    r.Add(root, "(top)", "must be a map with key 'motors'");
    return out;
  }
  r.CheckKeys(root, "(top)", {"motors"});
  const YAML::Node list = root["motors"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    r.Add(list ? list : root, "motors", "must be a non-empty list");
    return out;
  }
  std::set<std::string> ids;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node e = list[k];
    if (!e.IsMap()) {
      r.Add(e, EntryPath("motors", k, ""), "must be a map");
      continue;
    }
    Motor m;
    m.id = r.String(e, EntryPath("motors", k, ""), "id", true);
    r.CheckId(e, EntryPath("motors", k, ""), m.id, ids);
    const std::string path = EntryPath("motors", k, m.id);
    r.CheckKeys(e, path,
                {"id", "maker", "model", "family", "notes", "rated_power_W", "rated_torque_Nm", "peak_torque_Nm",
                 "rated_speed_rpm", "max_speed_rpm", "rotor_inertia_kgm2", "torque_constant_Nm_per_A",
                 "max_inertia_ratio"});
    m.maker = r.String(e, path, "maker", true);
    m.model = r.String(e, path, "model", true);
    m.family = r.String(e, path, "family", true);
    m.rated_power_W = r.Number(e, path, "rated_power_W", Bound::kPositive);
    m.rated_torque_Nm = r.Number(e, path, "rated_torque_Nm", Bound::kPositive);
    m.peak_torque_Nm = r.Number(e, path, "peak_torque_Nm", Bound::kPositive);
    m.rated_speed_rpm = r.Number(e, path, "rated_speed_rpm", Bound::kPositive);
    m.max_speed_rpm = r.Number(e, path, "max_speed_rpm", Bound::kPositive);
    m.rotor_inertia_kgm2 = r.Number(e, path, "rotor_inertia_kgm2", Bound::kPositive);
    m.torque_constant_Nm_per_A = r.Number(e, path, "torque_constant_Nm_per_A", Bound::kPositive);
    m.max_inertia_ratio = r.Number(e, path, "max_inertia_ratio", Bound::kPositive);
    if (m.peak_torque_Nm.value < m.rated_torque_Nm.value) {
      r.Add(e["peak_torque_Nm"], path + ".peak_torque_Nm", "momentary maximum below the rated torque");
    }
    if (m.max_speed_rpm.value < m.rated_speed_rpm.value) {
      r.Add(e["max_speed_rpm"], path + ".max_speed_rpm", "maximum speed below the rated speed");
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Gearbox> ReadGearboxes(const YAML::Node& root, Reader& r) {
  std::vector<Gearbox> out;
  if (!root || !root.IsMap()) {
    r.Add(root, "(top)", "must be a map with key 'gearboxes'");
    return out;
  }
  r.CheckKeys(root, "(top)", {"gearboxes"});
  const YAML::Node list = root["gearboxes"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    r.Add(list ? list : root, "gearboxes", "must be a non-empty list");
    return out;
  }
  std::set<std::string> ids;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node e = list[k];
    if (!e.IsMap()) {
      r.Add(e, EntryPath("gearboxes", k, ""), "must be a map");
      continue;
    }
    Gearbox g;
    g.id = r.String(e, EntryPath("gearboxes", k, ""), "id", true);
    r.CheckId(e, EntryPath("gearboxes", k, ""), g.id, ids);
    const std::string path = EntryPath("gearboxes", k, g.id);
    r.CheckKeys(e, path, {"id", "maker", "model", "kind", "notes", "ratios"});
    g.maker = r.String(e, path, "maker", true);
    g.model = r.String(e, path, "model", true);
    g.kind = r.String(e, path, "kind", true);
    const YAML::Node stages = e["ratios"];
    if (!stages || !stages.IsSequence() || stages.size() == 0) {
      r.Add(stages ? stages : e, path + ".ratios", "must be a non-empty list");
      out.push_back(std::move(g));
      continue;
    }
    for (std::size_t j = 0; j < stages.size(); ++j) {
      const YAML::Node s = stages[j];
      const std::string spath = path + ".ratios[" + std::to_string(j) + "]";
      if (!s.IsMap()) {
        r.Add(s, spath, "must be a map");
        continue;
      }
      r.CheckKeys(s, spath,
                  {"ratio", "efficiency", "input_inertia_kgm2", "rated_output_torque_Nm", "peak_output_torque_Nm",
                   "max_input_speed_rpm"});
      GearStage st;
      st.ratio = r.Number(s, spath, "ratio", Bound::kRatio);
      st.efficiency = r.Number(s, spath, "efficiency", Bound::kEfficiency);
      st.input_inertia_kgm2 = r.Number(s, spath, "input_inertia_kgm2", Bound::kNonNegative);
      st.rated_output_torque_Nm = r.Number(s, spath, "rated_output_torque_Nm", Bound::kPositiveOrInf);
      st.peak_output_torque_Nm = r.Number(s, spath, "peak_output_torque_Nm", Bound::kPositiveOrInf);
      st.max_input_speed_rpm = r.Number(s, spath, "max_input_speed_rpm", Bound::kPositiveOrInf);
      for (const GearStage& prev : g.ratios) {
        if (std::fabs(prev.ratio.value - st.ratio.value) < 1e-9) {
          r.Add(s["ratio"], spath + ".ratio", "duplicate ratio in this gearbox");
        }
      }
      if (st.peak_output_torque_Nm.value < st.rated_output_torque_Nm.value) {
        r.Add(s["peak_output_torque_Nm"], spath + ".peak_output_torque_Nm", "below the rated output torque");
      }
      g.ratios.push_back(std::move(st));
    }
    out.push_back(std::move(g));
  }
  return out;
}

// Rows of a speed- or stroke-dependent limit: a non-empty list of {<x_key>, value, source, verified} with
// x > 0 strictly increasing.
std::vector<LimitRow> ReadRows(const YAML::Node& list, const std::string& path, const std::string& x_key,
                               const std::string& unit, Reader& r) {
  std::vector<LimitRow> rows;
  if (!list || !list.IsSequence() || list.size() == 0) {
    r.Add(list, path, "must be a non-empty list of {" + x_key + ", value, source, verified}");
    return rows;
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string rpath = path + "[" + std::to_string(k) + "]";
    LimitRow row;
    row.limit = r.QuantityAt(list[k], rpath, unit, Bound::kPositive, {x_key});
    const YAML::Node x = list[k].IsMap() ? list[k][x_key] : YAML::Node();
    double v = std::nan("");
    try {
      if (x && x.IsScalar()) v = x.as<double>();
    } catch (const YAML::BadConversion&) {
    }
    if (!(v > 0) || !std::isfinite(v)) {
      r.Add(x ? x : list[k], rpath + "." + x_key, "must be a number > 0");
    } else if (!rows.empty() && !(v > rows.back().up_to)) {
      r.Add(x, rpath + "." + x_key, "rows must be in strictly increasing " + x_key);
    }
    row.up_to = v;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<LinearStage> ReadLinearStages(const YAML::Node& root, Reader& r) {
  std::vector<LinearStage> out;
  if (!root || !root.IsMap()) {
    r.Add(root, "(top)", "must be a map with key 'linear_stages'");
    return out;
  }
  r.CheckKeys(root, "(top)", {"linear_stages"});
  const YAML::Node list = root["linear_stages"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    r.Add(list ? list : root, "linear_stages", "must be a non-empty list");
    return out;
  }
  std::set<std::string> ids;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node e = list[k];
    if (!e.IsMap()) {
      r.Add(e, EntryPath("linear_stages", k, ""), "must be a map");
      continue;
    }
    LinearStage s;
    s.id = r.String(e, EntryPath("linear_stages", k, ""), "id", true);
    r.CheckId(e, EntryPath("linear_stages", k, ""), s.id, ids);
    const std::string path = EntryPath("linear_stages", k, s.id);
    r.CheckKeys(e, path,
                {"id", "maker", "model", "guide", "notes", "travel_per_rev_m", "no_load_torque_Nm", "max_speed_mps",
                 "max_accel_mps2", "max_action_force_N", "max_drive_torque_Nm"});
    s.maker = r.String(e, path, "maker", true);
    s.model = r.String(e, path, "model", true);
    s.guide = r.String(e, path, "guide", true);
    s.travel_per_rev_m = r.Number(e, path, "travel_per_rev_m", Bound::kPositive);
    s.no_load_torque_Nm = r.Number(e, path, "no_load_torque_Nm", Bound::kNonNegative);
    s.max_speed_mps = r.Number(e, path, "max_speed_mps", Bound::kPositive);
    s.max_accel_mps2 = r.Number(e, path, "max_accel_mps2", Bound::kPositive);
    s.max_force_by_speed = ReadRows(e["max_action_force_N"], path + ".max_action_force_N", "up_to_speed_mps", "N", r);
    const YAML::Node t = e["max_drive_torque_Nm"];
    if (!t || !t.IsMap()) {
      r.Add(t ? t : e, path + ".max_drive_torque_Nm", "must be a map with by_speed (and optionally by_stroke)");
    } else {
      r.CheckKeys(t, path + ".max_drive_torque_Nm", {"by_speed", "by_stroke"});
      s.max_torque_by_speed =
          ReadRows(t["by_speed"], path + ".max_drive_torque_Nm.by_speed", "up_to_speed_mps", "N·m", r);
      if (t["by_stroke"]) {
        s.max_torque_by_stroke =
            ReadRows(t["by_stroke"], path + ".max_drive_torque_Nm.by_stroke", "up_to_stroke_m", "N·m", r);
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

[[noreturn]] void ThrowProblems(const Problems& problems, const char* what) {
  std::ostringstream os;
  os << problems.list.front();
  if (problems.list.size() > 1) {
    os << "\n(" << problems.list.size() << " " << what << " problems in all:)";
    for (const std::string& s : problems.list) os << "\n  " << s;
  }
  throw InputError(os.str());
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open catalog file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

const Motor* Catalog::FindMotor(const std::string& id) const {
  for (const Motor& m : motors) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

const Gearbox* Catalog::FindGearbox(const std::string& id) const {
  for (const Gearbox& g : gearboxes) {
    if (g.id == id) return &g;
  }
  return nullptr;
}

const LinearStage* Catalog::FindLinearStage(const std::string& id) const {
  for (const LinearStage& s : linear_stages) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

double RowLimit(const std::vector<LimitRow>& rows, double x) {
  if (rows.empty()) return std::numeric_limits<double>::infinity();
  for (const LimitRow& r : rows) {
    if (x <= r.up_to) return r.limit.value;
  }
  return rows.back().limit.value;
}

double StageTorqueLimit_Nm(const LinearStage& stage, double speed_mps, double stroke_m) {
  return std::min(RowLimit(stage.max_torque_by_speed, std::fabs(speed_mps)),
                  RowLimit(stage.max_torque_by_stroke, stroke_m));
}

const GearStage* Catalog::FindStage(const std::string& id, double ratio) const {
  const Gearbox* g = FindGearbox(id);
  if (!g) return nullptr;
  for (const GearStage& s : g->ratios) {
    if (std::fabs(s.ratio.value - ratio) < 1e-9) return &s;
  }
  return nullptr;
}

Catalog ParseCatalog(const std::string& motors_yaml, const std::string& motors_name,
                     const std::string& gearboxes_yaml, const std::string& gearboxes_name) {
  Problems problems;
  Catalog c;
  c.motors_file = motors_name;
  c.gearboxes_file = gearboxes_name;
  {
    const YAML::Node root = ParseText(motors_yaml, motors_name, problems);
    if (problems.list.empty()) {
      Reader r(motors_name, problems);
      c.motors = ReadMotors(root, r);
    }
  }
  {
    const std::size_t before = problems.list.size();
    const YAML::Node root = ParseText(gearboxes_yaml, gearboxes_name, problems);
    if (problems.list.size() == before) {
      Reader r(gearboxes_name, problems);
      c.gearboxes = ReadGearboxes(root, r);
    }
  }
  if (!problems.list.empty()) ThrowProblems(problems, "catalog");
  return c;
}

std::vector<LinearStage> ParseLinearStages(const std::string& yaml, const std::string& name) {
  Problems problems;
  std::vector<LinearStage> out;
  const YAML::Node root = ParseText(yaml, name, problems);
  if (problems.list.empty()) {
    Reader r(name, problems);
    out = ReadLinearStages(root, r);
  }
  if (!problems.list.empty()) ThrowProblems(problems, "linear stage");
  return out;
}

Catalog LoadCatalog(const std::string& motors_path, const std::string& gearboxes_path) {
  const std::string motors = ReadFile(motors_path);
  const std::string gearboxes = ReadFile(gearboxes_path);
  return ParseCatalog(motors, motors_path, gearboxes, gearboxes_path);
}

Catalog LoadCatalogDir(const std::string& dir) {
  Catalog c = LoadCatalog(dir + "/motors.yaml", dir + "/gearboxes.yaml");
  c.linear_stages_file = dir + "/linear_stages.yaml";
  c.linear_stages = ParseLinearStages(ReadFile(c.linear_stages_file), c.linear_stages_file);
  return c;
}

std::vector<const Quantity*> QuantitiesOf(const Motor& m) {
  return {&m.rated_power_W,   &m.rated_torque_Nm,    &m.peak_torque_Nm,           &m.rated_speed_rpm,
          &m.max_speed_rpm,   &m.rotor_inertia_kgm2, &m.torque_constant_Nm_per_A, &m.max_inertia_ratio};
}

std::vector<const Quantity*> QuantitiesOf(const LinearStage& s) {
  std::vector<const Quantity*> out = {&s.travel_per_rev_m, &s.no_load_torque_Nm, &s.max_speed_mps, &s.max_accel_mps2};
  for (const auto* rows : {&s.max_force_by_speed, &s.max_torque_by_speed, &s.max_torque_by_stroke}) {
    for (const LimitRow& r : *rows) out.push_back(&r.limit);
  }
  return out;
}

std::vector<const Quantity*> QuantitiesOf(const GearStage& s) {
  return {&s.ratio, &s.efficiency, &s.input_inertia_kgm2, &s.rated_output_torque_Nm, &s.peak_output_torque_Nm,
          &s.max_input_speed_rpm};
}

}  // namespace forcebot::sizing
