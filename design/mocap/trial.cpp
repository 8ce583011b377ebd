// Walking-trial ingest: TRC markers + MOT/STO GRF -> per-foot reference-point tracks in the treadmill
// frame at a uniform rate (default 1 kHz), GRF per foot, stance and gait events (see trial.hpp).
// Offline; every decision it makes is written to Trial.notes. LoadTrial at the bottom is the pipeline:
// read -> manifest -> markers -> gaps -> walking segment and direction -> filter -> plausibility ->
// GRF -> treadmill or overground -> speed and kinematic stance -> treadmill frame -> feet -> checks -> mass.
#include "design/mocap/trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <tuple>
#include <type_traits>

#include "control/common/input_error.hpp"
#include "design/mocap/filter.hpp"
#include "design/mocap/gaps.hpp"
#include "design/mocap/gait_events.hpp"
#include "design/mocap/grf.hpp"
#include "design/mocap/manifest.hpp"
#include "design/mocap/marker_set.hpp"
#include "design/mocap/mot.hpp"
#include "design/mocap/resample.hpp"
#include "design/mocap/text.hpp"
#include "design/mocap/trc.hpp"
#include "design/mocap/walk_path.hpp"

namespace forcebot::mocap {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string F(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v + 0.0);
  const std::string s = b;
  return s.find_first_not_of("-0.") == std::string::npos && s[0] == '-' ? s.substr(1) : s;  // no "-0"
}

double Median(std::vector<double> v) { return Percentile(std::move(v), 50.0); }

// A record sampled at a uniform rate whose time column may be rounded (subject01's 60 Hz frames are
// labelled 0.017, 0.033, 0.050 ...): returns t_k = t_0 + k (t_N - t_0) / N, after checking every file
// time is within 25 % of a step of it (else the record is not uniform and the filter cannot run on it).
// Using the rounded labels instead would put +-0.5 ms of time noise into the spline, i.e. several
// m/s^2 of spurious acceleration at 4 m/s.
std::vector<double> UniformTimes(const std::vector<double>& t, const std::string& what, const std::vector<int>& lines,
                                 const std::string& path, double& max_dev_s) {
  const std::size_t n = t.size();
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  std::vector<double> u(n);
  max_dev_s = 0;
  for (std::size_t k = 0; k < n; ++k) {
    u[k] = t.front() + static_cast<double>(k) * dt;
    const double dev = std::fabs(t[k] - u[k]);
    if (dev > 0.25 * dt)
      throw InputError(path + ":" + std::to_string(lines[k]) + ": " + what + " sampling is not uniform (time " +
                       F(t[k], 5) + " s, " + F(dev * 1e3, 2) + " ms off the uniform " + F(1.0 / dt, 3) +
                       " Hz grid through the first and last rows); the low-pass filter needs a uniform record");
    max_dev_s = std::max(max_dev_s, dev);
  }
  return u;
}

// Least-squares slope of y(t).
double Slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  const double tm = std::accumulate(t.begin(), t.end(), 0.0) / n;
  const double ym = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double num = 0, den = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    num += (t[k] - tm) * (y[k] - ym);
    den += (t[k] - tm) * (t[k] - tm);
  }
  return num / den;
}

// One marker, rig plane (x = lab X, z = lab Y), filtered and resampled; lab frame.
PointTrack MarkerToRig(const TrcData& trc, const std::vector<double>& t, const std::string& name,
                       const Butterworth4& bw, const std::vector<double>& grid) {
  const TrcMarker& m = trc.Marker(name);
  const SplineSamples sx = CubicSplineResample(t, FiltFilt(bw, m.x_m), grid);
  const SplineSamples sz = CubicSplineResample(t, FiltFilt(bw, m.y_m), grid);
  PointTrack p;
  p.x_m = sx.value;
  p.vx_mps = sx.d1;
  p.ax_mps2 = sx.d2;
  p.z_m = sz.value;
  p.vz_mps = sz.d1;
  p.az_mps2 = sz.d2;
  return p;
}

PointTrack Midpoint(const PointTrack& a, const PointTrack& b) {
  PointTrack m;
  auto mid = [](const std::vector<double>& u, const std::vector<double>& v) {
    std::vector<double> r(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) r[k] = 0.5 * (u[k] + v[k]);
    return r;
  };
  m.x_m = mid(a.x_m, b.x_m);
  m.z_m = mid(a.z_m, b.z_m);
  m.vx_mps = mid(a.vx_mps, b.vx_mps);
  m.vz_mps = mid(a.vz_mps, b.vz_mps);
  m.ax_mps2 = mid(a.ax_mps2, b.ax_mps2);
  m.az_mps2 = mid(a.az_mps2, b.az_mps2);
  return m;
}

// Lab -> treadmill frame: x_tm = x_lab - u (t - t0), vx_tm = vx_lab - u (u = 0 for a treadmill trial).
void ToTreadmill(PointTrack& p, const std::vector<double>& grid, double t0, double u) {
  for (std::size_t k = 0; k < grid.size(); ++k) {
    p.x_m[k] -= u * (grid[k] - t0);
    p.vx_mps[k] -= u;
  }
}

std::vector<PhaseInterval> ClipIntervals(std::vector<PhaseInterval> in, double t0, double t1) {
  std::vector<PhaseInterval> out;
  for (PhaseInterval p : in) {
    if (p.end_s <= t0 || p.begin_s >= t1) continue;
    if (p.begin_s <= t0) {
      p.begin_s = t0;
      p.begins_at_start = true;
    }
    if (p.end_s >= t1) {
      p.end_s = t1;
      p.ends_at_end = true;
    }
    out.push_back(p);
  }
  return out;
}

double Overlap(const PhaseInterval& a, const PhaseInterval& b) {
  return std::max(0.0, std::min(a.end_s, b.end_s) - std::max(a.begin_s, b.begin_s));
}

struct Phase {
  PhaseInterval iv;
  bool from_grf = true;
};

struct FootGrf {
  bool has_channel = false;
  std::vector<double> fx_raw, fy_raw;          // native rate, sum of the foot's channels
  std::vector<PhaseInterval> grf_stance;       // from the raw GRF, clipped to the marker span
};


// What the pipeline's steps share, in the order they fill it.
struct Ingest {
  explicit Ingest(const TrialOptions& opts) : o(opts), debounce{opts.min_phase_s, opts.min_phase_s} {}
  const TrialOptions& o;
  Debounce debounce;
  Trial tr;
  TrcData trc;
  std::optional<ManifestEntry> entry;
  MarkerChoice mc;
  bool cropped = false;                 // the analysis covers less than the whole record
  double cos_h = 1, sin_h = 0;          // lab -> walking frame
  std::vector<double> trc_t, grid;      // uniform marker times; the output time base
  double t0 = 0, t1 = 0;
  PointTrack heel_r, toe_r, heel_l, toe_l, ref_r, ref_l;  // lab frame until ToTreadmillFrame
  FootGrf grf_r, grf_l;
  std::vector<double> grf_t;
  double low_speed = 0;                 // backward lab speed of the lower foot
  bool have_grf_stance = false;
  std::vector<PhaseInterval> kin_r, kin_l;
};

// A failed plausibility check: exit 2, unless --force, then a warning the outputs carry.
void Implausible(Ingest& in, const std::string& what) {
  if (!in.o.force) throw InputError(what + " (--force runs anyway, and the outputs say so)");
  in.tr.forced.push_back(what);
  in.tr.notes.push_back("WARNING (--force): " + what);
}

void CheckOptions(const TrialOptions& o) {
  if (!(o.sample_rate_hz > 0)) throw InputError("sample rate " + F(o.sample_rate_hz) + " Hz must be positive");
  if (!(o.grf_off_N >= 0 && o.grf_on_N >= o.grf_off_N))
    throw InputError("GRF thresholds: need 0 <= off (" + F(o.grf_off_N, 1) + " N) <= on (" + F(o.grf_on_N, 1) + " N)");
  if (o.speed_mps && !(*o.speed_mps > 0)) throw InputError("walking speed " + F(*o.speed_mps) + " m/s must be positive");
  // Adults and children on a rig like this weigh 20-300 kg; outside that the number is in another
  // unit (72600: grams) or junk.
  if (o.subject_mass_kg && !(*o.subject_mass_kg >= 20 && *o.subject_mass_kg <= 300))
    throw InputError("subject mass " + F(*o.subject_mass_kg, 1) + " kg is outside 20-300 kg (grams or pounds?)");
  if (!(o.max_gap_s >= 0 && o.max_gap_s <= 1.0))
    throw InputError("--max-gap " + F(o.max_gap_s) + " s must be within 0-1 s (a longer gap cannot be bridged "
                     "by a spline through a step)");
}

void ResolveManifest(Ingest& in) {
  const TrialOptions& o = in.o;
  Trial& tr = in.tr;
  if (!o.manifest_path.empty()) {
    tr.manifest_file = o.manifest_path;
    in.entry = FindManifestEntry(o.manifest_path, o.markers_path);
  } else if (o.use_manifest) {
    tr.manifest_file = FindManifestFor(o.markers_path);
    if (!tr.manifest_file.empty()) in.entry = FindManifestEntry(tr.manifest_file, o.markers_path);
  }
  if (in.entry) tr.notes.push_back("manifest " + tr.manifest_file + ": entry '" + in.entry->name + "'");
  else if (!tr.manifest_file.empty()) tr.notes.push_back("manifest " + tr.manifest_file + " has no entry for this trial");
}

bool TreadmillKnown(const Ingest& in) {
  return in.o.treadmill.has_value() || (in.entry && in.entry->treadmill.has_value());
}

// Marker names: flags, then the manifest, then recognition from the names; virtual toe markers built.
void ChooseTrialMarkers(Ingest& in) {
  const TrialOptions& o = in.o;
  std::vector<MarkerRequest> req;
  req.push_back({o.right_heel, o.right_toe, o.left_heel, o.left_toe, o.pelvis_markers, "options"});
  if (in.entry)
    req.push_back({in.entry->right_heel, in.entry->right_toe, in.entry->left_heel, in.entry->left_toe,
                   in.entry->pelvis_markers, "manifest"});
  const bool need_pelvis = !(o.speed_mps && TreadmillKnown(in));
  in.mc = ChooseMarkers(in.trc.MarkerNames(), req, need_pelvis, o.markers_path);
  const MarkerChoice& mc = in.mc;
  Trial& tr = in.tr;
  for (const std::string& n : mc.notes) tr.notes.push_back(n);
  tr.right_heel = mc.right_heel;
  tr.right_toe = mc.right_toe;
  tr.left_heel = mc.left_heel;
  tr.left_toe = mc.left_toe;
  tr.right_heel_source = mc.right_heel_source;
  tr.right_toe_source = mc.right_toe_source;
  tr.left_heel_source = mc.left_heel_source;
  tr.left_toe_source = mc.left_toe_source;
  tr.pelvis_markers = mc.pelvis;
  tr.pelvis_source = mc.pelvis_source;
  for (const VirtualMarker& v : mc.virtual_markers) {
    const TrcMarker& a = in.trc.Marker(v.a);
    const TrcMarker& b = in.trc.Marker(v.b);
    TrcMarker m;
    m.name = v.name;
    for (std::size_t k = 0; k < in.trc.frames(); ++k) {
      m.x_m.push_back(0.5 * (a.x_m[k] + b.x_m[k]));
      m.y_m.push_back(0.5 * (a.y_m[k] + b.y_m[k]));
      m.z_m.push_back(0.5 * (a.z_m[k] + b.z_m[k]));
    }
    in.trc.markers.push_back(std::move(m));
  }
}

std::vector<std::string> UsedMarkers(const MarkerChoice& mc) {
  std::vector<std::string> used = {mc.right_heel, mc.right_toe, mc.left_heel, mc.left_toe};
  used.insert(used.end(), mc.pelvis.begin(), mc.pelvis.end());
  return used;
}

// Keeps frames [first, last] of the record.
void CropFrames(TrcData& trc, std::size_t first, std::size_t last) {
  const auto a = static_cast<long>(first), b = static_cast<long>(last) + 1;
  auto crop = [&](auto& v) { v = std::vector<typename std::decay_t<decltype(v)>::value_type>(v.begin() + a, v.begin() + b); };
  crop(trc.t_s);
  crop(trc.frame_number);
  crop(trc.line_of_frame);
  for (TrcMarker& m : trc.markers) {
    crop(m.x_m);
    crop(m.y_m);
    crop(m.z_m);
  }
}

// Short gaps in used markers filled; the stretch with a long gap left out.
void FillUsedGaps(Ingest& in) {
  Trial& tr = in.tr;
  const GapReport g = FillGaps(in.trc, UsedMarkers(in.mc), in.o.max_gap_s);
  tr.filled_gaps = g.filled;
  tr.long_gaps = g.long_gaps;
  for (const MarkerGap& f : g.filled)
    tr.notes.push_back("gap in " + f.marker + " at " + F(f.begin_s) + " s, " + std::to_string(f.frames) +
                       " frame(s) (" + F(f.length_s) + " s): filled with a cubic spline");
  std::vector<std::string> gappy;
  const std::vector<std::string> used = UsedMarkers(in.mc);
  for (const TrcMarker& m : in.trc.markers)
    if (std::find(used.begin(), used.end(), m.name) == used.end())
      if (const std::size_t n = in.trc.GapCount(m.name)) gappy.push_back(m.name + " (" + std::to_string(n) + ")");
  if (!gappy.empty()) tr.notes.push_back("gaps (frames) in unused markers, ignored: " + text::JoinNames(gappy));
  if (g.long_gaps.empty()) return;
  std::string list;
  for (const MarkerGap& l : g.long_gaps)
    list += (list.empty() ? "" : "; ") + l.marker + " at " + F(l.begin_s) + " s for " + F(l.length_s) + " s";
  if (g.last < g.first || g.last - g.first + 1 < 4)
    throw InputError(in.o.markers_path + ": the used markers have gaps longer than " + F(in.o.max_gap_s) +
                     " s (--max-gap) everywhere: " + list + "; no whole gait cycle remains");
  tr.notes.push_back("gaps longer than " + F(in.o.max_gap_s) + " s (--max-gap) in used markers: " + list +
                     "; only " + F(in.trc.t_s[g.first]) + "-" + F(in.trc.t_s[g.last]) + " s (the longest stretch "
                     "without one) is analysed");
  CropFrames(in.trc, g.first, g.last);
  in.cropped = true;
}

// The body point whose path gives the heading: the mean of the pelvis markers, else of the foot markers.
void BodyPath(const Ingest& in, std::vector<double>& x, std::vector<double>& z) {
  std::vector<std::string> names = in.mc.pelvis;
  if (names.empty()) names = {in.mc.right_heel, in.mc.right_toe, in.mc.left_heel, in.mc.left_toe};
  x.assign(in.trc.frames(), 0.0);
  z.assign(in.trc.frames(), 0.0);
  for (const std::string& n : names) {
    const TrcMarker& m = in.trc.Marker(n);
    for (std::size_t k = 0; k < in.trc.frames(); ++k) {
      x[k] += m.x_m[k] / static_cast<double>(names.size());
      z[k] += m.z_m[k] / static_cast<double>(names.size());
    }
  }
}

// Treadmill heading: the mean heel-to-toe direction of both feet (the feet point the way the belt
// carries them backward from; out-toeing of the two feet cancels in the mean).
double FootAxisHeading(const Ingest& in) {
  double ux = 0, uz = 0;
  for (const auto& [h, t] : {std::pair{in.mc.right_heel, in.mc.right_toe}, std::pair{in.mc.left_heel, in.mc.left_toe}}) {
    const TrcMarker& a = in.trc.Marker(h);
    const TrcMarker& b = in.trc.Marker(t);
    for (std::size_t k = 0; k < in.trc.frames(); ++k) {
      const double dx = b.x_m[k] - a.x_m[k], dz = b.z_m[k] - a.z_m[k], n = std::hypot(dx, dz);
      if (n > 0) {
        ux += dx / n;
        uz += dz / n;
      }
    }
  }
  return std::atan2(uz, ux);
}

std::string StretchText(const WalkStretch& s) {
  return F(s.begin_s, 2) + "-" + F(s.end_s, 2) + " s " + s.kind + " (heading " + F(s.heading_deg, 0) + " deg, " +
         F(s.speed_mps, 2) + " m/s)";
}

// Overground: the longest straight steady stretch of the body path is analysed, the rest listed.
// Treadmill (the body stays in place): the whole record, heading from the foot axes.
void FindWalkingSegment(Ingest& in) {
  Trial& tr = in.tr;
  const WalkPathParams& p = in.o.walk;
  std::vector<double> bx, bz, vx, vz;
  BodyPath(in, bx, bz);
  PathVelocity(in.trc.t_s, bx, bz, p.window_s, vx, vz);
  std::vector<double> speed(vx.size());
  for (std::size_t k = 0; k < vx.size(); ++k) speed[k] = std::hypot(vx[k], vz[k]);
  const bool treadmill = in.o.treadmill ? *in.o.treadmill
                         : in.entry && in.entry->treadmill ? *in.entry->treadmill
                                                           : Median(speed) < p.min_speed_mps;
  double heading = 0;
  if (treadmill) {
    WalkStretch all{0, in.trc.frames() - 1, in.trc.t_s.front(), in.trc.t_s.back(), 0, 0, "straight steady walking"};
    heading = FootAxisHeading(in);
    all.heading_deg = heading * 180.0 / kPi;
    all.speed_mps = Median(speed);
    tr.stretches = {all};
    tr.used_stretch = 0;
    if (in.o.segment > 0)
      throw InputError(in.o.markers_path + ": segment " + std::to_string(in.o.segment) +
                       " asked for, but a treadmill trial is one segment (0)");
    tr.heading_source = "foot axes (the body stays in place: treadmill)";
  } else {
    tr.stretches = WalkStretches(in.trc.t_s, bx, bz, p);
    const std::vector<int> straight = StraightSegments(tr);
    for (int i : straight) {
      const auto length = [&](int k) {
        return tr.stretches[static_cast<std::size_t>(k)].end_s - tr.stretches[static_cast<std::size_t>(k)].begin_s;
      };
      if (tr.used_stretch < 0 || length(i) > length(tr.used_stretch)) tr.used_stretch = i;
    }
    std::string all;
    for (const WalkStretch& s : tr.stretches) all += (all.empty() ? "" : "; ") + StretchText(s);
    if (tr.used_stretch < 0)
      throw InputError(in.o.markers_path + ": the trial never walks straight and steady for a whole gait cycle (" +
                       F(p.min_segment_s, 2) + " s with heading within " + F(p.heading_tol_deg, 0) +
                       " deg and speed within " + F(100 * p.speed_tol, 0) + " %, at least " +
                       F(p.min_speed_mps, 2) + " m/s): " + all);
    if (in.o.segment >= static_cast<int>(straight.size()))
      throw InputError(in.o.markers_path + ": segment " + std::to_string(in.o.segment) + " asked for, but the trial has " +
                       std::to_string(straight.size()) + " straight steady segment(s), numbered from 0: " + all);
    if (in.o.segment >= 0) tr.used_stretch = straight[static_cast<std::size_t>(in.o.segment)];
    heading = tr.stretches[static_cast<std::size_t>(tr.used_stretch)].heading_deg * kPi / 180.0;
    tr.heading_source = "pelvis path";
    if (tr.stretches.size() > 1) tr.notes.push_back("walking stretches: " + all);
  }
  const WalkStretch& used = tr.stretches[static_cast<std::size_t>(tr.used_stretch)];
  tr.heading_deg = SnapHeading(heading, p, tr.heading_snapped) * 180.0 / kPi;
  in.cos_h = std::cos(tr.heading_deg * kPi / 180.0);
  in.sin_h = std::sin(tr.heading_deg * kPi / 180.0);
  if (std::fabs(in.cos_h) < 1e-12) in.cos_h = 0;  // exact axes: a rotation by a multiple of 90 deg
  if (std::fabs(in.sin_h) < 1e-12) in.sin_h = 0;
  tr.notes.push_back("walking direction " + F(heading * 180.0 / kPi, 1) + " deg in the lab's horizontal plane (" +
                     tr.heading_source + ")" + (tr.heading_snapped ? ", taken as the lab axis at " +
                     F(tr.heading_deg, 0) + " deg (within " + F(p.snap_deg, 0) + " deg of it)" : std::string()) +
                     "; the analysis uses " + StretchText(used));
  if (used.first != 0 || used.last + 1 != in.trc.frames()) {
    CropFrames(in.trc, used.first, used.last);
    in.cropped = true;
  }
  if (in.cos_h == 1 && in.sin_h == 0) return;  // walking along lab +X: the lab frame as it is
  for (TrcMarker& m : in.trc.markers)
    for (std::size_t k = 0; k < m.x_m.size(); ++k) ToWalkingFrame(in.cos_h, in.sin_h, m.x_m[k], m.z_m[k]);
}

// Filter and resample the markers onto the output grid (walking frame, lab-fixed).
void FilterMarkers(Ingest& in) {
  const TrialOptions& o = in.o;
  Trial& tr = in.tr;
  const TrcData& trc = in.trc;
  if (trc.frames() < 4) throw InputError(o.markers_path + ": need at least 4 frames");
  double marker_dev_s = 0;
  in.trc_t = UniformTimes(trc.t_s, "marker", trc.line_of_frame, o.markers_path, marker_dev_s);
  tr.marker_rate_hz = static_cast<double>(trc.frames() - 1) / (in.trc_t.back() - in.trc_t.front());
  if (marker_dev_s > 1e-9)
    tr.notes.push_back("marker times regularised to a uniform " + F(tr.marker_rate_hz, 3) + " Hz grid (file times "
                       "deviate by up to " + F(marker_dev_s * 1e3, 2) + " ms: rounded labels)");
  if (trc.data_rate_hz > 0 && std::fabs(trc.data_rate_hz - tr.marker_rate_hz) > 0.01 * tr.marker_rate_hz)
    tr.notes.push_back("WARNING: the TRC header says DataRate " + F(trc.data_rate_hz, 3) + " Hz but the frame times "
                       "give " + F(tr.marker_rate_hz, 3) + " Hz; the times are used");
  const Butterworth4 bw = DesignButterworth4(o.cutoff_hz, tr.marker_rate_hz);
  in.t0 = in.trc_t.front();
  in.t1 = in.trc_t.back();
  tr.t0_s = in.t0;
  tr.duration_s = in.t1 - in.t0;
  in.grid = UniformGrid(in.t0, in.t1, o.sample_rate_hz);
  in.heel_r = MarkerToRig(trc, in.trc_t, in.mc.right_heel, bw, in.grid);
  in.toe_r = MarkerToRig(trc, in.trc_t, in.mc.right_toe, bw, in.grid);
  in.heel_l = MarkerToRig(trc, in.trc_t, in.mc.left_heel, bw, in.grid);
  in.toe_l = MarkerToRig(trc, in.trc_t, in.mc.left_toe, bw, in.grid);
  in.ref_r = Midpoint(in.heel_r, in.toe_r);
  in.ref_l = Midpoint(in.heel_l, in.toe_l);
  const std::size_t pad = DefaultPad(bw, trc.frames());
  tr.filter = "Markers: zero-lag low-pass, a 4th-order Butterworth (two biquads, bilinear transform, cutoff "
              "pre-warped) at " + F(o.cutoff_hz, 2) + " Hz run forward then backward (zero phase; magnitude |H|^2, "
              "-6 dB at the cutoff, -160 dB/decade above) on each marker coordinate at the native " +
              F(tr.marker_rate_hz, 2) + " Hz, ends padded by odd reflection of " + std::to_string(pad) +
              " samples with each section started at steady state; then a natural cubic spline (GSL cspline) "
              "through the filtered samples at uniform frame times (first time + k / rate; rounded time labels "
              "regularised, see the notes), evaluated at " +
              F(o.sample_rate_hz, 0) + " Hz; velocity and acceleration are the spline's first and second "
              "derivatives (the natural end condition forces acceleration to 0 at the two ends). The reference "
              "point is the heel-toe midpoint of the filtered markers.";
}

// A marker faster than any human segment moves is a unit error (mm labelled m) or junk.
void CheckMarkerSpeeds(Ingest& in) {
  // The fastest foot in sprinting moves at about twice the running speed, under 25 m/s; walking feet
  // stay under 6 m/s (SOURCE.md: 4.6 m/s). 25 m/s is well above both.
  constexpr double kMaxMarkerSpeed_mps = 25.0;
  const std::pair<const PointTrack*, const std::string*> used[] = {
      {&in.heel_r, &in.mc.right_heel}, {&in.toe_r, &in.mc.right_toe}, {&in.heel_l, &in.mc.left_heel},
      {&in.toe_l, &in.mc.left_toe}};
  for (const auto& [p, name] : used) {
    double peak = 0;
    for (std::size_t k = 0; k < p->vx_mps.size(); ++k) peak = std::max(peak, std::hypot(p->vx_mps[k], p->vz_mps[k]));
    if (peak > kMaxMarkerSpeed_mps) {
      const double other = in.trc.units == "m" ? 1e-3 : in.trc.units == "mm" ? 1e3 : 1.0;
      Implausible(in, in.o.markers_path + ": marker '" + *name + "' reaches " + F(peak, 0) + " m/s (Units " +
                          in.trc.units + "), faster than any human segment moves (" + F(kMaxMarkerSpeed_mps, 0) +
                          " m/s)" + (other != 1.0 ? "; in " + std::string(other < 1 ? "mm" : "m") + " it would be " +
                                                        F(peak * other, 2) + " m/s: is the Units field right?"
                                                  : std::string()));
      return;
    }
  }
}

void PelvisSpeed(Ingest& in) {
  if (in.mc.pelvis.empty()) return;
  std::vector<double> px(in.trc.frames(), 0.0);
  for (const std::string& n : in.mc.pelvis) {
    const TrcMarker& m = in.trc.Marker(n);
    for (std::size_t k = 0; k < in.trc.frames(); ++k) px[k] += m.x_m[k] / static_cast<double>(in.mc.pelvis.size());
  }
  in.tr.pelvis_speed_mps = Slope(in.trc_t, px);
}

// Keeps the MOT rows within [t0 - pad, t1 + pad].
void CropRows(MotData& mot, double t0, double t1, double pad) {
  std::size_t a = 0, b = mot.rows();
  while (a < b && mot.time()[a] < t0 - pad) ++a;
  while (b > a && mot.time()[b - 1] > t1 + pad) --b;
  const auto la = static_cast<long>(a), lb = static_cast<long>(b);
  for (auto& c : mot.columns) c = std::vector<double>(c.begin() + la, c.begin() + lb);
  mot.line_of_row = std::vector<int>(mot.line_of_row.begin() + la, mot.line_of_row.begin() + lb);
}

// nan is allowed where OpenSim writes it: centre of pressure while the force is near zero, and
// columns the ingest does not use. A force cell must be a number, and a plausible one.
void CheckGrfCells(const MotData& mot, const std::vector<GrfChannel>& channels, double off_N) {
  // 20 kN is 10 body weights of a 200 kg person: no walking, running or landing comes near it.
  constexpr double kMaxForce_N = 2e4;
  for (const GrfChannel& c : channels) {
    const auto& fy = mot.columns[static_cast<std::size_t>(c.vy)];
    for (int col : {c.vx, c.vy, c.vz, c.px, c.pz}) {
      const auto& v = mot.columns[static_cast<std::size_t>(col)];
      const bool force = col == c.vx || col == c.vy || col == c.vz;
      for (std::size_t k = 0; k < mot.rows(); ++k) {
        const std::string where = mot.path + ":" + std::to_string(mot.line_of_row[k]) + ": column '" +
                                  mot.labels[static_cast<std::size_t>(col)] + "': ";
        if (std::isnan(v[k]) && (force || !(std::fabs(fy[k]) <= off_N)))
          throw InputError(where + "nan where it is used (" +
                           (force ? std::string("a force") : "a centre of pressure under " + F(fy[k], 1) + " N") +
                           "); nan is accepted only in a centre of pressure while the force is at most " +
                           F(off_N, 0) + " N, and in unused columns");
        if (force && std::fabs(v[k]) > kMaxForce_N)
          throw InputError(where + F(v[k], 0) + " N is not a ground reaction force (more than " +
                           F(kMaxForce_N, 0) + " N, 10 body weights of a 200 kg person)");
      }
    }
  }
}

// The force file's channels in the walking frame, each assigned to a foot (names, else COP).
void ReadAndAssignGrf(Ingest& in, MotData& mot, std::vector<GrfChannel>& channels) {
  const TrialOptions& o = in.o;
  Trial& tr = in.tr;
  channels = FindGrfChannels(mot);
  CheckGrfCells(mot, channels, o.grf_off_N);
  const bool turn = !(in.cos_h == 1 && in.sin_h == 0);
  for (const GrfChannel& c : channels)
    for (std::size_t k = 0; turn && k < mot.rows(); ++k) {
      ToWalkingFrame(in.cos_h, in.sin_h, mot.columns[static_cast<std::size_t>(c.vx)][k],
                     mot.columns[static_cast<std::size_t>(c.vz)][k]);
      ToWalkingFrame(in.cos_h, in.sin_h, mot.columns[static_cast<std::size_t>(c.px)][k],
                     mot.columns[static_cast<std::size_t>(c.pz)][k]);
    }
  // Foot segments at the GRF rows (raw markers, linear interpolation, horizontal plane).
  auto segments = [&](const std::string& heel, const std::string& toe) {
    FootSegmentsAtRows s;
    s.heel_x_m = LinearResample(in.trc_t, in.trc.Marker(heel).x_m, in.grf_t);
    s.heel_z_m = LinearResample(in.trc_t, in.trc.Marker(heel).z_m, in.grf_t);
    s.toe_x_m = LinearResample(in.trc_t, in.trc.Marker(toe).x_m, in.grf_t);
    s.toe_z_m = LinearResample(in.trc_t, in.trc.Marker(toe).z_m, in.grf_t);
    return s;
  };
  const FootSegmentsAtRows seg_r = segments(in.mc.right_heel, in.mc.right_toe);
  const FootSegmentsAtRows seg_l = segments(in.mc.left_heel, in.mc.left_toe);
  const std::vector<ChannelAssignment> map = MapGrfChannels(mot, channels, &seg_r, &seg_l, o.grf_on_N);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const ChannelAssignment& a = map[c];
    tr.grf_channels.push_back({a.prefix, a.foot, a.rule, a.cop_to_right_m, a.cop_to_left_m});
    std::string n = "GRF channel " + a.prefix + "* -> " + (a.foot == 'R' ? "right" : "left") + " foot, by rule '" +
                    a.rule + "'";
    if (a.cop_to_right_m >= 0)
      n += "; COP " + F(a.cop_to_right_m) + " m from the right foot, " + F(a.cop_to_left_m) +
           " m from the left (mean over " + std::to_string(a.loaded_rows) + " rows above " + F(o.grf_on_N, 0) +
           " N; COP ignored elsewhere)";
    tr.notes.push_back(n);
    FootGrf& g = a.foot == 'R' ? in.grf_r : in.grf_l;
    const auto& fx = mot.columns[static_cast<std::size_t>(channels[c].vx)];
    const auto& fy = mot.columns[static_cast<std::size_t>(channels[c].vy)];
    if (!g.has_channel) {
      g.fx_raw.assign(mot.rows(), 0.0);
      g.fy_raw.assign(mot.rows(), 0.0);
    }
    g.has_channel = true;
    for (std::size_t k = 0; k < mot.rows(); ++k) {
      g.fx_raw[k] += fx[k];
      g.fy_raw[k] += fy[k];
    }
  }
}

void LoadGrf(Ingest& in) {
  const TrialOptions& o = in.o;
  Trial& tr = in.tr;
  if (o.grf_path.empty()) {
    tr.notes.push_back("no GRF file: GRF is zero and invalid, phases come from kinematics");
    return;
  }
  MotData mot = ReadMot(o.grf_path);
  for (const std::string& d : mot.description) tr.notes.push_back("GRF file description: " + d);
  // A segment of the record: only the force rows around it (0.1 s: the GRF filter's settling).
  if (in.cropped) CropRows(mot, in.t0, in.t1, 0.1);
  if (mot.rows() < 4) throw InputError(o.grf_path + ": fewer than 4 GRF rows within the analysed marker span");
  double grf_dev_s = 0;
  in.grf_t = UniformTimes(mot.time(), "GRF", mot.line_of_row, o.grf_path, grf_dev_s);
  const double dt_grf = (in.grf_t.back() - in.grf_t.front()) / static_cast<double>(in.grf_t.size() - 1);
  tr.grf_rate_hz = 1.0 / dt_grf;
  if (grf_dev_s > 1e-9)
    tr.notes.push_back("GRF times regularised to a uniform " + F(tr.grf_rate_hz, 3) + " Hz grid (file times "
                       "deviate by up to " + F(grf_dev_s * 1e3, 3) + " ms: rounded labels)");
  const double tol = 0.5 * dt_grf + 1e-9;
  if (in.grf_t.front() > in.t0 + tol || in.grf_t.back() < in.t1 - tol)
    throw InputError(o.grf_path + ": GRF spans " + F(in.grf_t.front(), 4) + "-" + F(in.grf_t.back(), 4) +
                     " s but the markers (" + o.markers_path + ") span " + F(in.t0, 4) + "-" + F(in.t1, 4) +
                     " s; the GRF must cover the whole marker span");
  std::vector<GrfChannel> channels;
  ReadAndAssignGrf(in, mot, channels);
  for (FootGrf* g : {&in.grf_r, &in.grf_l}) {
    if (!g->has_channel) {
      tr.notes.push_back(std::string("no GRF channel for the ") + (g == &in.grf_r ? "right" : "left") +
                         " foot: its GRF is marked invalid and its phases come from kinematics");
      continue;
    }
    g->grf_stance = ClipIntervals(HysteresisIntervals(in.grf_t, g->fy_raw, o.grf_on_N, o.grf_off_N, in.debounce),
                                  in.t0, in.t1);
  }
  if (!(o.grf_cutoff_hz > 0 && o.grf_cutoff_hz < 0.5 * tr.grf_rate_hz))
    throw InputError("GRF cutoff " + F(o.grf_cutoff_hz, 1) + " Hz must be above 0 and below half the GRF rate (" +
                     F(tr.grf_rate_hz, 1) + " Hz) of " + o.grf_path);
  tr.filter += " GRF: the same zero-lag 4th-order Butterworth at " + F(o.grf_cutoff_hz, 1) + " Hz on each foot's "
               "force at the native " + F(tr.grf_rate_hz, 1) + " Hz, then linear interpolation to " +
               F(o.sample_rate_hz, 0) + " Hz; vertical force clipped at 0 from below (filter ringing); set to 0 "
               "where no plate covers the foot (grf_valid = 0). Stance from the unfiltered GRF (hysteresis " +
               F(o.grf_on_N, 0) + "/" + F(o.grf_off_N, 0) + " N, phases under " + F(o.min_phase_s, 2) +
               " s removed).";
}

// Treadmill or overground. Lower-foot speed: at each sample the foot whose reference point is
// nearer its own floor level (5th percentile of its height) is taken as the stance foot.
void DecideTreadmill(Ingest& in) {
  Trial& tr = in.tr;
  const double floor_r = Percentile(in.ref_r.z_m, 5.0), floor_l = Percentile(in.ref_l.z_m, 5.0);
  std::vector<double> low_vx(in.grid.size());
  for (std::size_t k = 0; k < in.grid.size(); ++k)
    low_vx[k] = (in.ref_r.z_m[k] - floor_r <= in.ref_l.z_m[k] - floor_l) ? in.ref_r.vx_mps[k] : in.ref_l.vx_mps[k];
  in.low_speed = -Median(low_vx);
  const std::string auto_text = "pelvis drift " + F(tr.pelvis_speed_mps) + " m/s, lower foot moves backward at " +
                                F(in.low_speed) + " m/s (walking frame)";
  std::optional<bool> auto_tm;
  if (!in.mc.pelvis.empty()) {
    if (std::fabs(tr.pelvis_speed_mps) < 0.2 * std::fabs(in.low_speed)) auto_tm = true;
    else if (std::fabs(in.low_speed) < 0.2 * std::fabs(tr.pelvis_speed_mps)) auto_tm = false;
  }
  if (in.o.treadmill) {
    tr.treadmill = *in.o.treadmill;
    tr.treadmill_source = "cli";
  } else if (in.entry && in.entry->treadmill) {
    tr.treadmill = *in.entry->treadmill;
    tr.treadmill_source = "manifest";
  } else if (auto_tm) {
    tr.treadmill = *auto_tm;
    tr.treadmill_source = "auto";
  } else {
    throw InputError(in.o.markers_path + ": cannot tell a treadmill trial from an overground one (" + auto_text +
                     "); say which (--treadmill yes|no) or add it to the manifest");
  }
  tr.notes.push_back(std::string(tr.treadmill ? "treadmill" : "overground") + " trial (" + tr.treadmill_source +
                     "); " + auto_text +
                     (auto_tm ? std::string("; the data alone say ") + (*auto_tm ? "treadmill" : "overground")
                              : std::string("; the data alone are ambiguous")));
}

// Walking speed on a treadmill: the belt carries a foot that is flat on it, so take the median
// backward lab-frame speed of the reference point over stance samples where both its heel and its
// toe marker are within kFlat_m of their floor level (5th percentile of their height); heel-strike
// roll and push-off are not belt motion. (All stance samples if a foot is never flat.)
double StanceFootSpeed(const Ingest& in, const std::vector<PhaseInterval>& right,
                       const std::vector<PhaseInterval>& left) {
  constexpr double kFlat_m = 0.02;
  std::vector<double> flat, all;
  const PointTrack* refs[2] = {&in.ref_r, &in.ref_l};
  const PointTrack* heels[2] = {&in.heel_r, &in.heel_l};
  const PointTrack* toes[2] = {&in.toe_r, &in.toe_l};
  const std::vector<PhaseInterval>* per_foot[2] = {&right, &left};
  for (std::size_t f = 0; f < 2; ++f) {
    const std::vector<std::uint8_t> m = IntervalsToMask(in.grid, *per_foot[f]);
    const double fh = Percentile(heels[f]->z_m, 5.0), ft = Percentile(toes[f]->z_m, 5.0);
    for (std::size_t k = 0; k < in.grid.size(); ++k) {
      if (!m[k]) continue;
      all.push_back(-refs[f]->vx_mps[k]);
      if (heels[f]->z_m[k] < fh + kFlat_m && toes[f]->z_m[k] < ft + kFlat_m) flat.push_back(-refs[f]->vx_mps[k]);
    }
  }
  return flat.size() >= 10 ? Median(flat) : all.empty() ? 0.0 : Median(all);
}

// Kinematic contact, world frame: vx_world = vx_lab (overground) or vx_lab + belt speed (treadmill).
std::vector<PhaseInterval> KinematicStance(const Ingest& in, const PointTrack& heel, const PointTrack& toe,
                                           double belt) {
  const KinematicContactParams kp{5.0, in.o.kin_height_m, in.o.kin_speed_mps};
  auto world = [&](const PointTrack& p) {
    std::vector<double> v(p.vx_mps);
    for (double& x : v) x += belt;
    return v;
  };
  std::vector<std::uint8_t> h = KinematicContact(heel.z_m, world(heel), kp);
  const std::vector<std::uint8_t> t = KinematicContact(toe.z_m, world(toe), kp);
  for (std::size_t k = 0; k < h.size(); ++k) h[k] = h[k] || t[k];
  return MaskIntervals(in.grid, h, in.debounce);
}

void WalkingSpeedAndKinematics(Ingest& in) {
  const TrialOptions& o = in.o;
  Trial& tr = in.tr;
  in.have_grf_stance = !in.grf_r.grf_stance.empty() || !in.grf_l.grf_stance.empty();
  tr.stance_foot_speed_mps =
      in.have_grf_stance ? StanceFootSpeed(in, in.grf_r.grf_stance, in.grf_l.grf_stance) : in.low_speed;
  if (o.speed_mps) {
    tr.walking_speed_mps = *o.speed_mps;
    tr.speed_source = "cli";
  } else if (tr.treadmill) {
    tr.walking_speed_mps = tr.stance_foot_speed_mps;
    tr.speed_source = "stance-foot";
  } else {
    tr.walking_speed_mps = tr.pelvis_speed_mps;
    tr.speed_source = "pelvis";
  }
  if (!(tr.walking_speed_mps > 0.05))
    throw InputError(o.markers_path + ": walking speed " + F(tr.walking_speed_mps) + " m/s (" + tr.speed_source +
                     ") along the walking direction (" + F(tr.heading_deg, 0) + " deg, " + tr.heading_source +
                     ") is not forward: the trial does not walk");
  const double belt = tr.treadmill ? tr.walking_speed_mps : 0.0;
  in.kin_r = KinematicStance(in, in.heel_r, in.toe_r, belt);
  in.kin_l = KinematicStance(in, in.heel_l, in.toe_l, belt);
  if (!in.have_grf_stance) {
    tr.stance_foot_speed_mps = StanceFootSpeed(in, in.kin_r, in.kin_l);
    if (tr.treadmill && !o.speed_mps) {
      tr.walking_speed_mps = tr.stance_foot_speed_mps;
      in.kin_r = KinematicStance(in, in.heel_r, in.toe_r, tr.walking_speed_mps);
      in.kin_l = KinematicStance(in, in.heel_l, in.toe_l, tr.walking_speed_mps);
    }
  }
  tr.notes.push_back("walking speed " + F(tr.walking_speed_mps) + " m/s (" + tr.speed_source + "); pelvis fit " +
                     F(tr.pelvis_speed_mps) + " m/s, stance-foot median backward speed " +
                     F(tr.stance_foot_speed_mps) + " m/s (" + (in.have_grf_stance ? "GRF stance" : "kinematic stance") +
                     ")");
}

void ToTreadmillFrame(Ingest& in) {
  const double u = in.tr.treadmill ? 0.0 : in.tr.walking_speed_mps;
  for (PointTrack* p : {&in.heel_r, &in.toe_r, &in.heel_l, &in.toe_l, &in.ref_r, &in.ref_l})
    ToTreadmill(*p, in.grid, in.t0, u);
}

// A kinematic stance on no plate: GRF unknown over [begin - margin, end + margin], without reaching
// into a GRF stance; returns false for a short stance at the record's end (a strike the plate has not
// registered yet, which the caller ignores).
bool MarkOffPlate(Ingest& in, const std::string& side, const FootGrf& g, const PhaseInterval& k, FootTrack& ft) {
  const double margin_s = 0.05;
  if (k.ends_at_end && !k.begins_at_start && k.end_s - k.begin_s < in.o.min_phase_s) {
    // A kinematic heel strike comes up to ~20 ms before the GRF passes grf_on_N.
    in.tr.notes.push_back(side + " kinematic stance " + F(k.begin_s) + "-" + F(k.end_s) +
                          " s at the end of the record, shorter than " + F(in.o.min_phase_s, 2) +
                          " s and with no GRF: ignored (cannot tell it from a strike the plate has not "
                          "registered yet)");
    return false;
  }
  double b = k.begin_s - margin_s, e = k.end_s + margin_s;
  for (const PhaseInterval& p : g.grf_stance) {
    if (p.end_s <= k.begin_s) b = std::max(b, p.end_s);
    if (p.begin_s >= k.end_s) e = std::min(e, p.begin_s);
  }
  for (std::size_t i = 0; i < in.grid.size(); ++i)
    if (in.grid[i] >= b && in.grid[i] <= e) ft.grf_valid[i] = 0;
  in.tr.notes.push_back(side + " stance " + F(k.begin_s) + "-" + F(k.end_s) +
                        " s (kinematics) is on no plate (GRF is zero throughout): GRF invalid over " +
                        F(std::max(b, in.t0)) + "-" + F(std::min(e, in.t1)) + " s, phases from kinematics there");
  return true;
}

// Stances of one foot: the GRF's where a plate covers it, the kinematics' elsewhere.
std::vector<Phase> FootPhases(Ingest& in, char foot, const FootGrf& g, const std::vector<PhaseInterval>& kin,
                              FootTrack& ft) {
  const std::string side = foot == 'R' ? "right" : "left";
  std::vector<Phase> phases;
  if (!g.has_channel) {
    for (const PhaseInterval& k : kin) phases.push_back({k, false});
    return phases;
  }
  for (const PhaseInterval& p : g.grf_stance) phases.push_back({p, true});
  for (const PhaseInterval& k : kin) {
    double ov = 0;
    for (const PhaseInterval& p : g.grf_stance) ov += Overlap(k, p);
    if (ov > 0) continue;  // this stance is on a plate (the GRF decides its boundaries)
    if (MarkOffPlate(in, side, g, k, ft)) phases.push_back({k, false});
  }
  return phases;
}

// Sorted, touching phases merged (a plate-less kinematic stance can only touch a GRF one); events.
std::vector<PhaseInterval> MergePhases(Ingest& in, char foot, std::vector<Phase> phases) {
  std::sort(phases.begin(), phases.end(), [](const Phase& a, const Phase& b) { return a.iv.begin_s < b.iv.begin_s; });
  std::vector<Phase> merged;
  for (const Phase& p : phases) {
    if (!merged.empty() && p.iv.begin_s <= merged.back().iv.end_s) {
      Phase& m = merged.back();
      if (p.iv.end_s > m.iv.end_s) {
        m.iv.end_s = p.iv.end_s;
        m.iv.ends_at_end = p.iv.ends_at_end;
      }
      continue;
    }
    merged.push_back(p);
  }
  std::vector<PhaseInterval> ivs;
  for (const Phase& p : merged) {
    ivs.push_back(p.iv);
    const std::string src = p.from_grf ? "grf" : "kinematics";
    if (!p.iv.begins_at_start) in.tr.events.push_back({p.iv.begin_s, foot, GaitEvent::Kind::kHeelStrike, src});
    if (!p.iv.ends_at_end) in.tr.events.push_back({p.iv.end_s, foot, GaitEvent::Kind::kToeOff, src});
  }
  return ivs;
}

void BuildFoot(Ingest& in, char foot) {
  const bool right = foot == 'R';
  FootGrf& g = right ? in.grf_r : in.grf_l;
  PointTrack& ref = right ? in.ref_r : in.ref_l;
  FootTrack& ft = right ? in.tr.right : in.tr.left;
  ft.t_s = in.grid;
  ft.x_m = ref.x_m;
  ft.z_m = ref.z_m;
  ft.vx_mps = ref.vx_mps;
  ft.vz_mps = ref.vz_mps;
  ft.ax_mps2 = ref.ax_mps2;
  ft.az_mps2 = ref.az_mps2;
  ft.heel = std::move(right ? in.heel_r : in.heel_l);
  ft.toe = std::move(right ? in.toe_r : in.toe_l);
  ft.grf_valid.assign(in.grid.size(), g.has_channel ? 1 : 0);
  const std::vector<PhaseInterval> ivs = MergePhases(in, foot, FootPhases(in, foot, g, right ? in.kin_r : in.kin_l, ft));
  ft.stance = IntervalsToMask(in.grid, ivs);
  ft.grf_x_N.assign(in.grid.size(), 0.0);
  ft.grf_z_N.assign(in.grid.size(), 0.0);
  if (!g.has_channel) return;
  const Butterworth4 gbw = DesignButterworth4(in.o.grf_cutoff_hz, in.tr.grf_rate_hz);
  const std::vector<double> fx = LinearResample(in.grf_t, FiltFilt(gbw, g.fx_raw), in.grid);
  const std::vector<double> fz = LinearResample(in.grf_t, FiltFilt(gbw, g.fy_raw), in.grid);
  for (std::size_t i = 0; i < in.grid.size(); ++i) {
    if (!ft.grf_valid[i]) continue;
    ft.grf_x_N[i] = fx[i];
    ft.grf_z_N[i] = std::max(0.0, fz[i]);
  }
}

void BuildFeet(Ingest& in) {
  Trial& tr = in.tr;
  for (const auto& [foot, kin] : {std::pair<char, const std::vector<PhaseInterval>*>{'R', &in.kin_r}, {'L', &in.kin_l}}) {
    for (const PhaseInterval& k : *kin) {
      if (!k.begins_at_start) tr.kinematic_events.push_back({k.begin_s, foot, GaitEvent::Kind::kHeelStrike, "kinematics"});
      if (!k.ends_at_end) tr.kinematic_events.push_back({k.end_s, foot, GaitEvent::Kind::kToeOff, "kinematics"});
    }
  }
  auto by_time = [](const GaitEvent& a, const GaitEvent& b) { return a.t_s < b.t_s; };
  std::sort(tr.kinematic_events.begin(), tr.kinematic_events.end(), by_time);
  BuildFoot(in, 'R');
  BuildFoot(in, 'L');
  std::sort(tr.events.begin(), tr.events.end(), by_time);
}

// The force file belongs to the trial: every GRF stance of a foot is a stance of that foot in the
// markers. Tolerances: a GRF stance must overlap the foot's kinematic stances for at least half its
// length, and its heel strike (force over grf_on_N) must lie within kStrikeTol_s of a kinematic heel
// strike of that foot. The two detectors differ by tens of ms (the heel's approach, the 20 N onset,
// the filter); 0.1 s is the shortest phase the debounce keeps. A force file of another trial puts
// its strikes anywhere in a ~1.1 s stride.
void CheckGrfMatchesKinematics(Ingest& in) {
  constexpr double kStrikeTol_s = 0.1;
  for (const auto& [side, g, kin] : {std::tuple{"right", &in.grf_r, &in.kin_r}, std::tuple{"left", &in.grf_l, &in.kin_l}}) {
    for (const PhaseInterval& p : g->grf_stance) {
      double ov = 0, nearest = 1e9;
      for (const PhaseInterval& k : *kin) {
        ov += Overlap(k, p);
        nearest = std::min(nearest, std::fabs(k.begin_s - p.begin_s));  // a stance at the start begins at t0
      }
      const bool overlap_ok = ov >= 0.5 * (p.end_s - p.begin_s);
      const bool strike_ok = p.begins_at_start || nearest <= kStrikeTol_s;
      if (overlap_ok && strike_ok) continue;
      Implausible(in, in.o.grf_path + ": the force file does not belong to " + in.o.markers_path + ": the " + side +
                          " GRF stance " + F(p.begin_s) + "-" + F(p.end_s) + " s " +
                          (!overlap_ok ? "overlaps that foot's stance in the markers for only " + F(ov) + " s"
                                       : "starts " + (nearest < 1e8 ? F(nearest) + " s" : std::string("far")) +
                                             " from that foot's nearest heel strike in the markers") +
                          " (tolerance: half the stance, and " + F(kStrikeTol_s, 2) + " s at heel strike)");
      return;
    }
  }
}

// Every phase of the gait cycle complete somewhere: a heel strike and a toe-off of each foot.
void RequireWholeGaitCycle(const Ingest& in) {
  std::string missing;
  for (char foot : {'R', 'L'})
    for (GaitEvent::Kind kind : {GaitEvent::Kind::kHeelStrike, GaitEvent::Kind::kToeOff}) {
      bool seen = false;
      for (const GaitEvent& e : in.tr.events) seen = seen || (e.foot == foot && e.kind == kind);
      if (!seen)
        missing += std::string(missing.empty() ? "" : ", ") + (foot == 'R' ? "right " : "left ") +
                   (kind == GaitEvent::Kind::kHeelStrike ? "heel strike" : "toe-off");
    }
  if (!missing.empty())
    throw InputError(in.o.markers_path + ": no whole gait cycle in the analysed " + F(in.tr.duration_s, 2) + " s (" +
                     F(in.t0, 2) + "-" + F(in.t1, 2) + " s): no " + missing +
                     "; sizing needs every phase of the cycle (a heel strike and a toe-off of each foot)");
}

// Mass from the GRF: mean total vertical GRF / g over the longest window between heel strikes
// where every stance foot has a plate. Whole gait cycles (same foot at both ends) first, then whole steps.
void EstimateMassFromGrf(Ingest& in) {
  Trial& tr = in.tr;
  const std::vector<double>& grid = in.grid;
  std::vector<const GaitEvent*> hs;
  for (const GaitEvent& e : tr.events)
    if (e.kind == GaitEvent::Kind::kHeelStrike) hs.push_back(&e);
  auto index = [&](double t) {
    return static_cast<std::size_t>(std::clamp(std::lround((t - in.t0) * in.o.sample_rate_hz), 0L,
                                               static_cast<long>(grid.size()) - 1));
  };
  // Every stance foot has a plate: a foot in stance must have valid GRF (a foot in swing needs none).
  auto valid = [&](std::size_t a, std::size_t b) {
    for (std::size_t k = a; k < b; ++k)
      if ((tr.right.stance[k] && !tr.right.grf_valid[k]) || (tr.left.stance[k] && !tr.left.grf_valid[k])) return false;
    return true;
  };
  double best_len = 0;
  bool best_cycle = false;
  std::size_t ba = 0, bb = 0;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    for (std::size_t j = i + 1; j < hs.size(); ++j) {
      const bool cycle = hs[i]->foot == hs[j]->foot;
      const std::size_t a = index(hs[i]->t_s), b = index(hs[j]->t_s);
      const double len = hs[j]->t_s - hs[i]->t_s;
      if (b <= a || !valid(a, b)) continue;
      if ((cycle && !best_cycle) || (cycle == best_cycle && len > best_len)) {
        best_cycle = cycle;
        best_len = len;
        ba = a;
        bb = b;
      }
    }
  }
  if (best_len > 0) {
    tr.grf_mass_window = best_cycle ? "whole gait cycles" : "whole steps";
  } else if (!in.o.grf_path.empty() && valid(0, grid.size())) {
    ba = 0;
    bb = grid.size();
    tr.grf_mass_window = "covered span";
  }
  if (tr.grf_mass_window.empty()) return;
  double sum = 0;
  for (std::size_t k = ba; k < bb; ++k) sum += tr.right.grf_z_N[k] + tr.left.grf_z_N[k];
  tr.grf_mass_estimate_kg = sum / static_cast<double>(bb - ba) / kGravity_mps2;
  tr.grf_mass_window_begin_s = grid[ba];
  tr.grf_mass_window_end_s = grid[bb - 1];
  tr.notes.push_back("mass from GRF: " + F(tr.grf_mass_estimate_kg, 1) + " kg = mean total vertical GRF / " +
                     F(kGravity_mps2, 2) + " over " + tr.grf_mass_window + " " + F(grid[ba]) + "-" +
                     F(grid[bb - 1]) + " s" +
                     (tr.grf_mass_window == "covered span" ? " (no whole step between heel strikes: rough)" : ""));
}

void ChooseMass(Ingest& in) {
  Trial& tr = in.tr;
  if (in.o.subject_mass_kg) {
    tr.subject_mass_kg = *in.o.subject_mass_kg;
    tr.mass_source = "cli";
  } else if (in.entry && in.entry->subject_mass_kg) {
    tr.subject_mass_kg = *in.entry->subject_mass_kg;
    tr.mass_source = "manifest";
    tr.notes.push_back("subject mass " + F(tr.subject_mass_kg, 2) + " kg from the manifest (" +
                       in.entry->subject_mass_source + ")");
  } else if (tr.grf_mass_estimate_kg > 0) {
    tr.subject_mass_kg = tr.grf_mass_estimate_kg;
    tr.mass_source = "grf-estimate";
    tr.notes.push_back("subject mass estimated from the GRF (no --subject-mass, no manifest entry): " +
                       F(tr.subject_mass_kg, 1) + " kg");
  } else {
    throw InputError(in.o.markers_path + ": no subject mass: give it (--subject-mass), add the trial to the manifest, "
                     "or give GRF that covers both feet between two heel strikes");
  }
}

}  // namespace

// The ingest, step by step: each step reads what the earlier ones filled into `in`.
Trial LoadTrial(const TrialOptions& o) {
  CheckOptions(o);
  Ingest in(o);
  in.tr.markers_file = o.markers_path;
  in.tr.grf_file = o.grf_path;
  in.tr.sample_rate_hz = o.sample_rate_hz;
  in.tr.cutoff_hz = o.cutoff_hz;
  in.tr.grf_cutoff_hz = o.grf_path.empty() ? 0.0 : o.grf_cutoff_hz;
  in.trc = ReadTrc(o.markers_path);
  in.tr.notes.insert(in.tr.notes.end(), in.trc.notes.begin(), in.trc.notes.end());
  in.tr.record_begin_s = in.trc.t_s.front();
  in.tr.record_end_s = in.trc.t_s.back();
  ResolveManifest(in);
  ChooseTrialMarkers(in);
  FillUsedGaps(in);
  FindWalkingSegment(in);
  FilterMarkers(in);
  CheckMarkerSpeeds(in);
  PelvisSpeed(in);
  LoadGrf(in);
  DecideTreadmill(in);
  WalkingSpeedAndKinematics(in);
  ToTreadmillFrame(in);
  if (!o.grf_path.empty()) CheckGrfMatchesKinematics(in);
  BuildFeet(in);
  RequireWholeGaitCycle(in);
  EstimateMassFromGrf(in);
  ChooseMass(in);
  return std::move(in.tr);
}

std::vector<int> StraightSegments(const Trial& trial) {
  std::vector<int> out;
  for (std::size_t i = 0; i < trial.stretches.size(); ++i)
    if (trial.stretches[i].kind == "straight steady walking") out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace forcebot::mocap
