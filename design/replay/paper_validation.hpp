// The bed against the paper's experiment (section 6, "Performance Evaluation"; `forcebot validate`): the paper's
// configuration (paper_controller.hpp) and the profile's own controller, each replayed on every trial of a manifest
// at the paper's fixed walking speeds (0.4 m/s flat; 0.2 m/s on the slope and the uneven ground, "since users tend
// to walk slower"), with the figures the paper reports measured the way it measured them, beside its numbers.
//
// The paper's figures (one pilot subject, right foot, read from its text and figures):
//   swing force         "mostly stay within 40 N during the swing phase despite a transient peak of 60 N"
//   tracking error      "mostly stays well within 100 mm/s" (outside the stance/swing transitions)
//   tracking delay      "ranges from 6 ms to 20 ms depending on the given target velocity"
//   swing duration      the velocity figure's transitions at 0.33 s and 1.2 s: 0.87 s at 0.4 m/s
// Tolerances (kPaperFigures), stated once: "mostly within 40 N" is read as the steady-swing p95 per axis within
// [30, 50] N (a 95th percentile within +-25 % of a figure read off a plot of one subject); the peak (the larger of
// the axes' steady-swing maxima) within [45, 75] N (+-25 % of the transient 60 N); the swing tracking error p95
// at most 0.12 m/s (the paper's 0.1 m/s bound plus 20 % for reading "mostly" off a plot); the median tracking
// delay within [5, 25] ms (the paper's 6-20 ms range widened by about one 1 kHz cycle below and 5 ms above, as
// it also includes up to 6 ms of EtherCAT and processing this bed models only in part); the median swing within
// +-15 % of 0.87 s (stride-to-stride swing time varies by a few per cent within a person and by more between
// people; the paper shows one stride).
//
// The figures measured here (per run, from the log and the simulation's truth; ReplayMetrics for the first three):
//   swing_force_p95_N / swing_force_peak_N   steady swings, both feet, per axis
//   swing_tracking_error_p95_mps              |v_cmd - v| in swing outside the transition windows
//   tracking_delay_ms                        per steady swing of the right foot, outside the transition windows,
//                                            the cross-correlation lag of v behind v_cmd, both axes together
//                                            (replay::EstimateDelay, tracking_delay.hpp); the median over the swings
//   swing_s                                  the median steady swing of the right foot as the controller saw it
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_log.hpp"
#include "design/replay/replay_metrics.hpp"

namespace forcebot::replay {

struct ReplayResult;

// The figures compared with the paper's, of one run.
struct PaperComparable {
  XZ swing_force_p95_N, swing_force_peak_N;
  double swing_tracking_error_p95_mps = 0;
  double tracking_delay_ms = 0;
  double swing_s = 0;
  bool steady = true;  // false: the trial has no steady swing, the figures include the first (a standing start)
};

// One judged figure: the paper's statement, its value (or range), the tolerance band and why.
struct PaperFigure {
  const char* key;          // "swing_force_p95_x_N", ...
  const char* paper;        // "mostly within 40 N"
  double paper_value;       // the number the paper gives (the middle of a range)
  double lo, hi;            // the band a bed figure must land in
  const char* unit;
};
extern const PaperFigure kPaperFigures[];
extern const std::size_t kNumPaperFigures;

// The figure of a run that kPaperFigures[i] judges.
double FigureValue(const PaperComparable& c, std::size_t i);

// Tracking delay and steady swing duration of one foot from the log (period_s per row), outside
// +-transition_window_s of its phase changes, skipping its first swing (a standing start) unless all_swings. -1
// when the foot has no such swing.
double TrackingDelayMs(const std::vector<runtime::RigLogRow>& rows, int foot, double period_s,
                       double transition_window_s, bool all_swings = false);
double MedianSwingS(const std::vector<runtime::RigLogRow>& rows, int foot, double period_s, bool all_swings = false);

// The run's figures over the steady swings; when the right foot has none (a trial shorter than a cycle), over all
// swings (steady = false: the *_all forces); all NaN (not measured) when it has no whole swing at all.
PaperComparable ComparableFromReplay(const ReplayResult& r);
PaperComparable NotMeasured();

struct ValidationCase {
  std::string terrain;      // --terrain syntax ("flat", "slope:10", "uneven:FILE")
  double speed_mps = 0;
  // The paper reports its figures for flat ground at 0.4 m/s only (its slope and uneven runs show the force
  // directions); only such a case is judged against kPaperFigures.
  bool Judged() const { return terrain == "flat" && std::abs(speed_mps - 0.4) < 1e-9; }
};

struct ValidationOptions {
  std::string manifest_path;              // data/mocap/trials.yaml
  std::string profile_path;               // the shipped profile (its own controller)
  std::string bed = "scaled";
  int cycles = 3;
  std::uint64_t seed = 1;
  std::vector<ValidationCase> cases;      // empty: DefaultValidationCases(uneven_file)
  std::string paper_note;                 // why the paper's gains ran although unstable for part of the user box
};

// 0.4 m/s flat, 0.2 m/s on a 10 degree slope, 0.2 m/s on uneven ground (the step heights of uneven_file).
std::vector<ValidationCase> DefaultValidationCases(const std::string& uneven_file);
// The uneven ground the default cases walk: steps of 0, +5, +10, +5, 0, -5 cm, repeated (ours: the paper does not
// give its heights). Writes it to path; returns path.
std::string WriteDefaultUnevenTerrain(const std::string& path);

struct ValidationRow {
  std::string trial;         // manifest name
  ValidationCase c;
  std::string bed_summary;   // the walker (gait-scaled summary, or the stretch's time scale)
  PaperComparable paper_config, shipped;
  bool paper_config_ok = false, shipped_ok = false;  // no safe stop, no limit violation
  int cycles = 0;            // gait cycles walked (1: the trial as it is, when it has no whole right cycle)
};

struct ValidationResult {
  ValidationOptions options;
  std::vector<ValidationRow> rows;
};

// Runs the matrix: every manifest trial x case x {the paper's configuration, the profile's}. Throws
// forcebot::InputError for bad input (manifest, profile, trial, case).
ValidationResult RunValidation(const profile::RigProfile& profile, const ValidationOptions& options);

nlohmann::json ValidationJson(const ValidationResult& result);
std::string ValidationMarkdown(const ValidationResult& result);

}  // namespace forcebot::replay
