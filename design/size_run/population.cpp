// Population sizing (see population.hpp). Offline.
#include "design/size_run/population.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "control/common/input_error.hpp"
#include "control/common/stats.hpp"
#include "design/mocap/manifest.hpp"

namespace forcebot::sizing {

namespace fs = std::filesystem;

namespace {

// Design users the rig is for: the plausibility bounds of a subject mass (the ingest's 20-300 kg), kg.
constexpr double kMinMass_kg = 20, kMaxMass_kg = 300;

std::string MassName(double kg) {
  char b[32];
  std::snprintf(b, sizeof b, "%gkg", kg);
  return b;
}

std::string Where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1) + ": ";
}

std::string SpeedName(double mps) {
  char b[32];
  std::snprintf(b, sizeof b, "%gmps", mps);
  return b;
}

// A list of numbers under population.<key> (non-empty).
std::vector<double> ReadNumbers(const std::string& path, const YAML::Node& list, const std::string& key,
                                const std::string& unit) {
  if (!list.IsSequence() || list.size() == 0)
    throw InputError(Where(path, list) + "'" + key + "' must be a non-empty list of numbers in " + unit);
  std::vector<double> out;
  for (const YAML::Node& v : list) {
    try {
      out.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      throw InputError(Where(path, v) + key + ": '" + v.Scalar() + "' is not a number of " + unit);
    }
  }
  return out;
}

struct PopulationKeys {
  std::vector<double> masses_kg, speeds_mps;
  std::string segments;
  double percentile = 95;
};

// population: {design_masses_kg: [..], walking_speeds_mps: [..], segments: all|longest, percentile: p}; all optional.
PopulationKeys ReadPopulationKeys(const std::string& path) {
  PopulationKeys keys;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.msg);
  }
  const YAML::Node p = root["population"];
  if (!p) return keys;
  const char* known = "(design_masses_kg, walking_speeds_mps, segments, percentile)";
  if (!p.IsMap()) throw InputError(Where(path, p) + "'population' must be a map " + known);
  for (const auto& kv : p) {
    const std::string key = kv.first.as<std::string>();
    if (key != "design_masses_kg" && key != "walking_speeds_mps" && key != "segments" && key != "percentile")
      throw InputError(Where(path, kv.first) + "unknown key 'population." + key + "' " + known);
  }
  if (const YAML::Node m = p["design_masses_kg"]) keys.masses_kg = ReadNumbers(path, m, "design_masses_kg", "kg");
  if (const YAML::Node v = p["walking_speeds_mps"]) keys.speeds_mps = ReadNumbers(path, v, "walking_speeds_mps", "m/s");
  if (const YAML::Node g = p["segments"]) {
    keys.segments = g.IsScalar() ? g.Scalar() : "";
    if (keys.segments != "all" && keys.segments != "longest")
      throw InputError(Where(path, g) + "segments: '" + keys.segments + "' must be all or longest");
  }
  if (const YAML::Node q = p["percentile"]) {
    try {
      keys.percentile = q.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(Where(path, q) + "percentile: '" + q.Scalar() + "' is not a number (0-100)");
    }
  }
  return keys;
}

void CheckMasses(const std::string& where, const std::vector<double>& masses_kg) {
  for (double kg : masses_kg)
    if (!(kg >= kMinMass_kg && kg <= kMaxMass_kg))
      throw InputError(where + ": design user mass " + FormatNumber(kg) + " kg is outside " +
                       FormatNumber(kMinMass_kg) + "-" + FormatNumber(kMaxMass_kg) + " kg");
}

// The range PlanGaitScaling accepts is checked per trial when the case runs; here only what no trial could take.
void CheckSpeeds(const std::string& where, const std::vector<double>& speeds_mps) {
  for (double v : speeds_mps)
    if (!(std::isfinite(v) && v > 0 && v <= 5))
      throw InputError(where + ": walking speed " + FormatNumber(v) + " m/s is outside (0, 5] m/s");
}

// One trial's cases at one design mass: at each walking speed (none: as recorded), on each straight steady
// segment (segment_count of them) or the longest (segment_count 0).
void AddCases(PopulationPlan& plan, const PopulationCase& proto, std::size_t segment_count) {
  const std::vector<double> speeds = plan.walking_speeds_mps.empty() ? std::vector<double>{0.0} : plan.walking_speeds_mps;
  for (double v : speeds) {
    for (int k = segment_count == 0 ? -1 : 0; k < static_cast<int>(segment_count); ++k) {
      PopulationCase c = proto;
      if (v > 0) c.name += "_" + SpeedName(v);
      if (k >= 0) c.name += "_seg" + std::to_string(k);
      c.walking_speed_mps = v;
      c.segment = k;
      c.options.walking_speed_mps = v;
      c.options.trial.segment = k;
      c.options.out_dir = (fs::path(proto.options.out_dir) / "cases" / c.name).string();
      plan.cases.push_back(std::move(c));
    }
  }
}

std::size_t StraightSegmentCount(const mocap::TrialOptions& trial) {
  mocap::TrialOptions o = trial;
  o.segment = -1;
  return mocap::StraightSegments(mocap::LoadTrial(o)).size();
}

}  // namespace

PopulationPlan PlanPopulation(const std::string& manifest_path, const SizeOptions& base,
                              const PopulationOverrides& overrides) {
  PopulationPlan plan;
  plan.manifest_path = manifest_path;
  const std::vector<mocap::ManifestEntry> entries = mocap::ReadManifest(manifest_path);
  const PopulationKeys keys = ReadPopulationKeys(manifest_path);
  plan.design_masses_kg = !overrides.masses_kg.empty() ? overrides.masses_kg : keys.masses_kg;
  if (plan.design_masses_kg.empty()) plan.design_masses_kg = {base.load.design_mass_kg};
  plan.walking_speeds_mps = !overrides.speeds_mps.empty() ? overrides.speeds_mps : keys.speeds_mps;
  const std::string segments = !overrides.segments.empty() ? overrides.segments : keys.segments;
  if (!segments.empty() && segments != "all" && segments != "longest")
    throw InputError("--segments " + segments + ": must be all or longest");
  plan.all_segments = segments == "all";
  plan.percentile = overrides.percentile >= 0 ? overrides.percentile : keys.percentile;
  if (!(plan.percentile > 0 && plan.percentile <= 100))
    throw InputError(manifest_path + ": percentile " + FormatNumber(plan.percentile) + " must be within (0, 100]");
  CheckMasses(manifest_path, plan.design_masses_kg);
  CheckSpeeds(manifest_path, plan.walking_speeds_mps);
  for (const mocap::ManifestEntry& e : entries) {
    PopulationCase proto;
    proto.trial = e.name;
    proto.options = base;
    proto.options.trial.markers_path = e.markers_path;
    proto.options.trial.grf_path = e.grf_path;
    proto.options.trial.manifest_path = manifest_path;
    const std::size_t segment_count = plan.all_segments ? StraightSegmentCount(proto.options.trial) : 0;
    for (double kg : plan.design_masses_kg) {
      PopulationCase c = proto;
      c.name = e.name + "_" + MassName(kg);
      c.design_mass_kg = kg;
      c.options.load.design_mass_kg = kg;
      AddCases(plan, c, segment_count);
    }
  }
  return plan;
}

PopulationPlan PlanPopulation(const std::string& manifest_path, const SizeOptions& base,
                              const std::vector<double>& masses, double percentile) {
  PopulationOverrides o;
  o.masses_kg = masses;
  o.percentile = percentile;
  return PlanPopulation(manifest_path, base, o);
}

PopulationPlan PlanSegments(const SizeOptions& base) {
  PopulationPlan plan;
  plan.design_masses_kg = {base.load.design_mass_kg};
  if (base.walking_speed_mps > 0) plan.walking_speeds_mps = {base.walking_speed_mps};
  plan.all_segments = true;
  CheckMasses("--design-mass", plan.design_masses_kg);
  CheckSpeeds("--walking-speed", plan.walking_speeds_mps);
  PopulationCase proto;
  proto.trial = fs::path(base.trial.markers_path).stem().string();
  proto.name = proto.trial + "_" + MassName(base.load.design_mass_kg);
  proto.design_mass_kg = base.load.design_mass_kg;
  proto.options = base;
  AddCases(plan, proto, StraightSegmentCount(base.trial));
  return plan;
}

std::vector<std::string> RunPopulation(const PopulationPlan& plan, int jobs,
                                       const std::function<void(const SizeResult&)>& after_case) {
  if (jobs < 1 || jobs > 256) throw InputError("--jobs " + std::to_string(jobs) + " must be within 1-256");
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex m;
  std::string error;
  bool input_error = false;
  auto worker = [&] {
    for (std::size_t i = next++; i < plan.cases.size() && !failed; i = next++) {
      const PopulationCase& c = plan.cases[i];
      try {
        const SizeResult r = RunSizing(c.options);
        WriteSizingOutputs(r);
        if (after_case) after_case(r);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(m);
        if (!failed.exchange(true)) {
          error = "case " + c.name + ": " + e.what();
          input_error = dynamic_cast<const InputError*>(&e) != nullptr;
        }
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(1, plan.cases.size()));
  for (std::size_t k = 0; k < n; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failed) {
    if (input_error) throw InputError(error);
    throw std::runtime_error(error);
  }
  std::vector<std::string> dirs;
  for (const PopulationCase& c : plan.cases) dirs.push_back(c.options.out_dir);
  return dirs;
}

namespace {

const nlohmann::json& Key(const nlohmann::json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file + ": no key '" + key + "' (not a forcebot size sizing.json?)");
  return j.at(key);
}

double Number(const nlohmann::json& j, const char* key, const std::string& file) {
  const nlohmann::json& v = Key(j, key, file);
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw InputError(file + ": '" + key + "' is not a finite number");
  return v.get<double>();
}

std::string CandidateKey(const nlohmann::json& c, const std::string& file) {
  return Key(c, "motor", file).get<std::string>() + "|" + Key(c, "gearbox", file).get<std::string>() + "|" +
         FormatNumber(Number(c, "gear_ratio", file));
}

struct CaseCandidates {
  std::map<std::string, const nlohmann::json*> by_key[2];  // per axis
};

EnvelopeFigure Figure(const std::string& name, const std::string& unit, const std::vector<double>& values,
                      const std::vector<CaseFigures>& cases, double percentile) {
  EnvelopeFigure f;
  f.name = name;
  f.unit = unit;
  f.values = values;
  const auto it = std::max_element(values.begin(), values.end());
  f.worst = *it;
  f.worst_case = cases[static_cast<std::size_t>(it - values.begin())].name;
  f.at_percentile = Quantile(values, percentile / 100.0);
  return f;
}

// The first candidate, smallest motor first (rated power, rated torque), then largest headroom, that
// passes in at least `share` of the cases.
PopulationSelection Select(int axis, const std::vector<CaseCandidates>& cc, const std::vector<CaseFigures>& cases,
                           const Catalog& catalog, double share) {
  const std::size_t n = cases.size();
  const auto need = static_cast<std::size_t>(std::ceil(share * static_cast<double>(n) - 1e-9));
  std::vector<PopulationSelection> options;
  for (const auto& [key, first] : cc.front().by_key[axis]) {
    PopulationSelection s;
    s.motor = first->at("motor").get<std::string>();
    s.gearbox = first->at("gearbox").get<std::string>();
    s.gear_ratio = first->at("gear_ratio").get<double>();
    s.min_margin = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = cc[i].by_key[axis].find(key);
      const bool passes = it != cc[i].by_key[axis].end() && it->second->at("passes").get<bool>();
      if (!passes) {
        s.uncovered.push_back(cases[i].name);
        continue;
      }
      const nlohmann::json& c = *it->second;
      ++s.cases_passing;
      s.min_margin = std::min(s.min_margin, c.at("min_margin").get<double>());
      s.peak_motor_torque_Nm = std::max(s.peak_motor_torque_Nm, c.at("peak_motor_torque_Nm").get<double>());
      s.rms_motor_torque_Nm = std::max(s.rms_motor_torque_Nm, c.at("rms_motor_torque_Nm").get<double>());
      s.peak_motor_speed_rpm = std::max(s.peak_motor_speed_rpm, c.at("peak_motor_speed_rpm").get<double>());
      s.inertia_ratio = std::max(s.inertia_ratio, c.at("inertia_ratio").get<double>());
    }
    if (s.cases_passing >= need && s.cases_passing > 0) options.push_back(std::move(s));
  }
  auto size_of = [&](const PopulationSelection& s) {
    const Motor* m = catalog.FindMotor(s.motor);
    return std::pair<double, double>{m ? m->rated_power_W.value : 1e300, m ? m->rated_torque_Nm.value : 1e300};
  };
  std::sort(options.begin(), options.end(), [&](const PopulationSelection& a, const PopulationSelection& b) {
    if (size_of(a) != size_of(b)) return size_of(a) < size_of(b);
    return a.min_margin > b.min_margin;
  });
  if (options.empty()) return {};
  options.front().found = true;
  return options.front();
}

AxisEnvelope AxisOf(int axis, const std::vector<CaseCandidates>& cc, const std::vector<CaseFigures>& cases,
                    const Catalog& catalog, double percentile) {
  AxisEnvelope a;
  a.axis = axis == 0 ? "x" : "z";
  std::vector<double> pk, rms, spd, force, lin;
  for (const CaseFigures& c : cases) {
    pk.push_back(c.peak_out_torque_Nm[axis]);
    rms.push_back(c.rms_out_torque_Nm[axis]);
    spd.push_back(c.peak_out_speed_rpm[axis]);
    force.push_back(c.peak_force_N[axis]);
    lin.push_back(c.peak_speed_mps[axis]);
  }
  a.figures = {Figure("peak torque (gearbox output)", "N·m", pk, cases, percentile),
               Figure("RMS torque (gearbox output)", "N·m", rms, cases, percentile),
               Figure("peak speed (gearbox output)", "rpm", spd, cases, percentile),
               Figure("peak actuator force", "N", force, cases, percentile),
               Figure("peak linear speed", "m/s", lin, cases, percentile)};
  a.worst_case = Select(axis, cc, cases, catalog, 1.0);
  a.at_percentile = Select(axis, cc, cases, catalog, percentile / 100.0);
  if (a.worst_case.found) {
    const std::string key = a.worst_case.motor + "|" + a.worst_case.gearbox + "|" + FormatNumber(a.worst_case.gear_ratio);
    std::vector<double> ratio;
    for (const CaseCandidates& c : cc) ratio.push_back(c.by_key[axis].at(key)->at("inertia_ratio").get<double>());
    a.inertia_ratio_worst = Figure("inertia ratio (worst-case selection)", "1", ratio, cases, percentile);
  }
  return a;
}

}  // namespace

Envelope AggregateSizings(const std::vector<std::string>& dirs, double percentile, const Catalog& catalog) {
  if (dirs.empty()) throw InputError("--aggregate: give at least one folder with a sizing.json");
  if (!(percentile > 0 && percentile <= 100))
    throw InputError("--percentile " + FormatNumber(percentile) + " must be within (0, 100]");
  Envelope env;
  env.percentile = percentile;
  std::vector<nlohmann::json> docs(dirs.size());
  std::vector<CaseCandidates> cc(dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::string file = (fs::path(dirs[i]) / "sizing.json").string();
    std::ifstream in(file);
    if (!in) throw InputError(file + ": cannot read (is " + dirs[i] + " the --out of a forcebot size run?)");
    try {
      docs[i] = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file + ": not valid JSON (" + e.what() + ")");
    }
    const nlohmann::json& d = docs[i];
    CaseFigures c;
    c.dir = dirs[i];
    c.name = fs::path(dirs[i]).lexically_normal().filename().string();
    if (c.name.empty()) c.name = fs::path(dirs[i]).lexically_normal().parent_path().filename().string();
    const nlohmann::json& t = Key(d, "trial", file);
    c.trial_file = Key(t, "markers_file", file).get<std::string>();
    c.subject_mass_kg = Number(t, "subject_mass_kg", file);
    c.walking_speed_mps = Number(t, "walking_speed_mps", file);
    c.design_mass_kg = Number(d, "design_mass_kg", file);
    for (const nlohmann::json& cand : Key(d, "candidates", file)) {
      const int axis = Key(cand, "axis", file).get<std::string>() == "x" ? 0 : 1;
      if (cc[i].by_key[axis].empty()) {
        c.peak_out_torque_Nm[axis] = Number(cand, "peak_out_torque_Nm", file);
        c.rms_out_torque_Nm[axis] = Number(cand, "rms_out_torque_Nm", file);
        c.peak_out_speed_rpm[axis] = Number(cand, "peak_out_speed_rpm", file);
        c.peak_force_N[axis] = Number(cand, "peak_force_N", file);
        c.peak_speed_mps[axis] = Number(cand, "peak_speed_mps", file);
      }
      cc[i].by_key[axis][CandidateKey(cand, file)] = &cand;
    }
    if (cc[i].by_key[0].empty() || cc[i].by_key[1].empty()) throw InputError(file + ": no candidates for both axes");
    env.cases.push_back(std::move(c));
  }
  env.x = AxisOf(0, cc, env.cases, catalog, percentile);
  env.z = AxisOf(1, cc, env.cases, catalog, percentile);
  return env;
}

namespace {

nlohmann::json FigureJson(const EnvelopeFigure& f) {
  return {{"name", f.name}, {"unit", f.unit}, {"worst", f.worst}, {"worst_case", f.worst_case},
          {"at_percentile", f.at_percentile}, {"values", f.values}};
}

nlohmann::json SelectionJson(const PopulationSelection& s) {
  if (!s.found) return {{"found", false}};
  return {{"found", true},
          {"motor", s.motor},
          {"gearbox", s.gearbox},
          {"gear_ratio", s.gear_ratio},
          {"cases_passing", s.cases_passing},
          {"min_margin", s.min_margin},
          {"peak_motor_torque_Nm", s.peak_motor_torque_Nm},
          {"rms_motor_torque_Nm", s.rms_motor_torque_Nm},
          {"peak_motor_speed_rpm", s.peak_motor_speed_rpm},
          {"inertia_ratio", s.inertia_ratio},
          {"uncovered_cases", s.uncovered}};
}

nlohmann::json AxisJson(const AxisEnvelope& a) {
  nlohmann::json j;
  j["figures"] = nlohmann::json::array();
  for (const EnvelopeFigure& f : a.figures) j["figures"].push_back(FigureJson(f));
  if (!a.inertia_ratio_worst.values.empty()) j["figures"].push_back(FigureJson(a.inertia_ratio_worst));
  j["selection_worst_case"] = SelectionJson(a.worst_case);
  j["selection_at_percentile"] = SelectionJson(a.at_percentile);
  return j;
}

std::string SelectionText(const PopulationSelection& s, std::size_t n) {
  if (!s.found) return "no candidate covers it";
  return s.motor + " + " + s.gearbox + " " + FormatNumber(s.gear_ratio) + ":1 (passes " +
         std::to_string(s.cases_passing) + " of " + std::to_string(n) + " cases, min headroom " +
         FormatNumber(100 * s.min_margin) + " %; worst motor figures: peak " + FormatNumber(s.peak_motor_torque_Nm) +
         " N·m, RMS " + FormatNumber(s.rms_motor_torque_Nm) + " N·m, " + FormatNumber(s.peak_motor_speed_rpm) +
         " rpm, inertia ratio " + FormatNumber(s.inertia_ratio) + ")";
}

}  // namespace

std::string PercentileName(double percentile) {
  char b[32];
  std::snprintf(b, sizeof b, "p%g", percentile);
  return b;
}

nlohmann::json EnvelopeJson(const Envelope& e) {
  nlohmann::json j;
  j["percentile"] = e.percentile;
  j["cases"] = nlohmann::json::array();
  for (const CaseFigures& c : e.cases)
    j["cases"].push_back({{"name", c.name}, {"dir", c.dir}, {"trial", c.trial_file},
                          {"design_mass_kg", c.design_mass_kg}, {"subject_mass_kg", c.subject_mass_kg},
                          {"walking_speed_mps", c.walking_speed_mps}});
  j["axes"] = {{"x", AxisJson(e.x)}, {"z", AxisJson(e.z)}};
  j["passes"] = e.x.worst_case.found && e.z.worst_case.found;
  j["method"] = "each case is an independent forcebot size run; per figure the worst case over the cases and the "
                "percentile (linear interpolation between order statistics); a selection covers a share of the "
                "cases when it passes every sizing rule in at least that share (smallest motor first, then "
                "largest headroom)";
  return j;
}

std::string EnvelopeMarkdown(const Envelope& e) {
  std::ostringstream md;
  const std::string p = PercentileName(e.percentile);
  md << "# Population sizing: " << e.cases.size() << " cases\n\n| case | design user kg | subject kg | speed m/s |\n"
     << "|---|---|---|---|\n";
  for (const CaseFigures& c : e.cases)
    md << "| " << c.name << " | " << FormatNumber(c.design_mass_kg) << " | " << FormatNumber(c.subject_mass_kg)
       << " | " << FormatNumber(c.walking_speed_mps) << " |\n";
  for (const AxisEnvelope* a : {&e.x, &e.z}) {
    md << "\n## Axis " << a->axis << "\n\n| demand | worst case | set by | " << p << " |\n|---|---|---|---|\n";
    std::vector<const EnvelopeFigure*> figs;
    for (const EnvelopeFigure& f : a->figures) figs.push_back(&f);
    if (!a->inertia_ratio_worst.values.empty()) figs.push_back(&a->inertia_ratio_worst);
    for (const EnvelopeFigure* f : figs)
      md << "| " << f->name << " [" << f->unit << "] | " << FormatNumber(f->worst) << " | " << f->worst_case << " | "
         << FormatNumber(f->at_percentile) << " |\n";
    md << "\n- selection for the worst case: " << SelectionText(a->worst_case, e.cases.size()) << "\n- selection for "
       << p << " of the cases: " << SelectionText(a->at_percentile, e.cases.size()) << "\n";
  }
  return md.str();
}

std::vector<std::string> WriteEnvelope(const Envelope& e, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError("--out " + out_dir + ": cannot create the folder: " + ec.message());
  std::vector<std::string> written;
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(out_dir) / name).string();
    std::ofstream f(path);
    f << text;
    f.close();
    if (!f) throw std::runtime_error(path + ": write failed");
    written.push_back(path);
  };
  write("population.json", EnvelopeJson(e).dump(2) + "\n");
  write("population.md", EnvelopeMarkdown(e));
  return written;
}

}  // namespace forcebot::sizing
