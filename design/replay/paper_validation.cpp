// The paper's section-6 figures against the bed (paper_validation.hpp): the matrix, the two log figures the
// replay metrics lack (tracking delay, swing duration), the table.
#include "design/replay/paper_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "design/mocap/manifest.hpp"
#include "design/replay/paper_controller.hpp"
#include "design/replay/replay_job.hpp"
#include "design/replay/tracking_delay.hpp"

namespace forcebot::replay {

const PaperFigure kPaperFigures[] = {
    {"swing_force_p95_x_N", "mostly within 40 N", 40.0, 30.0, 50.0, "N"},
    {"swing_force_p95_z_N", "mostly within 40 N", 40.0, 30.0, 50.0, "N"},
    {"swing_force_peak_N", "transient peak 60 N", 60.0, 45.0, 75.0, "N"},
    {"swing_tracking_error_p95_mps", "mostly within 0.1 m/s", 0.1, 0.0, 0.12, "m/s"},
    {"tracking_delay_ms", "6-20 ms", 13.0, 5.0, 25.0, "ms"},
    {"swing_s", "about 0.87 s (0.33-1.2 s)", 0.87, 0.87 * 0.85, 0.87 * 1.15, "s"},
};
const std::size_t kNumPaperFigures = sizeof kPaperFigures / sizeof kPaperFigures[0];

double FigureValue(const PaperComparable& c, std::size_t i) {
  switch (i) {
    case 0: return c.swing_force_p95_N.x;
    case 1: return c.swing_force_p95_N.z;
    case 2: return std::max(c.swing_force_peak_N.x, c.swing_force_peak_N.z);
    case 3: return c.swing_tracking_error_p95_mps;
    case 4: return c.tracking_delay_ms;
    case 5: return c.swing_s;
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

namespace {

const runtime::RigLogFoot& Foot(const runtime::RigLogRow& row, int foot) { return foot == 0 ? row.r : row.l; }

// The swings [a, b) of a foot (rows with phase 0 between a stance and the next), whole ones only.
std::vector<std::pair<std::size_t, std::size_t>> Swings(const std::vector<runtime::RigLogRow>& rows, int foot) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t i = 1;
  while (i < rows.size()) {
    if (!(Foot(rows[i], foot).phase == 0 && Foot(rows[i - 1], foot).phase != 0)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < rows.size() && Foot(rows[j], foot).phase == 0) ++j;
    if (j < rows.size()) out.emplace_back(i, j);
    i = j;
  }
  return out;
}

double Median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

double TrackingDelayMs(const std::vector<runtime::RigLogRow>& rows, int foot, double period_s,
                       double transition_window_s, bool all_swings) {
  const auto swings = Swings(rows, foot);
  const std::size_t edge = static_cast<std::size_t>(std::lround(transition_window_s / period_s));
  SampleSegments segments;
  for (std::size_t s = all_swings ? 0 : 1; s < swings.size(); ++s)  // the first swing starts from standing
    if (swings[s].second > swings[s].first + 2 * edge)
      segments.emplace_back(swings[s].first + edge, swings[s].second - edge);
  std::vector<double> vx_cmd, vx, vz_cmd, vz;
  for (const runtime::RigLogRow& row : rows) {
    const runtime::RigLogFoot& f = Foot(row, foot);
    vx_cmd.push_back(f.vx_cmd_mps);
    vx.push_back(f.vx_mps);
    vz_cmd.push_back(f.vz_cmd_mps);
    vz.push_back(f.vz_mps);
  }
  const DelayEstimate d = EstimateDelay({{vx_cmd, vx}, {vz_cmd, vz}}, segments, period_s);
  return d.segments > 0 ? d.median_ms : -1.0;
}

double MedianSwingS(const std::vector<runtime::RigLogRow>& rows, int foot, double period_s, bool all_swings) {
  const auto swings = Swings(rows, foot);
  std::vector<double> d;
  for (std::size_t s = all_swings ? 0 : 1; s < swings.size(); ++s)
    d.push_back(static_cast<double>(swings[s].second - swings[s].first) * period_s);
  return Median(d);
}

PaperComparable NotMeasured() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {{nan, nan}, {nan, nan}, nan, nan, nan, false};
}

PaperComparable ComparableFromReplay(const ReplayResult& r) {
  PaperComparable c;
  c.swing_force_p95_N = r.metrics.swing_force_p95_N;
  c.swing_force_peak_N = r.metrics.swing_force_peak_N;
  c.swing_tracking_error_p95_mps = r.metrics.swing_tracking_error_p95_mps;
  const double period_s = r.profile.control.period_s;
  c.tracking_delay_ms = TrackingDelayMs(r.rows, 0, period_s, r.options.transition_window_s);
  c.swing_s = MedianSwingS(r.rows, 0, period_s);
  if (c.swing_s >= 0) return c;
  // No steady swing (a trial shorter than a cycle): every swing, the first included.
  c.steady = false;
  c.swing_force_p95_N = r.metrics.swing_force_p95_all_N;
  c.swing_force_peak_N = r.metrics.swing_force_peak_all_N;
  c.swing_tracking_error_p95_mps = std::numeric_limits<double>::quiet_NaN();  // measured over steady swings only
  c.tracking_delay_ms = TrackingDelayMs(r.rows, 0, period_s, r.options.transition_window_s, true);
  c.swing_s = MedianSwingS(r.rows, 0, period_s, true);
  if (c.swing_s < 0) return NotMeasured();
  return c;
}

std::vector<ValidationCase> DefaultValidationCases(const std::string& uneven_file) {
  return {{"flat", 0.4}, {"slope:10", 0.2}, {"uneven:" + uneven_file, 0.2}};
}

std::string WriteDefaultUnevenTerrain(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw InputError(path + ": cannot write the uneven terrain");
  f << "# forcebot validate: uneven ground, one step height in metres per line (ours, not the paper's)\n";
  for (int k = 0; k < 4; ++k)
    for (double h : {0.0, 0.05, 0.10, 0.05, 0.0, -0.05}) f << h << "\n";
  CloseChecked(f, path);
  return path;
}

namespace {

bool RunOk(const ReplayResult& r) { return r.metrics.safe_stops == 0 && r.metrics.limit_violations == 0; }

}  // namespace

ValidationResult RunValidation(const profile::RigProfile& profile, const ValidationOptions& o) {
  CheckBed(o.bed);
  ValidationResult out;
  out.options = o;
  const std::vector<mocap::ManifestEntry> trials = mocap::ReadManifest(o.manifest_path);
  if (trials.empty()) throw InputError(o.manifest_path + ": no trials");
  if (o.cases.empty()) throw InputError("validate: no cases");
  const profile::RigProfile paper = WithPaperController(profile);
  for (const mocap::ManifestEntry& e : trials) {
    ReplayOptions ro;
    ro.trial.markers_path = e.markers_path;
    ro.trial.grf_path = e.grf_path;
    ro.trial.manifest_path = o.manifest_path;
    const mocap::Trial trial = mocap::LoadTrial(ro.trial);
    const double trial_mps = trial.walking_speed_mps;
    std::size_t right_strikes = 0;
    for (const auto& ev : trial.events) right_strikes += ev.foot == 'R' && ev.kind == mocap::GaitEvent::Kind::kHeelStrike;
    for (const ValidationCase& c : o.cases) {
      if (!(c.speed_mps > 0)) throw InputError("validate: case " + c.terrain + ": speed must be > 0");
      ro.terrain = ParseTerrain(c.terrain);
      ro.speed_mode = "fixed";  // section 6.1: "a fixed walking velocity for repeatability"
      ro.speed_mps = c.speed_mps;
      ro.time_scale = trial_mps / c.speed_mps;  // stretch: the speed given; scaled: the same
      ro.bed = o.bed;
      ro.cycles = right_strikes >= 2 ? o.cycles : 1;  // a trial without a whole cycle walks once, as it is
      ro.seed = o.seed;
      ro.profile_path = o.profile_path;
      ValidationRow row;
      row.trial = e.name;
      row.c = c;
      row.cycles = ro.cycles;
      ro.controller = "paper";
      ro.controller_note = o.paper_note;
      const ReplayResult rp = RunReplay(paper, ro);
      ro.controller = "profile";
      ro.controller_note.clear();
      const ReplayResult rs = RunReplay(profile, ro);
      row.bed_summary = o.bed == "scaled" ? sim::GaitScalingSummary(rs.gait_scaling)
                                          : "stretch, time scale " + std::to_string(ro.time_scale);
      row.paper_config = ComparableFromReplay(rp);
      row.shipped = ComparableFromReplay(rs);
      row.paper_config_ok = RunOk(rp);
      row.shipped_ok = RunOk(rs);
      out.rows.push_back(row);
    }
  }
  return out;
}

namespace {

bool Within(double v, const PaperFigure& f) { return v >= f.lo && v <= f.hi; }

// "uneven:/a/b/steps.txt" -> "uneven:steps.txt" (the file sits beside the table).
std::string TerrainLabel(const std::string& terrain) {
  const auto colon = terrain.find(':'), slash = terrain.rfind('/');
  if (terrain.rfind("uneven:", 0) != 0 || slash == std::string::npos || slash < colon) return terrain;
  return "uneven:" + terrain.substr(slash + 1);
}

// The shipped figure against the paper configuration's on the same bed: "-71 %".
std::string Change(double shipped, double paper) {
  if (std::isnan(shipped) || std::isnan(paper) || !(paper > 0)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, " (%+.0f %%)", 100.0 * (shipped - paper) / paper);
  return buf;
}

nlohmann::json ComparableJson(const PaperComparable& c, bool judged) {
  nlohmann::json j;
  for (std::size_t i = 0; i < kNumPaperFigures; ++i) j[kPaperFigures[i].key] = FigureValue(c, i);
  j["steady_swings"] = c.steady;
  j["swing_force_peak_x_N"] = c.swing_force_peak_N.x;
  j["swing_force_peak_z_N"] = c.swing_force_peak_N.z;
  if (!judged) return j;
  nlohmann::json within;
  for (std::size_t i = 0; i < kNumPaperFigures; ++i) {
    const double v = FigureValue(c, i);
    within[kPaperFigures[i].key] = std::isnan(v) ? nlohmann::json() : nlohmann::json(Within(v, kPaperFigures[i]));
  }
  j["within_tolerance"] = within;
  return j;
}

std::string Fmt(double v, const char* unit) {
  if (std::isnan(v)) return "n/a (no steady swing)";
  char buf[64];
  if (std::string(unit) == "N") std::snprintf(buf, sizeof buf, "%.1f N", v);
  else if (std::string(unit) == "m/s") std::snprintf(buf, sizeof buf, "%.3f m/s", v);
  else if (std::string(unit) == "ms") std::snprintf(buf, sizeof buf, "%.0f ms", v);
  else std::snprintf(buf, sizeof buf, "%.2f s", v);
  return buf;
}

}  // namespace

nlohmann::json ValidationJson(const ValidationResult& r) {
  nlohmann::json figures = nlohmann::json::array();
  for (std::size_t i = 0; i < kNumPaperFigures; ++i) {
    const PaperFigure& f = kPaperFigures[i];
    figures.push_back({{"key", f.key}, {"paper", f.paper}, {"paper_value", f.paper_value}, {"tolerance_lo", f.lo},
                       {"tolerance_hi", f.hi}, {"unit", f.unit}});
  }
  nlohmann::json rows = nlohmann::json::array();
  for (const ValidationRow& row : r.rows) {
    rows.push_back({{"trial", row.trial},
                    {"terrain", TerrainLabel(row.c.terrain)},
                    {"speed_mps", row.c.speed_mps},
                    {"bed", row.bed_summary},
                    {"gait_cycles", row.cycles},
                    {"judged_against_paper", row.c.Judged()},
                    {"paper_config", ComparableJson(row.paper_config, row.c.Judged())},
                    {"shipped", ComparableJson(row.shipped, row.c.Judged())},
                    {"paper_config_run_ok", row.paper_config_ok},
                    {"shipped_run_ok", row.shipped_ok}});
  }
  return {{"format", "forcebot paper validation 1"},
          {"bed", r.options.bed},
          {"manifest", r.options.manifest_path},
          {"profile", r.options.profile_path},
          {"cycles", r.options.cycles},
          {"seed", r.options.seed},
          {"paper_figures", figures},
          {"tolerances_source", "design/replay/paper_validation.hpp"},
          {"runs", rows}};
}

std::string ValidationMarkdown(const ValidationResult& r) {
  std::ostringstream md;
  md << "# The bed against the paper's experiment (section 6)\n\n"
     << "Bed: " << r.options.bed << "; profile " << r.options.profile_path << "; " << r.options.cycles
     << " gait cycles per run, fixed walking speed. Tolerances and why: design/replay/paper_validation.hpp. "
     << "A paper-configuration figure outside its tolerance is marked **out**; beside each shipped figure, its change "
     << "against the paper configuration on the same bed.\n\n";
  for (const ValidationRow& row : r.rows) {
    char head[160];
    std::snprintf(head, sizeof head, "## %s, %s, %.1f m/s\n\n", row.trial.c_str(), TerrainLabel(row.c.terrain).c_str(),
                  row.c.speed_mps);
    md << head << "Walker: " << row.bed_summary << "; "
       << (row.cycles > 1 ? std::to_string(row.cycles) + " gait cycles" : std::string("the trial once (no whole cycle)"))
       << "."
       << (row.paper_config_ok ? "" : " The paper's configuration's run hit a safe stop or a limit.")
       << (row.shipped_ok ? "" : " The shipped configuration's run hit a safe stop or a limit.")
       << (row.paper_config.steady ? "" : " No steady swing in the trial: every swing counts, the first included.")
       << "\n\n"
       << "| figure | paper | tolerance | paper config on bed | shipped on bed |\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < kNumPaperFigures; ++i) {
      const PaperFigure& f = kPaperFigures[i];
      const double p = FigureValue(row.paper_config, i), s = FigureValue(row.shipped, i);
      const bool judged = row.c.Judged();
      const auto mark = [&](double v) { return judged && !std::isnan(v) && !Within(v, f) ? " **out**" : ""; };
      md << "| " << f.key << " | " << (judged ? f.paper : "not reported") << " | "
         << (judged ? Fmt(f.lo, f.unit) + " .. " + Fmt(f.hi, f.unit) : std::string("-")) << " | " << Fmt(p, f.unit)
         << mark(p) << " | " << Fmt(s, f.unit) << (i < 4 ? Change(s, p) : "") << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace forcebot::replay
