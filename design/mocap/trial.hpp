// A walking trial as the rest of the toolchain sees it: each foot's platform reference point
// (midpoint of a heel and a toe marker) in the treadmill frame, resampled to a uniform rate,
// with the ground reaction force under that foot and the gait phases.
//
// Frames: lab (OpenSim: +Y up) -> walking frame (x forward along the segment's heading, y up, z the
// walker's right; the lab frame itself when the walk is along +X) -> rig (x = walking x, z = up).
// The treadmill frame moves forward at the walking speed: x_tm = x_lab - v * (t - t0) for an
// overground trial; for a treadmill trial the lab frame already is the treadmill frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "design/mocap/gaps.hpp"
#include "design/mocap/walk_path.hpp"

namespace forcebot::mocap {

// One marker in the rig plane, same time base and frame as its FootTrack.
struct PointTrack {
  std::vector<double> x_m, z_m;          // treadmill frame
  std::vector<double> vx_mps, vz_mps;    // treadmill frame
  std::vector<double> ax_mps2, az_mps2;
};

// One foot, uniform time base t_s (the trial's own clock), rig axes.
struct FootTrack {
  std::vector<double> t_s;
  std::vector<double> x_m, z_m;          // treadmill frame
  std::vector<double> vx_mps, vz_mps;    // treadmill frame
  std::vector<double> ax_mps2, az_mps2;
  // Ground reaction force on the foot (ground pushes foot; +z up), subject's own mass, N.
  // The user's load on the platform is the opposite: load = -grf.
  std::vector<double> grf_x_N, grf_z_N;
  std::vector<std::uint8_t> grf_valid;   // 1 where a plate covers the foot at this sample
  std::vector<std::uint8_t> stance;      // 1 in stance (GRF with hysteresis, or kinematics without plate)
  std::size_t size() const { return t_s.size(); }

  // Added by the ingest (design/mocap): the two markers whose midpoint is the reference point above.
  PointTrack heel, toe;
};

struct GaitEvent {
  enum class Kind { kHeelStrike, kToeOff };
  double t_s = 0;
  char foot = 'R';                       // 'R' or 'L'
  Kind kind = Kind::kHeelStrike;
  std::string source;                    // "grf" or "kinematics"
};

struct TrialOptions {
  std::string markers_path;              // .trc
  std::string grf_path;                  // .mot / .sto; empty: none (kinematic events, no GRF)
  std::optional<double> subject_mass_kg; // else the data/mocap manifest, else estimated from GRF (said so)
  std::optional<double> speed_mps;       // else from pelvis (overground) or stance foot (treadmill)
  std::optional<bool> treadmill;         // else decided from the pelvis drift
  std::string right_heel, right_toe, left_heel, left_toe;  // empty: recognised marker sets
  double sample_rate_hz = 1000.0;
  double cutoff_hz = 6.0;                // zero-lag 4th-order Butterworth on marker positions
  double grf_on_N = 20.0;                // stance starts above this vertical GRF ...
  double grf_off_N = 10.0;               // ... and ends below this (hysteresis)

  // Added by the ingest (design/mocap):
  double grf_cutoff_hz = 30.0;           // zero-lag 4th-order Butterworth on the GRF at its native rate
  double min_phase_s = 0.10;             // debounce: shorter stances / swings are removed
  std::vector<std::string> pelvis_markers;  // empty: manifest, else recognised names
  std::string manifest_path;             // empty: trials.yaml beside the markers file or one folder up
  bool use_manifest = true;              // false: ignore any manifest (decide everything from the data)
  // Kinematic contact (used where no plate covers the foot): a heel or toe marker below its floor
  // level (5th percentile of its height) + kin_height_m and slower than kin_speed_mps (world frame).
  double kin_height_m = 0.035;
  double kin_speed_mps = 0.8;

  // For labs' own data (other marker names, gaps, turns) and for implausible input:
  double max_gap_s = 0.1;                // gaps in used markers up to this are filled by a cubic spline
  WalkPathParams walk;                   // walking direction and straight steady segments
  int segment = -1;                      // the straight steady segment analysed: 0, 1, ... in time order
                                         // (StraightSegments below); -1: the longest
  bool force = false;                    // run despite a failed plausibility check (the outputs say so)
};

// Which foot a GRF channel of the force file was given to, and why.
struct GrfChannelUse {
  std::string prefix;                    // column label prefix, e.g. "ground_force_r_"
  char foot = 'R';
  std::string rule;                      // "name: side token", "name: OpenSim numbering" or "COP"
  double cop_to_right_m = -1, cop_to_left_m = -1;  // mean COP-to-foot distance over loaded rows (-1: n/a)
};

struct Trial {
  std::string markers_file, grf_file;
  double subject_mass_kg = 0;
  std::string mass_source;               // "cli", "manifest", "grf-estimate"
  double walking_speed_mps = 0;
  std::string speed_source;              // "cli", "pelvis", "stance-foot"
  bool treadmill = false;
  double sample_rate_hz = 1000.0;
  double t0_s = 0, duration_s = 0;
  std::string filter;                    // what was done to the markers, in words
  std::string right_heel, right_toe, left_heel, left_toe;  // markers used
  FootTrack right, left;
  std::vector<GaitEvent> events;         // sorted by time
  std::vector<std::string> notes;        // decisions the ingest made, in words

  // Added by the ingest (design/mocap):
  std::string treadmill_source;          // "cli", "manifest", "auto"
  double pelvis_speed_mps = 0;           // lab frame, slope of a line fit to the mean pelvis-marker x (0: n/a)
  double stance_foot_speed_mps = 0;      // median backward lab-frame speed of the stance foot's reference point
  double marker_rate_hz = 0, grf_rate_hz = 0;  // native rates (0: no GRF)
  double cutoff_hz = 0, grf_cutoff_hz = 0;
  std::string manifest_file;             // the manifest consulted ("" if none)
  std::vector<std::string> pelvis_markers;
  std::vector<GrfChannelUse> grf_channels;
  // Subject mass from the GRF (mean total vertical GRF / g over whole gait cycles where every stance
  // foot has a plate); 0 if no such window. Computed whether or not it is the mass used.
  double grf_mass_estimate_kg = 0;
  double grf_mass_window_begin_s = 0, grf_mass_window_end_s = 0;
  std::string grf_mass_window;           // "whole gait cycles", "whole steps", "covered span" or ""
  // The kinematic detector's events over the whole trial, plates or not (to check it against the GRF).
  std::vector<GaitEvent> kinematic_events;

  // For labs' own data (other marker names, gaps, turns) and for implausible input:
  std::string right_heel_source, right_toe_source, left_heel_source, left_toe_source, pelvis_source;
  std::vector<MarkerGap> filled_gaps, long_gaps;   // in used markers
  std::vector<WalkStretch> stretches;              // the whole record, in time order
  int used_stretch = -1;                           // index of the stretch analysed (-1: none)
  double heading_deg = 0;                          // lab frame, 0 = +X, 90 = +Z (after snapping)
  bool heading_snapped = false;                    // snapped to a lab axis (WalkPathParams::snap_deg)
  std::string heading_source;                      // "pelvis path", "foot axes" (treadmill)
  double record_begin_s = 0, record_end_s = 0;     // the whole file's marker span
  std::vector<std::string> forced;                 // failed checks that --force overrode, in words
};

// The indices into trial.stretches of its straight steady walking segments, in time order (what
// TrialOptions::segment counts).
std::vector<int> StraightSegments(const Trial& trial);

constexpr double kGravity_mps2 = 9.81;  // as SOURCE.md's body-weight figures use

// Reads, checks, fills short gaps, finds the walking direction and the longest (or options.segment's)
// straight steady segment, turns the lab frame to it, filters and resamples a trial. Throws forcebot::InputError
// naming file/line/column (bad or implausible input; exit 2).
Trial LoadTrial(const TrialOptions& options);

}  // namespace forcebot::mocap
