// Rig profile I/O (see profile_io.hpp): YAML <-> RigProfile, validation, provenance notes.
// Not real-time; runs once before any loop. One visitor (VisitProfile) lists every field once with its key,
// bounds and whether it is required; the loader, the writer and the comparer all walk that one list, so they
// cannot disagree about a field. Rules that span several fields live in Loader::CrossChecks.
#include "control/profile/profile_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "control/common/input_error.hpp"
#include "control/common/input_file.hpp"
#include "control/common/write_error.hpp"

namespace forcebot::profile {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// kOptional: the header gives a documented default; the loader uses it and records a note.
enum class Need { kRequired, kOptional };

// The interval a value must lie in.
struct Bound {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
};
Bound Any() { return {}; }
Bound Positive() { return {0.0, kInf, true, false}; }
Bound NonNegative() { return {0.0, kInf, false, false}; }
Bound AtLeast(double lo) { return {lo, kInf, false, false}; }
Bound Fraction() { return {0.0, 1.0, true, false}; }            // (0, 1], efficiencies
Bound PositiveAtMost(double hi) { return {0.0, hi, true, false}; }
Bound Between(double lo, double hi) { return {lo, hi, false, false}; }
// Physical ranges of the safety-relevant values (beyond them a value is a typo or a unit slip, not a setting):
constexpr double kMaxAxisSpeed_mps = 3.0, kMaxAxisAccel_mps2 = 200.0;
constexpr double kMaxAdmittanceMass_kg = 1000.0, kMaxAdmittanceDamping_Ns_per_m = 1e5;

const std::vector<std::string> kAnyString{};
const std::vector<std::string> kDiscretisations{"zoh", "backward_euler", "forward_euler"};
const std::vector<std::string> kSpeedModes{"fixed", "dynamic"};

std::string FormatDouble(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest form that reads back to the same double
  return std::string(buf, r.ptr);
}

std::string Quote(const std::string& s) {
  std::string o = "\"";
  for (const unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char b[8];
          std::snprintf(b, sizeof b, "\\x%02x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

std::string JoinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string JoinList(const std::vector<std::string>& v, const char* sep) {
  std::string o;
  for (size_t i = 0; i < v.size(); ++i) o += (i ? sep : "") + v[i];
  return o;
}

std::string DescribeBound(const Bound& b) {
  const bool has_lo = std::isfinite(b.lo), has_hi = std::isfinite(b.hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (b.lo_open ? "(" : "[") + FormatDouble(b.lo) + ", " + FormatDouble(b.hi) +
           (b.hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(b.lo_open ? "> " : ">= ") + FormatDouble(b.lo);
  if (has_hi) return std::string(b.hi_open ? "< " : "<= ") + FormatDouble(b.hi);
  return "finite";
}

bool InBound(double v, const Bound& b) {
  const bool lo_ok = b.lo_open ? v > b.lo : v >= b.lo;
  const bool hi_ok = b.hi_open ? v < b.hi : v <= b.hi;
  return lo_ok && hi_ok;
}

std::string Describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a section (map)";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "an undefined node";
  }
}

// YAML 1.2 core-schema spellings of +-inf and nan map to the doubles (so they can be rejected as non-finite).
bool ParseDouble(std::string s, double& v) {
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == ".inf") { v = kInf; return true; }
  if (lower == "-.inf") { v = -kInf; return true; }
  if (lower == ".nan") { v = std::numeric_limits<double>::quiet_NaN(); return true; }
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool QuotedString(const YAML::Node& n) {
  const std::string& t = n.Tag();
  return t == "!" || t == "tag:yaml.org,2002:str";
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The closest candidate within a typo's reach, or "" when nothing is close.
std::string Nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  return best;
}

// ---- the schema: every field once -------------------------------------------------------------------------

template <class V>
void VisitAxis(V& v, Axis& a) {
  v.Section("drivetrain", Need::kRequired, "motor + gearbox + linear stage; output = gearbox shaft", [&] {
    Drivetrain& d = a.drivetrain;
    v.Str("motor", d.motor, Need::kRequired, kAnyString, true);
    v.Num("motor_rated_torque_Nm", d.motor_rated_torque_Nm, Positive(), Need::kRequired);
    v.Num("motor_peak_torque_Nm", d.motor_peak_torque_Nm, Positive(), Need::kRequired);
    v.Num("motor_max_speed_rpm", d.motor_max_speed_rpm, Positive(), Need::kRequired);
    v.Num("motor_rated_speed_rpm", d.motor_rated_speed_rpm, Positive(), Need::kRequired);
    v.Num("motor_inertia_kgm2", d.motor_inertia_kgm2, Positive(), Need::kRequired);
    v.Num("motor_torque_constant_Nm_per_A", d.motor_torque_constant_Nm_per_A, Positive(), Need::kRequired);
    v.Num("max_inertia_ratio", d.max_inertia_ratio, Positive(), Need::kRequired);
    v.Str("gearbox", d.gearbox, Need::kRequired, kAnyString, true);
    v.Num("gear_ratio", d.gear_ratio, AtLeast(1.0), Need::kRequired);
    v.Num("gear_efficiency", d.gear_efficiency, Fraction(), Need::kRequired);
    v.Num("gear_inertia_kgm2", d.gear_inertia_kgm2, NonNegative(), Need::kRequired);
    v.Num("travel_per_rev_m", d.travel_per_rev_m, Positive(), Need::kRequired);
    v.Str("stage", d.stage, Need::kOptional, kAnyString, false);
    v.Num("encoder_counts_per_rev", d.encoder_counts_per_rev, AtLeast(1.0), Need::kOptional);
  });
  v.Section("mechanics", Need::kRequired, "what the axis moves and what resists it", [&] {
    Mechanics& m = a.mechanics;
    v.Num("moving_mass_kg", m.moving_mass_kg, Positive(), Need::kRequired);
    v.Num("coulomb_friction_N", m.coulomb_friction_N, NonNegative(), Need::kRequired);
    v.Num("viscous_friction_Ns_per_m", m.viscous_friction_Ns_per_m, NonNegative(), Need::kRequired);
  });
  v.Section("limits", Need::kRequired, "hard travel (limit switches), soft margin, speed, acceleration", [&] {
    Limits& l = a.limits;
    v.Num("min_m", l.min_m, Any(), Need::kRequired);
    v.Num("max_m", l.max_m, Any(), Need::kRequired);
    v.Num("soft_margin_m", l.soft_margin_m, NonNegative(), Need::kOptional);
    v.Num("max_speed_mps", l.max_speed_mps, PositiveAtMost(kMaxAxisSpeed_mps), Need::kOptional);
    v.Num("max_accel_mps2", l.max_accel_mps2, PositiveAtMost(kMaxAxisAccel_mps2), Need::kOptional);
  });
  v.Section("velocity_loop", Need::kOptional, "v/v_cmd = gain e^(-delay s) / (tau s + 1)", [&] {
    VelocityLoop& l = a.velocity_loop;
    v.Num("gain", l.gain, Between(0.1, 10.0), Need::kOptional);
    v.Num("tau_s", l.tau_s, Between(1e-4, 1.0), Need::kOptional);
    v.Num("delay_s", l.delay_s, Between(0.0, 0.5), Need::kOptional);
    v.Str("provenance", l.provenance, Need::kOptional, kAnyString, false);
  });
  v.Section("admittance", Need::kOptional, "m_v dv/dt + c_v v = f", [&] {
    Admittance& ad = a.admittance;
    v.Num("mass_kg", ad.mass_kg, PositiveAtMost(kMaxAdmittanceMass_kg), Need::kOptional);
    v.Num("damping_Ns_per_m", ad.damping_Ns_per_m, PositiveAtMost(kMaxAdmittanceDamping_Ns_per_m), Need::kOptional);
    v.Num("transition_mass_kg", ad.transition_mass_kg, Between(0.0, kMaxAdmittanceMass_kg), Need::kOptional);
    v.Num("transition_damping_Ns_per_m", ad.transition_damping_Ns_per_m, Between(0.0, kMaxAdmittanceDamping_Ns_per_m),
          Need::kOptional);
    v.Num("transition_window_s", ad.transition_window_s, Between(0.0, 1.0), Need::kOptional);
    v.Str("discretisation", ad.discretisation, Need::kOptional, kDiscretisations, true);
    v.Str("provenance", ad.provenance, Need::kOptional, kAnyString, false);
  });
}

template <class V>
void VisitProfile(V& v, RigProfile& p) {
  v.Str("name", p.name, Need::kOptional, kAnyString, true);
  v.Str("generated_by", p.generated_by, Need::kOptional, kAnyString, false);
  v.Num("design_user_mass_kg", p.design_user_mass_kg, Positive(), Need::kOptional);
  v.Section("workspace", Need::kOptional, "rig frame: x forward, z up", [&] {
    Workspace& w = p.workspace;
    v.Num("x_range_m", w.x_range_m, Positive(), Need::kOptional);
    v.Num("z_range_m", w.z_range_m, Positive(), Need::kOptional);
    v.Num("x_center_m", w.x_center_m, Any(), Need::kOptional);
    v.Num("ground_z_m", w.ground_z_m, Any(), Need::kOptional);
    v.Num("margin_m", w.margin_m, NonNegative(), Need::kOptional);
  });
  v.Section("axes", Need::kRequired, "identical on both gantries", [&] {
    v.Section("x", Need::kRequired, nullptr, [&] { VisitAxis(v, p.x); });
    v.Section("z", Need::kRequired, nullptr, [&] { VisitAxis(v, p.z); });
  });
  v.Section("control", Need::kOptional, nullptr, [&] {
    v.Num("period_s", p.control.period_s, Between(1e-4, 0.1), Need::kOptional);  // 10 kHz .. 10 Hz
  });
  v.Section("walking", Need::kOptional, "walking algorithm, gait phase thresholds", [&] {
    Walking& w = p.walking;
    v.Str("speed_mode", w.speed_mode, Need::kOptional, kSpeedModes, true);
    v.Num("speed_mps", w.speed_mps, NonNegative(), Need::kOptional);
    v.Num("max_speed_mps", w.max_speed_mps, Positive(), Need::kOptional);
    v.Num("user_mass_kg", w.user_mass_kg, Positive(), Need::kOptional);
    v.Num("speed_bias_deadband_N", w.speed_bias_deadband_N, NonNegative(), Need::kOptional);
    v.Num("speed_leak_per_s", w.speed_leak_per_s, NonNegative(), Need::kOptional);
    v.Num("swing_lift_force_N", w.swing_lift_force_N, Positive(), Need::kOptional);
    v.Num("stance_load_force_N", w.stance_load_force_N, Positive(), Need::kOptional);
    v.Num("debounce_s", w.debounce_s, NonNegative(), Need::kOptional);
    v.Num("ground_contact_tolerance_m", w.ground_contact_tolerance_m, Positive(), Need::kOptional);
    v.Num("toe_off_unload_force_N", w.toe_off_unload_force_N, NonNegative(), Need::kOptional);
    v.Num("push_off_assist_vx_mps", w.push_off_assist_vx_mps, NonNegative(), Need::kOptional);
    v.Num("push_off_assist_vz_mps", w.push_off_assist_vz_mps, NonNegative(), Need::kOptional);
    v.Num("push_off_assist_window_s", w.push_off_assist_window_s, NonNegative(), Need::kOptional);
    v.Num("swing_feedforward_gain", w.swing_feedforward_gain, NonNegative(), Need::kOptional);
  });
  v.Section("safety", Need::kOptional, "supervisor", [&] {
    Safety& s = p.safety;
    v.Num("max_actuator_speed_mps", s.max_actuator_speed_mps, PositiveAtMost(kMaxAxisSpeed_mps), Need::kOptional);
    v.Num("max_walking_speed_mps", s.max_walking_speed_mps, PositiveAtMost(kMaxAxisSpeed_mps), Need::kOptional);
    // A safe stop must brake within the travel yet not jolt the user: 0.5 m/s^2 .. 5 g.
    v.Num("stop_decel_mps2", s.stop_decel_mps2, Between(0.5, 50.0), Need::kOptional);
    v.Num("estop_heartbeat_period_s", s.estop_heartbeat_period_s, PositiveAtMost(1.0), Need::kOptional);
    v.Int("estop_missed_periods", s.estop_missed_periods, AtLeast(1.0), Need::kOptional);
    v.Num("sensor_timeout_s", s.sensor_timeout_s, PositiveAtMost(1.0), Need::kOptional);
    v.Num("sensor_max_force_N", s.sensor_max_force_N, Positive(), Need::kOptional);
    v.Num("command_timeout_s", s.command_timeout_s, PositiveAtMost(1.0), Need::kOptional);
    // A compliant VR side beats at 10 Hz or faster: the timeout is at least one of its periods, at most 1 s blind.
    v.Num("vr_heartbeat_timeout_s", s.vr_heartbeat_timeout_s, Between(0.1, 1.0), Need::kOptional);
  });
  v.Section("sensor", Need::kOptional, "force sensor + rubber layer, for the simulated rig", [&] {
    SensorModel& s = p.sensor;
    v.Num("stiffness_N_per_m", s.stiffness_N_per_m, Positive(), Need::kOptional);
    v.Num("damping_Ns_per_m", s.damping_Ns_per_m, NonNegative(), Need::kOptional);
    v.Num("noise_N", s.noise_N, NonNegative(), Need::kOptional);
    v.Num("quantisation_N", s.quantisation_N, NonNegative(), Need::kOptional);
    v.Int("latency_cycles", s.latency_cycles, AtLeast(0.0), Need::kOptional);
  });
  v.Section("user", Need::kOptional, "the simulated rig's virtual user", [&] {
    VirtualUser& u = p.user;
    v.Num("mass_kg", u.mass_kg, Positive(), Need::kOptional);
    v.Num("leg_stiffness_N_per_m", u.leg_stiffness_N_per_m, Positive(), Need::kOptional);
    v.Num("leg_damping_Ns_per_m", u.leg_damping_Ns_per_m, Positive(), Need::kOptional);
    v.Num("leg_stiffness_min_N_per_m", u.leg_stiffness_min_N_per_m, Positive(), Need::kOptional);
    v.Num("leg_stiffness_max_N_per_m", u.leg_stiffness_max_N_per_m, Positive(), Need::kOptional);
    v.Num("leg_damping_min_Ns_per_m", u.leg_damping_min_Ns_per_m, Positive(), Need::kOptional);
    v.Num("leg_damping_max_Ns_per_m", u.leg_damping_max_Ns_per_m, Positive(), Need::kOptional);
    v.Num("leg_mass_kg", u.leg_mass_kg, Positive(), Need::kOptional);
  });
  v.Section("vr", Need::kOptional, "the VR link (forcebot-vr/1)", [&] {
    v.Str("token_file", p.vr.token_file, Need::kOptional, kAnyString, false);
  });
  v.Bus("bus", p.bus_yaml);
}

// ---- loading ----------------------------------------------------------------------------------------------

struct Entry {
  std::string key;
  YAML::Node value;
  int line = 0, column = 0;
  bool used = false;
};

struct Frame {
  std::string path;
  std::vector<Entry> entries;
  int line = 0;                         // line of the section's key (0 for the document)
  bool absent = false;                  // an optional section that is not in the file: defaults are listed
  std::vector<std::string> known;       // field and section names visited here
  std::vector<std::string> candidates;  // known + provenance keys, for "did you mean"
};

class Loader {
 public:
  explicit Loader(LoadResult& r) : r_(r) {}

  void Run(const YAML::Node& root, RigProfile& p) {
    frames_.push_back(MakeFrame("", root, 0));
    VisitProfile(*this, p);
    CheckUnknown(frames_.back());
    frames_.pop_back();
    CrossChecks(p);
  }

  template <class F>
  void Section(const char* key, Need need, const char* /*comment*/, F body) {
    Frame& f = frames_.back();
    f.known.push_back(key);
    f.candidates.push_back(key);
    const std::string path = JoinPath(f.path, key);
    if (f.absent) {
      PushAbsent(path);
      body();
      frames_.pop_back();
      return;
    }
    Entry* e = Take(f, key);
    if (!e) {
      if (need == Need::kRequired) {
        Fail(path, "missing required section", f.line, 0);
        return;
      }
      absent_root_ = path;
      absent_defaults_.clear();
      PushAbsent(path);
      body();
      frames_.pop_back();
      r_.notes.push_back(path + ": section absent; defaults used: " + JoinList(absent_defaults_, ", "));
      absent_root_.clear();
      return;
    }
    lines_[path] = e->line;
    if (!e->value.IsMap()) {
      Fail(path, "expected a section (a map of keys), got " + Describe(e->value), *e);
      return;
    }
    frames_.push_back(MakeFrame(path, e->value, e->line));
    body();
    CheckUnknown(frames_.back());
    frames_.pop_back();
  }

  void Num(const char* key, double& x, Bound b, Need need) {
    Field(key, need, FormatDouble(x), [&](const Entry& e, const std::string& path) {
      double v = 0;
      if (!ParseNumber(e, path, v)) return;
      if (!InBound(v, b)) return Fail(path, "must be " + DescribeBound(b) + " (got " + e.value.Scalar() + ")", e);
      x = v;
    });
  }

  void Int(const char* key, int& x, Bound b, Need need) {
    Field(key, need, std::to_string(x), [&](const Entry& e, const std::string& path) {
      double v = 0;
      if (!ParseNumber(e, path, v)) return;
      if (v != std::floor(v) || std::fabs(v) > 1e9) {
        return Fail(path, "must be an integer (got " + e.value.Scalar() + ")", e);
      }
      if (!InBound(v, b)) return Fail(path, "must be " + DescribeBound(b) + " (got " + e.value.Scalar() + ")", e);
      x = static_cast<int>(v);
    });
  }

  void Str(const char* key, std::string& s, Need need, const std::vector<std::string>& allowed, bool nonempty) {
    Field(key, need, Quote(s), [&](const Entry& e, const std::string& path) {
      if (!e.value.IsScalar()) return Fail(path, "expected a string, got " + Describe(e.value), e);
      const std::string& v = e.value.Scalar();
      if (nonempty && v.empty()) return Fail(path, "must not be empty", e);
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
        const std::string near = Nearest(v, allowed);
        return Fail(path, "must be one of " + JoinList(allowed, ", ") + " (got '" + v + "')" +
                              (near.empty() ? "" : "; did you mean '" + near + "'?"), e);
      }
      s = v;
    });
  }

  // The `bus:` section belongs to control/can: kept verbatim, not interpreted here.
  void Bus(const char* key, std::string& s) {
    Frame& f = frames_.back();
    f.known.push_back(key);
    f.candidates.push_back(key);
    Entry* e = Take(f, key);
    if (!e) return;
    YAML::Emitter em;
    em << e->value;
    s = em.c_str();
  }

 private:
  template <class Parse>
  void Field(const char* key, Need need, const std::string& default_repr, Parse parse) {
    Frame& f = frames_.back();
    const std::string k = key;
    f.known.push_back(k);
    f.candidates.insert(f.candidates.end(), {k, k + "_source", k + "_verified"});
    const std::string path = JoinPath(f.path, k);
    if (f.absent) {
      absent_defaults_.push_back(path.substr(absent_root_.size() + 1) + "=" + default_repr);
      return;
    }
    Entry* e = Take(f, k);
    Entry* src = Take(f, k + "_source");
    Entry* ver = Take(f, k + "_verified");
    if (!e) {
      if (src) Fail(path + "_source", "provenance note for '" + k + "', which is not given", *src);
      if (ver) Fail(path + "_verified", "provenance note for '" + k + "', which is not given", *ver);
      if (need == Need::kRequired) {
        Fail(path, "missing required key", f.line, 0);
      } else {
        r_.notes.push_back(path + ": not given; default " + default_repr + " used");
      }
      return;
    }
    lines_[path] = e->line;
    if (e->value.IsNull()) {
      Fail(path, "no value given", *e);
    } else {
      parse(*e, path);
    }
    ReadProvenance(path, src, ver);
  }

  void ReadProvenance(const std::string& path, const Entry* src, const Entry* ver) {
    if (!src && !ver) return;
    if (!src) return Fail(path + "_verified", "given without " + path + "_source (say where the value is from)", *ver);
    if (!ver) return Fail(path + "_source", "given without " + path + "_verified: true|false", *src);
    if (!src->value.IsScalar()) return Fail(path + "_source", "expected a string, got " + Describe(src->value), *src);
    bool verified = false;
    const std::string& v = ver->value.IsScalar() ? ver->value.Scalar() : std::string();
    if (ver->value.IsScalar() && !QuotedString(ver->value) && (v == "true" || v == "True" || v == "TRUE")) {
      verified = true;
    } else if (!(ver->value.IsScalar() && !QuotedString(ver->value) && (v == "false" || v == "False" || v == "FALSE"))) {
      return Fail(path + "_verified", "must be true or false (got " + Describe(ver->value) + ")", *ver);
    }
    r_.profile.sources.push_back({path, src->value.Scalar(), verified});
  }

  bool ParseNumber(const Entry& e, const std::string& path, double& v) {
    if (!e.value.IsScalar()) {
      Fail(path, "expected a number, got " + Describe(e.value), e);
      return false;
    }
    const std::string& s = e.value.Scalar();
    if (QuotedString(e.value)) {
      Fail(path, "number given as a string (\"" + s + "\"); write it without quotes", e);
      return false;
    }
    if (!ParseDouble(s, v)) {
      Fail(path, "not a number: '" + s + "'", e);
      return false;
    }
    if (!std::isfinite(v)) {
      Fail(path, "must be a finite number (got " + s + ")", e);
      return false;
    }
    return true;
  }

  Frame MakeFrame(const std::string& path, const YAML::Node& map, int line) {
    Frame f;
    f.path = path;
    f.line = line;
    std::map<std::string, int> first_line;
    for (auto it = map.begin(); it != map.end(); ++it) {
      Entry e;
      e.value = it->second;
      e.line = it->first.Mark().line + 1;
      e.column = it->first.Mark().column + 1;
      if (!it->first.IsScalar()) {
        Fail(JoinPath(path, "?"), "a key must be a plain name, got " + Describe(it->first), e);
        continue;
      }
      e.key = it->first.Scalar();
      const auto [pos, inserted] = first_line.emplace(e.key, e.line);
      if (!inserted) {
        Fail(JoinPath(path, e.key), "duplicate key (first given on line " + std::to_string(pos->second) + ")", e);
        e.used = true;  // reported once, as a duplicate
      }
      f.entries.push_back(e);
    }
    return f;
  }

  void PushAbsent(const std::string& path) {
    Frame f;
    f.path = path;
    f.absent = true;
    frames_.push_back(f);
  }

  static Entry* Take(Frame& f, const std::string& key) {
    for (Entry& e : f.entries) {
      if (!e.used && e.key == key) {
        e.used = true;
        return &e;
      }
    }
    return nullptr;
  }

  void CheckUnknown(const Frame& f) {
    for (const Entry& e : f.entries) {
      if (e.used) continue;
      const std::string near = Nearest(e.key, f.candidates);
      Fail(JoinPath(f.path, e.key),
           "unknown key '" + e.key + "'" +
               (near.empty() ? " (known keys here: " + JoinList(f.known, ", ") + ")" : "; did you mean '" + near + "'?"),
           e);
    }
  }

  void Fail(const std::string& key, const std::string& msg, int line, int column) {
    bad_.insert(key);
    r_.problems.push_back({key, msg, line, column});
  }
  void Fail(const std::string& key, const std::string& msg, const Entry& at) { Fail(key, msg, at.line, at.column); }

  // True when the key, a section holding it, or (for a section) a key inside it already has a problem.
  bool IsBad(const std::string& key) const {
    const auto under = [](const std::string& inner, const std::string& outer) {
      return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 && inner[outer.size()] == '.';
    };
    for (const std::string& b : bad_) {
      if (key == b || under(key, b) || under(b, key)) return true;
    }
    return false;
  }

  // A rule across fields, reported at `key`; skipped when one of its fields already has a problem.
  void Rule(bool ok, const std::string& key, const std::string& msg, std::initializer_list<std::string> deps) {
    if (ok || IsBad(key)) return;
    for (const std::string& d : deps) {
      if (IsBad(d)) return;
    }
    const auto it = lines_.find(key);
    Fail(key, msg, it == lines_.end() ? 0 : it->second, 0);
  }

  void CrossChecks(const RigProfile& p) {
    const double T = p.control.period_s;
    const std::pair<const char*, const Axis*> axes[] = {{"x", &p.x}, {"z", &p.z}};
    for (const auto& [name, axis] : axes) {
      const Axis& a = *axis;
      const std::string pre = std::string("axes.") + name + ".";
      const std::string L = pre + "limits.", D = pre + "drivetrain.", A = pre + "admittance.";
      const Limits& l = a.limits;
      Rule(l.min_m < l.max_m, L + "max_m", "must be greater than min_m (" + FormatDouble(l.min_m) + ")", {L + "min_m"});
      if (l.min_m < l.max_m) {
        Rule(l.soft_margin_m < 0.5 * (l.max_m - l.min_m), L + "soft_margin_m",
             "must be less than half the travel, (max_m - min_m) / 2 = " + FormatDouble(0.5 * (l.max_m - l.min_m)),
             {L + "min_m", L + "max_m"});
      }
      Rule(l.max_speed_mps <= p.safety.max_actuator_speed_mps, L + "max_speed_mps",
           "exceeds safety.max_actuator_speed_mps (" + FormatDouble(p.safety.max_actuator_speed_mps) + ")",
           {"safety.max_actuator_speed_mps"});
      if (l.min_m < l.max_m) {
        // A safe stop from the axis's top speed must end within half the travel: v^2 / (2 a) < (max - min) / 2.
        const double braking_m = l.max_speed_mps * l.max_speed_mps / (2.0 * p.safety.stop_decel_mps2);
        Rule(braking_m < 0.5 * (l.max_m - l.min_m), "safety.stop_decel_mps2",
             "braking from axes." + std::string(name) + ".limits.max_speed_mps (" + FormatDouble(l.max_speed_mps) +
                 " m/s) takes " + FormatDouble(braking_m) + " m, more than half the " + name + " travel (" +
                 FormatDouble(0.5 * (l.max_m - l.min_m)) + " m)",
             {L + "max_speed_mps", L + "min_m", L + "max_m"});
      }
      const Drivetrain& d = a.drivetrain;
      Rule(d.motor_peak_torque_Nm >= d.motor_rated_torque_Nm, D + "motor_peak_torque_Nm",
           "must be >= motor_rated_torque_Nm (" + FormatDouble(d.motor_rated_torque_Nm) + ")",
           {D + "motor_rated_torque_Nm"});
      Rule(d.motor_max_speed_rpm >= d.motor_rated_speed_rpm, D + "motor_max_speed_rpm",
           "must be >= motor_rated_speed_rpm (" + FormatDouble(d.motor_rated_speed_rpm) + ")",
           {D + "motor_rated_speed_rpm"});
      const Admittance& ad = a.admittance;
      const bool scheduled = ad.transition_window_s > 0;
      if (scheduled) {
        Rule(ad.transition_mass_kg > 0, A + "transition_mass_kg",
             "must be > 0 when transition_window_s > 0 (phase-scheduled gains on)", {A + "transition_window_s"});
        Rule(ad.transition_damping_Ns_per_m > 0, A + "transition_damping_Ns_per_m",
             "must be > 0 when transition_window_s > 0 (phase-scheduled gains on)", {A + "transition_window_s"});
      }
      if (ad.discretisation == "forward_euler") {
        // v(k) = v(k-1) + T (f - c v(k-1)) / m has its pole at 1 - cT/m: stable iff cT/m < 2, rings iff cT/m > 1.
        ForwardEuler(A, "mass_kg", "damping_Ns_per_m", ad.mass_kg, ad.damping_Ns_per_m, T);
        if (scheduled && ad.transition_mass_kg > 0) {
          ForwardEuler(A, "transition_mass_kg", "transition_damping_Ns_per_m", ad.transition_mass_kg,
                       ad.transition_damping_Ns_per_m, T);
        }
      }
    }
    const Workspace& w = p.workspace;
    Rule(w.margin_m < 0.5 * std::min(w.x_range_m, w.z_range_m), "workspace.margin_m",
         "must be less than half the smaller workspace range", {"workspace.x_range_m", "workspace.z_range_m"});
    const Limits& lx = p.x.limits;
    const Limits& lz = p.z.limits;
    Rule(w.x_center_m >= lx.min_m + lx.soft_margin_m && w.x_center_m <= lx.max_m - lx.soft_margin_m,
         "workspace.x_center_m",
         "must lie within the x soft limits [" + FormatDouble(lx.min_m + lx.soft_margin_m) + ", " +
             FormatDouble(lx.max_m - lx.soft_margin_m) + "]",
         {"axes.x.limits"});
    Rule(w.ground_z_m >= lz.min_m + lz.soft_margin_m && w.ground_z_m <= lz.max_m - lz.soft_margin_m,
         "workspace.ground_z_m",
         "must lie within the z soft limits [" + FormatDouble(lz.min_m + lz.soft_margin_m) + ", " +
             FormatDouble(lz.max_m - lz.soft_margin_m) + "]",
         {"axes.z.limits"});
    const Walking& wk = p.walking;
    Rule(wk.speed_mps <= wk.max_speed_mps, "walking.speed_mps",
         "exceeds walking.max_speed_mps (" + FormatDouble(wk.max_speed_mps) + ")", {"walking.max_speed_mps"});
    Rule(wk.max_speed_mps <= p.safety.max_walking_speed_mps, "walking.max_speed_mps",
         "exceeds safety.max_walking_speed_mps (" + FormatDouble(p.safety.max_walking_speed_mps) + ")",
         {"safety.max_walking_speed_mps"});
    Rule(p.safety.max_walking_speed_mps <= p.safety.max_actuator_speed_mps, "safety.max_walking_speed_mps",
         "exceeds safety.max_actuator_speed_mps (" + FormatDouble(p.safety.max_actuator_speed_mps) + ")",
         {"safety.max_actuator_speed_mps"});
    const VirtualUser& u = p.user;
    Rule(u.leg_stiffness_N_per_m >= u.leg_stiffness_min_N_per_m && u.leg_stiffness_N_per_m <= u.leg_stiffness_max_N_per_m,
         "user.leg_stiffness_N_per_m",
         "must lie within [leg_stiffness_min_N_per_m, leg_stiffness_max_N_per_m] = [" +
             FormatDouble(u.leg_stiffness_min_N_per_m) + ", " + FormatDouble(u.leg_stiffness_max_N_per_m) + "]",
         {"user.leg_stiffness_min_N_per_m", "user.leg_stiffness_max_N_per_m"});
    Rule(u.leg_damping_Ns_per_m >= u.leg_damping_min_Ns_per_m && u.leg_damping_Ns_per_m <= u.leg_damping_max_Ns_per_m,
         "user.leg_damping_Ns_per_m",
         "must lie within [leg_damping_min_Ns_per_m, leg_damping_max_Ns_per_m] = [" +
             FormatDouble(u.leg_damping_min_Ns_per_m) + ", " + FormatDouble(u.leg_damping_max_Ns_per_m) + "]",
         {"user.leg_damping_min_Ns_per_m", "user.leg_damping_max_Ns_per_m"});
  }

  void ForwardEuler(const std::string& A, const char* mass_key, const char* damping_key, double m, double c, double T) {
    const double r = c * T / m;
    const std::string what = std::string("forward-Euler admittance: c T / m = ") + damping_key + " * control.period_s / " +
                             mass_key + " = " + FormatDouble(r);
    const std::initializer_list<std::string> deps = {A + mass_key, A + damping_key, "control.period_s"};
    Rule(r < 2.0, A + "discretisation", what + " must be < 2 (unstable otherwise); use zoh or lower the damping", deps);
    if (r >= 1.0 && r < 2.0) r_.notes.push_back(A + "discretisation: " + what + " >= 1: stable but rings (negative pole)");
  }

  LoadResult& r_;
  std::deque<Frame> frames_;  // a deque: references to outer frames stay valid while inner ones are pushed
  std::set<std::string> bad_;
  std::map<std::string, int> lines_;
  std::string absent_root_;
  std::vector<std::string> absent_defaults_;
};

// ---- writing and comparing --------------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(const std::vector<SourceNote>& sources) : sources_(sources), used_(sources.size(), false) {}

  template <class F>
  void Section(const char* key, Need, const char* comment, F body) {
    if (path_.empty()) out_ << "\n";
    if (comment) Line(std::string("# ") + comment);
    Line(std::string(key) + ":");
    path_.push_back(key);
    body();
    path_.pop_back();
  }
  void Num(const char* key, double& x, Bound, Need) { Value(key, FormatDouble(x)); }
  void Int(const char* key, int& x, Bound, Need) { Value(key, std::to_string(x)); }
  void Str(const char* key, std::string& s, Need, const std::vector<std::string>&, bool) { Value(key, Quote(s)); }
  void Bus(const char* key, std::string& s) {
    if (s.empty()) return;
    out_ << "\n# bus layout: read by control/can, kept verbatim by the profile loader\n" << key << ":\n";
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);) out_ << "  " << l << "\n";
  }

  std::string Finish() {
    for (size_t i = 0; i < sources_.size(); ++i) {
      if (!used_[i]) {
        throw InputError("rig profile: provenance note for '" + sources_[i].key +
                         "', which is not a profile key (or is noted twice)");
      }
    }
    return out_.str();
  }

 private:
  void Line(const std::string& s) { out_ << std::string(2 * path_.size(), ' ') << s << "\n"; }
  void Value(const char* key, const std::string& v) {
    Line(std::string(key) + ": " + v);
    std::string path;
    for (const std::string& p : path_) path = JoinPath(path, p);
    path = JoinPath(path, key);
    for (size_t i = 0; i < sources_.size(); ++i) {
      if (!used_[i] && sources_[i].key == path) {
        used_[i] = true;
        Line(std::string(key) + "_source: " + Quote(sources_[i].source));
        Line(std::string(key) + "_verified: " + (sources_[i].verified ? "true" : "false"));
        break;
      }
    }
  }

  const std::vector<SourceNote>& sources_;
  std::vector<bool> used_;
  std::vector<std::string> path_;
  std::ostringstream out_;
};

// Every field as (key path, exact text), in schema order.
class Flattener {
 public:
  std::vector<std::pair<std::string, std::string>> fields;
  template <class F>
  void Section(const char* key, Need, const char*, F body) {
    const std::string saved = path_;
    path_ = JoinPath(path_, key);
    body();
    path_ = saved;
  }
  void Num(const char* key, double& x, Bound, Need) { Add(key, FormatDouble(x)); }
  void Int(const char* key, int& x, Bound, Need) { Add(key, std::to_string(x)); }
  void Str(const char* key, std::string& s, Need, const std::vector<std::string>&, bool) { Add(key, Quote(s)); }
  void Bus(const char* key, std::string& s) { Add(key, Quote(s)); }

 private:
  void Add(const char* key, std::string v) { fields.emplace_back(JoinPath(path_, key), std::move(v)); }
  std::string path_;
};

std::vector<std::pair<std::string, std::string>> Flatten(RigProfile p) {
  Flattener f;
  VisitProfile(f, p);
  return f.fields;
}

}  // namespace

namespace {

// yaml-cpp recurses once per nesting level: a file nested deeper than this (flow brackets, e.g. 100,000 '[') is
// refused before parsing, with the line and column where it got too deep. A rig profile nests 4 levels.
constexpr int kMaxYamlNesting = 64;

// The first place where '[' / '{' nesting (outside quotes and comments) exceeds kMaxYamlNesting, as a problem.
bool FlowNestingTooDeep(const std::string& text, Problem& problem) {
  int depth = 0, line = 1, column = 0;
  char quote = 0;
  bool comment = false;
  for (const char ch : text) {
    ++column;
    if (ch == '\n') {
      ++line;
      column = 0;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '\'' || ch == '"') quote = ch;
    else if (ch == '#') comment = true;
    else if (ch == '[' || ch == '{') {
      if (++depth > kMaxYamlNesting) {
        problem = {"", "YAML nested deeper than " + std::to_string(kMaxYamlNesting) +
                           " levels (a rig profile nests 4): not a rig profile", line, column};
        return true;
      }
    } else if ((ch == ']' || ch == '}') && depth > 0) --depth;
  }
  return false;
}

}  // namespace

LoadResult LoadProfileFromString(const std::string& yaml_text, const std::string& name) {
  LoadResult r;
  r.path = name;
  Problem too_deep;
  if (FlowNestingTooDeep(yaml_text, too_deep)) {
    r.problems.push_back(too_deep);
    return r;
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    r.problems.push_back({"", "YAML syntax error: " + e.msg, e.mark.line + 1, e.mark.column + 1});
    return r;
  } catch (const YAML::Exception& e) {
    r.problems.push_back({"", std::string("YAML error: ") + e.what(), 0, 0});
    return r;
  }
  if (!root.IsMap()) {
    r.problems.push_back({"", "expected a rig profile (a map of sections), got " + Describe(root), 0, 0});
    return r;
  }
  RigProfile p;
  Loader(r).Run(root, p);
  p.sources = std::move(r.profile.sources);
  r.profile = std::move(p);
  // In file order; problems without a line (rules over defaults) last.
  std::stable_sort(r.problems.begin(), r.problems.end(), [](const Problem& a, const Problem& b) {
    return (a.line == 0 ? INT_MAX : a.line) < (b.line == 0 ? INT_MAX : b.line);
  });
  return r;
}

LoadResult LoadProfile(const std::string& path) {
  try {
    CheckInputFile(path, "a rig profile (.yaml)");
  } catch (const InputError& e) {
    LoadResult r;
    r.path = path;
    r.problems.push_back({"", e.what(), 0, 0});
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadResult r;
    r.path = path;
    r.problems.push_back({"", std::string("cannot open rig profile: ") + std::strerror(errno), 0, 0});
    return r;
  }
  std::ostringstream text;
  text << in.rdbuf();
  LoadResult r = LoadProfileFromString(text.str(), path);
  // A relative token file is beside the profile, wherever the command runs.
  std::string& token_file = r.profile.vr.token_file;
  if (!token_file.empty() && token_file.front() != '/') {
    const std::string::size_type slash = path.rfind('/');
    if (slash != std::string::npos) token_file = path.substr(0, slash + 1) + token_file;
  }
  return r;
}

RigProfile LoadProfileOrThrow(const std::string& path) {
  LoadResult r = LoadProfile(path);
  if (!r.ok()) {
    std::string msg = FormatProblems(r.problems, path);
    if (!msg.empty() && msg.back() == '\n') msg.pop_back();
    throw InputError("rig profile " + path + " has " + std::to_string(r.problems.size()) + " problem(s):\n" + msg);
  }
  return r.profile;
}

std::string ToYaml(const RigProfile& profile) {
  RigProfile p = profile;
  Writer w(profile.sources);
  VisitProfile(w, p);
  const std::string body = w.Finish();
  return "# ForceBot rig profile (control/profile/rig_profile.hpp): one file that describes a rig to the whole\n"
         "# toolchain. Every number carries its unit in its key. `<key>_source` / `<key>_verified` beside a value\n"
         "# say where it comes from and whether a primary source (datasheet, paper, measurement) confirms it.\n"
         "# Written by forcebot_profile ToYaml; `generated_by` says by what.\n" +
         body;
}

void WriteProfile(const RigProfile& profile, const std::string& path) {
  const std::string text = ToYaml(profile);
  WriteFileChecked(path, text);
}

std::vector<Problem> ValidateProfile(const RigProfile& profile) {
  std::string text;
  try {
    text = ToYaml(profile);
  } catch (const InputError& e) {
    return {{"sources", e.what(), 0, 0}};
  }
  std::vector<Problem> problems = LoadProfileFromString(text, "<profile>").problems;
  for (Problem& p : problems) p.line = p.column = 0;  // lines of generated text mean nothing to the caller
  return problems;
}

std::string FormatProblems(const std::vector<Problem>& problems, const std::string& path) {
  std::string out;
  for (const Problem& p : problems) {
    out += path;
    if (p.line > 0) out += ":" + std::to_string(p.line);
    if (p.line > 0 && p.column > 0 && p.key.empty()) out += ":" + std::to_string(p.column);
    out += ": ";
    if (!p.key.empty()) out += p.key + ": ";
    out += p.message + "\n";
  }
  return out;
}

std::vector<std::string> ProfileDifferences(const RigProfile& a, const RigProfile& b) {
  std::vector<std::string> diff;
  const auto fa = Flatten(a), fb = Flatten(b);
  for (size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].second != fb[i].second) diff.push_back(fa[i].first);
  }
  std::map<std::string, std::vector<std::pair<std::string, bool>>> sa, sb;
  for (const SourceNote& s : a.sources) sa[s.key].emplace_back(s.source, s.verified);
  for (const SourceNote& s : b.sources) sb[s.key].emplace_back(s.source, s.verified);
  std::set<std::string> keys;
  for (const auto& kv : sa) keys.insert(kv.first);
  for (const auto& kv : sb) keys.insert(kv.first);
  for (const std::string& k : keys) {
    if (sa[k] != sb[k]) diff.push_back("sources[" + k + "]");
  }
  return diff;
}

}  // namespace forcebot::profile
