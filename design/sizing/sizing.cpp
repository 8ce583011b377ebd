// Sizing rules and the candidate sweep (see sizing.hpp for the rules, margins and ordering). Offline.
#include "design/sizing/sizing.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include "control/common/input_error.hpp"

namespace forcebot::sizing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Mask of the samples inside the union of the ranges (all when none); validates the ranges.
std::vector<char> CycleMask(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& cycles) {
  std::vector<char> mask(n, cycles.empty() ? 1 : 0);
  for (std::size_t c = 0; c < cycles.size(); ++c) {
    const auto [b, e] = cycles[c];
    if (b >= e || e > n) {
      throw InputError("gait cycle " + std::to_string(c) + " [" + std::to_string(b) + ", " + std::to_string(e) +
                       ") is empty or outside the record of " + std::to_string(n) + " samples");
    }
    std::fill(mask.begin() + static_cast<std::ptrdiff_t>(b), mask.begin() + static_cast<std::ptrdiff_t>(e), 1);
  }
  return mask;
}

double MaxAbs(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m = std::max(m, std::fabs(v));
  return m;
}

std::string Fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string FootName(const AxisDemand& d, int index) {
  return d.label.empty() ? "foot " + std::to_string(index) : d.label;
}

std::string WithUnit(double x, const std::string& unit) {
  return unit == "1" || unit.empty() ? FormatNumber(x) : FormatNumber(x) + " " + unit;
}

}  // namespace

std::string FormatNumber(double x) {
  const double a = std::fabs(x);
  if (!std::isfinite(x)) return x > 0 ? "inf" : (x < 0 ? "-inf" : "nan");
  char buf[64];
  if (a != 0 && a < 0.01) {
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return buf;
  }
  return Fixed(x, a < 100 ? 2 : (a < 1000 ? 1 : 0));
}

void ValidateDemand(const AxisDemand& d, const std::string& where) {
  const std::size_t n = d.t_s.size();
  if (n == 0) throw InputError(where + ": t_s is empty");
  auto check_series = [&](const std::vector<double>& x, const char* name) {
    if (x.size() != n) {
      throw InputError(where + ": " + name + " has " + std::to_string(x.size()) + " samples, t_s has " +
                       std::to_string(n));
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(x[k])) throw InputError(where + ": " + name + "[" + std::to_string(k) + "] is not finite");
    }
  };
  check_series(d.t_s, "t_s");
  check_series(d.force_N, "force_N");
  check_series(d.v_mps, "v_mps");
  check_series(d.a_mps2, "a_mps2");
  for (std::size_t k = 1; k < n; ++k) {
    if (!(d.t_s[k] > d.t_s[k - 1])) {
      throw InputError(where + ": t_s not strictly increasing at sample " + std::to_string(k) + " (" +
                       std::to_string(d.t_s[k - 1]) + " s then " + std::to_string(d.t_s[k]) + " s)");
    }
  }
  try {
    CycleMask(n, d.cycles);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

double RmsOverCycles(const std::vector<double>& x, const std::vector<std::pair<std::size_t, std::size_t>>& cycles) {
  const std::vector<char> mask = CycleMask(x.size(), cycles);
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (mask[k]) {
      sum += x[k] * x[k];
      ++count;
    }
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

DrivetrainParams MakeDrivetrain(const Motor& motor, const GearStage& stage, const AxisMechanics& mech) {
  DrivetrainParams d;
  d.travel_per_rev_m = mech.travel_per_rev_m;
  d.gear_ratio = stage.ratio.value;
  d.gear_efficiency = stage.efficiency.value;
  d.motor_inertia_kgm2 = motor.rotor_inertia_kgm2.value;
  d.gear_inertia_kgm2 = stage.input_inertia_kgm2.value;
  d.output_inertia_kgm2 = mech.output_inertia_kgm2;
  return d;
}

MotorSeries ComputeSeries(const AxisDemand& demand, const DrivetrainParams& drivetrain) {
  const std::size_t n = demand.t_s.size();
  MotorSeries s;
  s.out_torque_Nm.resize(n);
  s.out_speed_rpm.resize(n);
  s.motor_torque_Nm.resize(n);
  s.motor_speed_rpm.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const DrivetrainSample x = EvaluateDrivetrain(drivetrain, demand.force_N[k], demand.v_mps[k], demand.a_mps2[k]);
    s.out_torque_Nm[k] = x.out_torque_Nm;
    s.out_speed_rpm[k] = x.out_speed_rpm;
    s.motor_torque_Nm[k] = x.motor_torque_Nm;
    s.motor_speed_rpm[k] = x.motor_speed_rpm;
  }
  return s;
}

AxisFigures ComputeFigures(const AxisDemand& demand, const DrivetrainParams& drivetrain, double moving_mass_kg,
                           const LinearStage* stage, double stroke_m) {
  const MotorSeries s = ComputeSeries(demand, drivetrain);
  AxisFigures f;
  f.peak_force_N = MaxAbs(demand.force_N);
  f.peak_speed_mps = MaxAbs(demand.v_mps);
  f.peak_accel_mps2 = MaxAbs(demand.a_mps2);
  f.peak_out_torque_Nm = MaxAbs(s.out_torque_Nm);
  f.rms_out_torque_Nm = RmsOverCycles(s.out_torque_Nm, demand.cycles);
  f.peak_out_speed_rpm = MaxAbs(s.out_speed_rpm);
  f.peak_motor_torque_Nm = MaxAbs(s.motor_torque_Nm);
  f.rms_motor_torque_Nm = RmsOverCycles(s.motor_torque_Nm, demand.cycles);
  f.peak_motor_speed_rpm = MaxAbs(s.motor_speed_rpm);
  f.inertia_ratio = ReflectedLoadInertia_kgm2(drivetrain, moving_mass_kg) / drivetrain.motor_inertia_kgm2;
  if (stage) {
    // The worst sample of each speed-dependent stage rule: max_k |x_k| / limit(|v_k|).
    double worst_force = -1, worst_torque = -1;
    for (std::size_t k = 0; k < demand.t_s.size(); ++k) {
      const double speed = std::fabs(demand.v_mps[k]);
      const double force_limit = RowLimit(stage->max_force_by_speed, speed);
      const double torque_limit = StageTorqueLimit_Nm(*stage, speed, stroke_m);
      const double force = std::fabs(demand.force_N[k]), torque = std::fabs(s.out_torque_Nm[k]);
      if (force / force_limit > worst_force) {
        worst_force = force / force_limit;
        f.stage_force_N = force;
        f.stage_force_limit_N = force_limit;
      }
      if (torque / torque_limit > worst_torque) {
        worst_torque = torque / torque_limit;
        f.stage_torque_Nm = torque;
        f.stage_torque_limit_Nm = torque_limit;
      }
    }
  }

  const std::size_t n = demand.t_s.size();
  const double dt_s = n > 1 ? (demand.t_s.back() - demand.t_s.front()) / static_cast<double>(n - 1) : 0.0;
  const std::vector<char> mask = CycleMask(n, demand.cycles);
  const double used_s = static_cast<double>(std::count(mask.begin(), mask.end(), 1)) * dt_s;
  if (demand.cycles.empty()) {
    f.rms_basis = "whole record (no whole gait cycle given), " + Fixed(used_s, 3) + " s";
  } else {
    f.rms_basis = std::to_string(demand.cycles.size()) + (demand.cycles.size() == 1 ? " whole gait cycle, " : " whole gait cycles, ") +
                  Fixed(used_s, 3) + " s";
  }
  return f;
}

namespace {

// The worst over the feet, field by field (the stage rows: the foot with the higher demand / limit).
AxisFigures WorstOverFeet(const std::vector<AxisFigures>& feet, const std::vector<AxisDemand>& per_foot) {
  AxisFigures w;
  for (std::size_t k = 0; k < feet.size(); ++k) {
    const AxisFigures& f = feet[k];
    w.peak_force_N = std::max(w.peak_force_N, f.peak_force_N);
    w.peak_speed_mps = std::max(w.peak_speed_mps, f.peak_speed_mps);
    w.peak_accel_mps2 = std::max(w.peak_accel_mps2, f.peak_accel_mps2);
    w.peak_out_torque_Nm = std::max(w.peak_out_torque_Nm, f.peak_out_torque_Nm);
    w.rms_out_torque_Nm = std::max(w.rms_out_torque_Nm, f.rms_out_torque_Nm);
    w.peak_out_speed_rpm = std::max(w.peak_out_speed_rpm, f.peak_out_speed_rpm);
    w.peak_motor_torque_Nm = std::max(w.peak_motor_torque_Nm, f.peak_motor_torque_Nm);
    w.rms_motor_torque_Nm = std::max(w.rms_motor_torque_Nm, f.rms_motor_torque_Nm);
    w.peak_motor_speed_rpm = std::max(w.peak_motor_speed_rpm, f.peak_motor_speed_rpm);
    w.inertia_ratio = std::max(w.inertia_ratio, f.inertia_ratio);
    if (k == 0 || f.stage_force_N * w.stage_force_limit_N > w.stage_force_N * f.stage_force_limit_N) {
      w.stage_force_N = f.stage_force_N;
      w.stage_force_limit_N = f.stage_force_limit_N;
    }
    if (k == 0 || f.stage_torque_Nm * w.stage_torque_limit_Nm > w.stage_torque_Nm * f.stage_torque_limit_Nm) {
      w.stage_torque_Nm = f.stage_torque_Nm;
      w.stage_torque_limit_Nm = f.stage_torque_limit_Nm;
    }
    w.rms_basis += (k ? "; " : "") + FootName(per_foot[k], static_cast<int>(k)) + ": " + f.rms_basis;
  }
  return w;
}

using FigureOf = std::function<double(const AxisFigures&)>;

// One rule checked on the candidate's feet. Its limit may depend on the foot's figures (the stage's
// speed-dependent rows): the worse foot is the one with the higher demand / limit. An infinite limit (direct
// drive) is no check. A failing rule adds its reason.
void AddRule(Candidate& c, const std::vector<AxisDemand>& per_foot, const char* rule, const char* description,
             const std::string& unit, double margin, const FigureOf& figure, const FigureOf& limit_of) {
  RuleCheck r;
  r.rule = rule;
  r.description = description;
  r.unit = unit;
  r.margin = margin;
  for (std::size_t k = 0; k < c.per_foot.size(); ++k) {
    const double v = figure(c.per_foot[k]);
    const double lim = limit_of(c.per_foot[k]);
    if (r.foot < 0 || v * r.limit > r.demand * lim) {
      r.demand = v;
      r.limit = lim;
      r.foot = static_cast<int>(k);
    }
  }
  const double limit = r.limit;
  if (std::isinf(limit)) return;  // no limit (direct drive): nothing to check
  r.utilisation = r.demand / limit;
  const double required = r.demand * (1.0 + margin);
  r.passes = required <= limit;
  const double headroom = r.demand > 0 ? limit / r.demand - 1.0 : kInf;
  c.min_margin = std::min(c.min_margin, headroom);
  if (!r.passes) {
    std::ostringstream os;
    os << description << " " << WithUnit(r.demand, unit) << " ("
       << FootName(per_foot[static_cast<std::size_t>(r.foot)], r.foot) << ") x (1 + " << Fixed(margin, 2)
       << ") = " << WithUnit(required, unit) << " > limit " << WithUnit(limit, unit) << ", by "
       << WithUnit(required - limit, unit);
    c.reasons.push_back(os.str());
  }
  c.checks.push_back(std::move(r));
}

// The vendor rules of the motor, the gear stage and the linear stage, in this order.
void AddRules(Candidate& c, const std::vector<AxisDemand>& per_foot, const Motor& motor, const GearStage& stage,
              const AxisMechanics& mech, const Margins& margins) {
  const auto add = [&](const char* rule, const char* description, const std::string& unit, double limit,
                       double margin, const FigureOf& figure) {
    AddRule(c, per_foot, rule, description, unit, margin, figure, [limit](const AxisFigures&) { return limit; });
  };
  add("peak_motor_torque", "peak motor torque", "N·m", motor.peak_torque_Nm.value, margins.peak_torque,
      [](const AxisFigures& f) { return f.peak_motor_torque_Nm; });
  add("rms_motor_torque", "RMS motor torque", "N·m", motor.rated_torque_Nm.value, margins.rms_torque,
      [](const AxisFigures& f) { return f.rms_motor_torque_Nm; });
  add("peak_motor_speed", "peak motor speed", "rpm", motor.max_speed_rpm.value, margins.speed,
      [](const AxisFigures& f) { return f.peak_motor_speed_rpm; });
  add("inertia_ratio", "load-to-rotor inertia ratio", "1", motor.max_inertia_ratio.value, margins.inertia_ratio,
      [](const AxisFigures& f) { return f.inertia_ratio; });
  add("gear_peak_torque", "peak gearbox output torque", "N·m", stage.peak_output_torque_Nm.value, margins.peak_torque,
      [](const AxisFigures& f) { return f.peak_out_torque_Nm; });
  add("gear_rms_torque", "RMS gearbox output torque", "N·m", stage.rated_output_torque_Nm.value, margins.rms_torque,
      [](const AxisFigures& f) { return f.rms_out_torque_Nm; });
  add("gear_input_speed", "gearbox input speed", "rpm", stage.max_input_speed_rpm.value, margins.speed,
      [](const AxisFigures& f) { return f.peak_motor_speed_rpm; });
  if (const LinearStage* st = mech.stage) {
    AddRule(c, per_foot, "stage_force", "stage action force", "N", margins.peak_torque,
            [](const AxisFigures& f) { return f.stage_force_N; },
            [](const AxisFigures& f) { return f.stage_force_limit_N; });
    AddRule(c, per_foot, "stage_drive_torque", "stage drive-shaft torque", "N·m", margins.peak_torque,
            [](const AxisFigures& f) { return f.stage_torque_Nm; },
            [](const AxisFigures& f) { return f.stage_torque_limit_Nm; });
    add("stage_speed", "stage speed", "m/s", st->max_speed_mps.value, margins.speed,
        [](const AxisFigures& f) { return f.peak_speed_mps; });
    add("stage_accel", "stage acceleration", "m/s^2", st->max_accel_mps2.value, margins.accel,
        [](const AxisFigures& f) { return f.peak_accel_mps2; });
  }
}

}  // namespace

Candidate EvaluateCandidate(const std::string& axis, const std::vector<AxisDemand>& per_foot, const Motor& motor,
                            const Gearbox& gearbox, const GearStage& stage, const AxisMechanics& mech,
                            const Margins& margins) {
  Candidate c;
  c.axis = axis;
  c.motor = motor.id;
  c.gearbox = gearbox.id;
  c.gear_ratio = stage.ratio.value;
  const DrivetrainParams d = MakeDrivetrain(motor, stage, mech);
  for (const AxisDemand& demand : per_foot) {
    c.per_foot.push_back(ComputeFigures(demand, d, mech.moving_mass_kg, mech.stage, mech.stroke_m));
  }
  c.figures = WorstOverFeet(c.per_foot, per_foot);
  c.min_margin = kInf;
  AddRules(c, per_foot, motor, stage, mech, margins);
  c.passes = c.reasons.empty();
  return c;
}

std::vector<Candidate> Sweep(const std::string& axis, const std::vector<AxisDemand>& per_foot,
                             const Catalog& catalog, double travel_per_rev_m, double moving_mass_kg,
                             const Margins& margins) {
  AxisMechanics mech;
  mech.travel_per_rev_m = travel_per_rev_m;
  mech.moving_mass_kg = moving_mass_kg;
  return Sweep(axis, per_foot, catalog, mech, margins);
}

std::vector<Candidate> Sweep(const std::string& axis, const std::vector<AxisDemand>& per_foot,
                             const Catalog& catalog, const AxisMechanics& mech, const Margins& margins) {
  const std::string where = "sizing of axis " + axis;
  if (per_foot.empty()) throw InputError(where + ": no foot demand given");
  for (std::size_t k = 0; k < per_foot.size(); ++k) {
    ValidateDemand(per_foot[k], where + ", " + FootName(per_foot[k], static_cast<int>(k)));
  }
  if (!(mech.travel_per_rev_m > 0) || !std::isfinite(mech.travel_per_rev_m)) {
    throw InputError(where + ": travel_per_rev_m must be > 0, got " + std::to_string(mech.travel_per_rev_m));
  }
  if (!(mech.moving_mass_kg >= 0) || !std::isfinite(mech.moving_mass_kg)) {
    throw InputError(where + ": moving_mass_kg must be >= 0, got " + std::to_string(mech.moving_mass_kg));
  }
  if (!(mech.output_inertia_kgm2 >= 0)) throw InputError(where + ": output_inertia_kgm2 must be >= 0");

  struct Entry {
    Candidate c;
    double power_W, torque_Nm, worst;  // worst required/limit over the failing rules
  };
  std::vector<Entry> entries;
  for (const Motor& m : catalog.motors) {
    for (const Gearbox& g : catalog.gearboxes) {
      for (const GearStage& s : g.ratios) {
        Entry e{EvaluateCandidate(axis, per_foot, m, g, s, mech, margins), m.rated_power_W.value,
                m.rated_torque_Nm.value, 0.0};
        for (const RuleCheck& r : e.c.checks) {
          if (!r.passes) e.worst = std::max(e.worst, r.demand * (1.0 + r.margin) / r.limit);
        }
        entries.push_back(std::move(e));
      }
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    if (a.c.passes != b.c.passes) return a.c.passes;
    if (a.c.passes) {
      if (a.power_W != b.power_W) return a.power_W < b.power_W;
      if (a.torque_Nm != b.torque_Nm) return a.torque_Nm < b.torque_Nm;
      return a.c.min_margin > b.c.min_margin;
    }
    return a.worst < b.worst;
  });
  std::vector<Candidate> out;
  out.reserve(entries.size());
  for (Entry& e : entries) {
    e.c.rank = static_cast<int>(out.size()) + 1;
    out.push_back(std::move(e.c));
  }
  return out;
}

const Candidate* BestCandidate(const std::vector<Candidate>& sweep) {
  for (const Candidate& c : sweep) {
    if (c.passes) return &c;
  }
  return nullptr;
}

const Candidate* FindCandidate(const std::vector<Candidate>& sweep, const std::string& motor,
                               const std::string& gearbox, double gear_ratio) {
  for (const Candidate& c : sweep) {
    if (c.motor == motor && c.gearbox == gearbox && std::fabs(c.gear_ratio - gear_ratio) < 1e-9) return &c;
  }
  return nullptr;
}

RuleCheck CheckWorkspace(const std::string& axis, double min_m, double max_m, double limit_m, const Margins& margins) {
  RuleCheck r;
  r.rule = "workspace_" + axis;
  r.description = "trajectory range on " + axis;
  r.unit = "m";
  r.demand = max_m - min_m;
  r.limit = limit_m;
  r.margin = margins.workspace_m;
  r.utilisation = limit_m > 0 ? r.demand / limit_m : kInf;
  r.passes = r.demand + 2.0 * margins.workspace_m <= limit_m;
  return r;
}

profile::Drivetrain ToProfileDrivetrain(const Catalog& catalog, const Candidate& candidate, double travel_per_rev_m) {
  const Motor* m = catalog.FindMotor(candidate.motor);
  const GearStage* s = catalog.FindStage(candidate.gearbox, candidate.gear_ratio);
  if (!m || !s) {
    throw InputError("candidate " + candidate.motor + " / " + candidate.gearbox + " " +
                     FormatNumber(candidate.gear_ratio) + ":1 is not in the catalog");
  }
  profile::Drivetrain d;
  d.motor = m->id;
  d.motor_rated_torque_Nm = m->rated_torque_Nm.value;
  d.motor_peak_torque_Nm = m->peak_torque_Nm.value;
  d.motor_max_speed_rpm = m->max_speed_rpm.value;
  d.motor_rated_speed_rpm = m->rated_speed_rpm.value;
  d.motor_inertia_kgm2 = m->rotor_inertia_kgm2.value;
  d.motor_torque_constant_Nm_per_A = m->torque_constant_Nm_per_A.value;
  d.max_inertia_ratio = m->max_inertia_ratio.value;
  d.gearbox = candidate.gearbox;
  d.gear_ratio = s->ratio.value;
  d.gear_efficiency = s->efficiency.value;
  d.gear_inertia_kgm2 = s->input_inertia_kgm2.value;
  d.travel_per_rev_m = travel_per_rev_m;
  return d;
}

std::vector<Quantity> NumbersUsed(const Catalog& catalog, const Candidate& candidate) {
  std::vector<Quantity> out;
  if (const Motor* m = catalog.FindMotor(candidate.motor)) {
    for (const Quantity* q : QuantitiesOf(*m)) out.push_back(*q);
  }
  if (const GearStage* s = catalog.FindStage(candidate.gearbox, candidate.gear_ratio)) {
    for (const Quantity* q : QuantitiesOf(*s)) out.push_back(*q);
  }
  return out;
}

Margins MarginsFromYaml(const std::string& yaml_text, const std::string& where) {
  Margins m;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(where + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root || root.IsNull()) return m;
  if (!root.IsMap()) throw InputError(where + ": margins must be a map");
  const std::pair<const char*, double*> fields[] = {{"peak_torque", &m.peak_torque},
                                                    {"rms_torque", &m.rms_torque},
                                                    {"speed", &m.speed},
                                                    {"inertia_ratio", &m.inertia_ratio},
                                                    {"accel", &m.accel},
                                                    {"workspace_m", &m.workspace_m}};
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    double* target = nullptr;
    for (const auto& f : fields) {
      if (key == f.first) target = f.second;
    }
    const std::string at = where + ":" + std::to_string(kv.first.Mark().line + 1) + ": " + key;
    if (!target) throw InputError(at + ": unknown margin (peak_torque, rms_torque, speed, inertia_ratio, accel, workspace_m)");
    double v = 0;
    try {
      v = kv.second.as<double>();
    } catch (const YAML::BadConversion&) {
      throw InputError(at + ": must be a number");
    }
    if (!(v >= 0) || !std::isfinite(v)) throw InputError(at + ": must be >= 0 and finite");
    *target = v;
  }
  return m;
}

}  // namespace forcebot::sizing
