// Tests of LoadTrial: error paths on small files, a synthetic walker with known answers (overground,
// treadmill, partial plates, no GRF, COP mapping), and the three shipped trials against SOURCE.md.
#include "design/mocap/trial.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/common/input_error.hpp"
#include "design/mocap/synthetic_walk.hpp"
#include "design/mocap/test_files.hpp"

namespace forcebot::mocap {
namespace {

using ::testing::HasSubstr;
using testing::DataPath;
using testing::SyntheticWalk;
using testing::TempDir;

std::string ErrorOf(const TrialOptions& o) {
  try {
    LoadTrial(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TrialOptions Synthetic(const TempDir& d, const SyntheticWalk& w, bool with_grf = true) {
  TrialOptions o;
  o.markers_path = d.Write("walk.trc", w.Trc());
  if (with_grf) o.grf_path = d.Write("walk_grf.mot", w.Mot());
  o.use_manifest = false;
  return o;
}

const GaitEvent* Nearest(const std::vector<GaitEvent>& ev, char foot, GaitEvent::Kind kind, double t) {
  const GaitEvent* best = nullptr;
  for (const GaitEvent& e : ev)
    if (e.foot == foot && e.kind == kind && (!best || std::fabs(e.t_s - t) < std::fabs(best->t_s - t))) best = &e;
  return best;
}

std::size_t Index(const FootTrack& f, double t) {
  return static_cast<std::size_t>(std::lround((t - f.t_s.front()) * 1000.0));
}

// ---- error paths -------------------------------------------------------------------------------

TEST(LoadTrialErrors, MissingFiles) {
  TempDir d;
  TrialOptions o;
  o.markers_path = d.Path("none.trc");
  EXPECT_THAT(ErrorOf(o), HasSubstr("none.trc: cannot open"));
  o = Synthetic(d, SyntheticWalk{});
  o.grf_path = d.Path("none.mot");
  EXPECT_THAT(ErrorOf(o), HasSubstr("none.mot: cannot open"));
}

TEST(LoadTrialErrors, MissingMarkerListsAvailable) {
  TempDir d;
  TrialOptions o = Synthetic(d, SyntheticWalk{});
  o.left_toe = "L.Toe.Tip";
  const std::string msg = ErrorOf(o);
  EXPECT_THAT(msg, HasSubstr("left toe marker 'L.Toe.Tip' (from options) not found"));
  EXPECT_THAT(msg, HasSubstr("R.Heel, R.Toe, L.Heel, L.Toe, S2"));
}

// Blanks `count` frames of marker column group `marker` (0 = R.Heel, 2 = L.Heel) from 0-based frame
// `first` of the synthetic walker's TRC (rows start at line 7).
std::string WithGap(std::string trc, int marker, int first, int count) {
  for (int k = first; k < first + count; ++k) {
    std::size_t line_start = 0;
    for (int l = 1; l < 7 + k; ++l) line_start = trc.find('\n', line_start) + 1;
    for (int c = 0; c < 3; ++c) {
      std::size_t f = line_start;
      for (int tab = 0; tab < 2 + 3 * marker + c; ++tab) f = trc.find('\t', f) + 1;
      trc.replace(f, trc.find('\t', f) - f, "nan");
    }
  }
  return trc;
}

double MaxDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

TEST(LoadTrialGaps, OneFrameAndFiftyMillisecondsAreFilledBySpline) {
  TempDir d;
  const SyntheticWalk w;
  const Trial whole = LoadTrial(Synthetic(d, w));
  TrialOptions o = Synthetic(d, w);
  for (const auto& [first, count] : {std::pair{10, 1}, std::pair{62, 5}}) {  // 1 frame; 5 frames = 0.05 s
    o.markers_path = d.Write("gap.trc", WithGap(w.Trc(), 2, first, count));
    const Trial t = LoadTrial(o);
    ASSERT_EQ(t.filled_gaps.size(), 1u);
    EXPECT_EQ(t.filled_gaps[0].marker, "L.Heel");
    EXPECT_NEAR(t.filled_gaps[0].begin_s, first / 100.0, 1e-9);
    EXPECT_EQ(t.filled_gaps[0].frames, static_cast<std::size_t>(count));
    EXPECT_NEAR(t.filled_gaps[0].length_s, count / 100.0, 1e-9);
    EXPECT_TRUE(t.long_gaps.empty());
    EXPECT_NEAR(t.duration_s, 2.0, 1e-9);  // nothing left out
    // The spline bridges a swinging heel to within a few mm of the true path (the synthetic walker's).
    EXPECT_LT(MaxDiff(t.left.heel.x_m, whole.left.heel.x_m), count == 1 ? 0.002 : 0.01);
    EXPECT_LT(MaxDiff(t.left.heel.z_m, whole.left.heel.z_m), count == 1 ? 0.002 : 0.01);
  }
}

TEST(LoadTrialGaps, HalfASecondIsLeftOutOrExitsWithoutAWholeCycle) {
  TempDir d;
  const SyntheticWalk w;
  TrialOptions o = Synthetic(d, w);
  // 0.5 s (50 frames) from 0.10 s: 0.60-2.00 s remain, which hold every phase of the cycle.
  o.markers_path = d.Write("gap.trc", WithGap(w.Trc(), 0, 10, 50));
  const Trial t = LoadTrial(o);
  ASSERT_EQ(t.long_gaps.size(), 1u);
  EXPECT_EQ(t.long_gaps[0].marker, "R.Heel");
  EXPECT_NEAR(t.long_gaps[0].length_s, 0.5, 1e-9);
  EXPECT_NEAR(t.t0_s, 0.60, 1e-9);
  EXPECT_NEAR(t.t0_s + t.duration_s, 2.0, 1e-9);
  EXPECT_NEAR(t.walking_speed_mps, 1.2, 0.02);
  // The same gap in the middle leaves 0.75 s on either side: no whole gait cycle, exit 2.
  o.markers_path = d.Write("mid.trc", WithGap(w.Trc(), 0, 75, 50));
  const std::string msg = ErrorOf(o);
  EXPECT_THAT(msg, HasSubstr("mid.trc: the trial never walks straight and steady for a whole gait cycle"));
  // A longer --max-gap bridges it.
  o.max_gap_s = 0.6;
  EXPECT_NO_THROW(LoadTrial(o));
}

TEST(LoadTrialErrors, TooShortForAWholeGaitCycle) {
  TempDir d;
  SyntheticWalk w;
  w.duration_s = 0.4;
  w.grf_end_s = 0.4;
  TrialOptions o = Synthetic(d, w);
  o.treadmill = false;
  o.walk.min_segment_s = 0.3;  // past the segment rule, to reach the gait-cycle rule
  EXPECT_THAT(ErrorOf(o), HasSubstr("no whole gait cycle in the analysed 0.40 s"));
}

TEST(LoadTrialErrors, ForceFileOfAnotherTrialIsRefusedUnlessForced) {
  TempDir d;
  SyntheticWalk w;
  TrialOptions o = Synthetic(d, w);
  SyntheticWalk other = w;
  other.stride_s = 1.3;  // another walker: strikes at 0, 1.3, ... instead of 0, 1, ...
  other.speed_mps = 1.2 * 1.3;
  o.grf_path = d.Write("other.mot", other.Mot());
  const std::string msg = ErrorOf(o);
  EXPECT_THAT(msg, HasSubstr("other.mot: the force file does not belong to"));
  EXPECT_THAT(msg, HasSubstr("--force"));
  o.force = true;
  const Trial t = LoadTrial(o);
  ASSERT_EQ(t.forced.size(), 1u);
  EXPECT_THAT(t.forced[0], HasSubstr("does not belong"));
}

// As OpenSim's Storage writes a force file: free-text description lines in the header, and nan in the
// centre of pressure while the foot is in the air. Same figures as the file without them; nan in a
// loaded centre of pressure, or in a force, is an error naming line and column.
TEST(LoadTrialOpenSim, StorageHeaderAndNanCentreOfPressure) {
  TempDir d;
  const SyntheticWalk w;
  const Trial plain = LoadTrial(Synthetic(d, w));
  std::string mot = w.Mot();
  mot.replace(mot.find("endheader"), 9,
              "\nUnits are S.I. units (second, meters, Newtons, ...)\nIf the header above contains a line with "
              "'inDegrees', this indicates whether rotational values are in degrees (yes) or radians (no).\n\n"
              "endheader");
  for (const char* junk : {"\t346.00000", "\t96.00000", "\t155.00000", "\t-502.00000"})
    for (std::size_t at = mot.find(junk); at != std::string::npos; at = mot.find(junk, at + 4))
      mot.replace(at, std::string(junk).size(), "\tnan");
  ASSERT_EQ(mot.find("346.0"), std::string::npos);
  TrialOptions o = Synthetic(d, w);
  o.grf_path = d.Write("storage.mot", mot);
  const Trial t = LoadTrial(o);
  EXPECT_NEAR(t.grf_mass_estimate_kg, plain.grf_mass_estimate_kg, 1e-9);
  EXPECT_EQ(t.events.size(), plain.events.size());
  bool described = false;
  for (const std::string& n : t.notes) described = described || n.find("Units are S.I. units") != std::string::npos;
  EXPECT_TRUE(described);
  // nan in a loaded centre of pressure: line 8 + k for row k (7 header lines, the labels on line 7... as written).
  std::string loaded = w.Mot();
  const std::size_t row = loaded.find("\n0.1000\t");  // right foot in stance at 0.1 s
  ASSERT_NE(row, std::string::npos);
  std::size_t f = row + 1;
  for (int tab = 0; tab < 4; ++tab) f = loaded.find('\t', f) + 1;  // ground_force_r_px
  loaded.replace(f, loaded.find('\t', f) - f, "nan");
  o.grf_path = d.Write("loaded.mot", loaded);
  const std::string msg = ErrorOf(o);
  EXPECT_THAT(msg, HasSubstr("column 'ground_force_r_px': nan where it is used (a centre of pressure under 700"));
}

TEST(LoadTrialErrors, NonUniformSampling) {
  // Frame 51 (line 57) labelled 0.5040 s instead of 0.5000 s: 40 % of a step off the 100 Hz grid.
  TempDir d;
  std::string trc = SyntheticWalk{}.Trc();
  const std::string row = "\n51\t0.5000\t";
  ASSERT_NE(trc.find(row), std::string::npos);
  trc.replace(trc.find(row), row.size(), "\n51\t0.5040\t");
  TrialOptions o;
  o.markers_path = d.Write("jitter.trc", trc);
  o.use_manifest = false;
  const std::string msg = ErrorOf(o);
  EXPECT_THAT(msg, HasSubstr("jitter.trc:57: marker sampling is not uniform"));
}

TEST(LoadTrialErrors, GrfNotCoveringTheMarkers) {
  TempDir d;
  SyntheticWalk w;
  w.grf_end_s = 1.5;
  const std::string msg = ErrorOf(Synthetic(d, w));
  EXPECT_THAT(msg, HasSubstr("GRF spans 0.0000-1.5000 s but the markers"));
  EXPECT_THAT(msg, HasSubstr("span 0.0000-2.0000 s"));
}

TEST(LoadTrialErrors, MissingGrfColumns) {
  TempDir d;
  SyntheticWalk w;
  std::string mot = w.Mot();
  const std::string col = "ground_force_l_pz";
  mot.replace(mot.find(col), col.size(), "ground_force_l_qz");
  TrialOptions o = Synthetic(d, w);
  o.grf_path = d.Write("cols.mot", mot);
  const std::string msg = ErrorOf(o);
  EXPECT_THAT(msg, HasSubstr("cols.mot: ground force channel 'ground_force_l_'"));
  EXPECT_THAT(msg, HasSubstr("missing column(s) ground_force_l_pz"));
}

TEST(LoadTrialErrors, NeitherTreadmillNorOverground) {
  // Pelvis at 0.6 m/s and stance feet sliding back at 0.6 m/s: the data cannot say which frame it is.
  TempDir d;
  SyntheticWalk w;
  w.lab_drift_mps = 0.6;
  const std::string msg = ErrorOf(Synthetic(d, w));
  EXPECT_THAT(msg, HasSubstr("cannot tell a treadmill trial from an overground one"));
  TrialOptions o = Synthetic(d, w);
  o.treadmill = false;
  EXPECT_NO_THROW(LoadTrial(o));
}

TEST(LoadTrialErrors, NoMassAnywhere) {
  TempDir d;
  EXPECT_THAT(ErrorOf(Synthetic(d, SyntheticWalk{}, false)), HasSubstr("no subject mass"));
}

// ---- synthetic walker --------------------------------------------------------------------------

TEST(LoadTrialSynthetic, OvergroundKnownAnswers) {
  TempDir d;
  const SyntheticWalk w;
  const Trial t = LoadTrial(Synthetic(d, w));
  EXPECT_FALSE(t.treadmill);
  EXPECT_EQ(t.treadmill_source, "auto");
  EXPECT_EQ(t.speed_source, "pelvis");
  EXPECT_NEAR(t.walking_speed_mps, 1.2, 1e-6);
  ASSERT_EQ(t.right.size(), 2001u);
  EXPECT_DOUBLE_EQ(t.right.t_s[1], 0.001);
  // Treadmill frame: mid-stance feet slide back at the walking speed, x_tm = x_lab - v t.
  EXPECT_NEAR(t.right.vx_mps[Index(t.right, 1.3)], -1.2, 0.02);
  EXPECT_NEAR(t.left.vx_mps[Index(t.left, 0.8)], -1.2, 0.02);
  EXPECT_NEAR(t.right.x_m[Index(t.right, 1.3)], 0.5 + 1.2 + 0.1 - 1.2 * 1.3, 2e-3);
  EXPECT_NEAR(t.right.z_m[Index(t.right, 1.3)], 0.04, 1e-3);
  // GRF events at the known times.
  for (const auto& [foot, kind, time] : {std::tuple<char, GaitEvent::Kind, double>{'R', GaitEvent::Kind::kHeelStrike, 1.0},
                                         {'R', GaitEvent::Kind::kToeOff, 0.6}, {'R', GaitEvent::Kind::kToeOff, 1.6},
                                         {'L', GaitEvent::Kind::kHeelStrike, 0.5}, {'L', GaitEvent::Kind::kHeelStrike, 1.5},
                                         {'L', GaitEvent::Kind::kToeOff, 0.1}, {'L', GaitEvent::Kind::kToeOff, 1.1}}) {
    const GaitEvent* e = Nearest(t.events, foot, kind, time);
    ASSERT_NE(e, nullptr);
    EXPECT_NEAR(e->t_s, time, 2e-3) << foot << " " << time;
    EXPECT_EQ(e->source, "grf");
  }
  // The right foot strikes at t = 0 (its ramped GRF passes 20 N at 0.001 s) and again at the last
  // sample, t = 2.0 s, where its GRF is still 0: that last stance is not reported.
  EXPECT_EQ(t.events.size(), 8u);
  EXPECT_NEAR(Nearest(t.events, 'R', GaitEvent::Kind::kHeelStrike, 0.0)->t_s, 0.0, 2e-3);
  for (const GaitEvent& e : t.events) EXPECT_LT(e.t_s, 1.9);
  EXPECT_TRUE(std::is_sorted(t.events.begin(), t.events.end(),
                             [](const GaitEvent& a, const GaitEvent& b) { return a.t_s < b.t_s; }));
  EXPECT_EQ(t.right.stance[Index(t.right, 0.3)], 1);
  EXPECT_EQ(t.right.stance[Index(t.right, 0.8)], 0);
  EXPECT_NEAR(t.right.grf_z_N[Index(t.right, 0.3)], 700, 1.0);
  EXPECT_NEAR(t.right.grf_z_N[Index(t.right, 0.8)], 0, 1.0);
  // Mass: mean total vertical GRF over the whole cycle 0.5-1.5 s = 2 feet x 700 N x (0.6 s - 0.04 s of
  // ramps) = 784 N.
  EXPECT_EQ(t.mass_source, "grf-estimate");
  EXPECT_EQ(t.grf_mass_window, "whole gait cycles");
  EXPECT_NEAR(t.subject_mass_kg, 784.0 / kGravity_mps2, 0.005 * 784.0 / kGravity_mps2);
  for (const GrfChannelUse& c : t.grf_channels) EXPECT_EQ(c.rule, "name: side token");
  // The kinematic detector agrees with the plates here too.
  const GaitEvent* k = Nearest(t.kinematic_events, 'L', GaitEvent::Kind::kHeelStrike, 1.5);
  ASSERT_NE(k, nullptr);
  EXPECT_NEAR(k->t_s, 1.5, 0.04);
}

TEST(LoadTrialSynthetic, TreadmillDetectedAndSpeedFromStanceFoot) {
  TempDir d;
  SyntheticWalk w;
  w.treadmill = true;
  const Trial t = LoadTrial(Synthetic(d, w));
  EXPECT_TRUE(t.treadmill);
  EXPECT_EQ(t.treadmill_source, "auto");
  EXPECT_EQ(t.speed_source, "stance-foot");
  EXPECT_NEAR(t.walking_speed_mps, 1.2, 0.012);
  EXPECT_NEAR(t.pelvis_speed_mps, 0.0, 1e-6);
  // The lab frame is the treadmill frame: the same foot track as the overground version.
  SyntheticWalk og;
  const Trial o = LoadTrial(Synthetic(d, og));
  for (double ts : {0.3, 0.9, 1.3, 1.8}) {
    // (the files are written to 0.001 mm, so the two differ by rounding only)
    EXPECT_NEAR(t.right.x_m[Index(t.right, ts)], o.right.x_m[Index(o.right, ts)], 1e-5) << ts;
    EXPECT_NEAR(t.left.vx_mps[Index(t.left, ts)], o.left.vx_mps[Index(o.left, ts)], 1e-3) << ts;
  }
}

TEST(LoadTrialSynthetic, OptionsOverride) {
  TempDir d;
  TrialOptions opt = Synthetic(d, SyntheticWalk{});
  opt.speed_mps = 1.0;
  opt.treadmill = false;
  opt.subject_mass_kg = 70.0;
  const Trial t = LoadTrial(opt);
  EXPECT_EQ(t.speed_source, "cli");
  EXPECT_DOUBLE_EQ(t.walking_speed_mps, 1.0);
  EXPECT_EQ(t.treadmill_source, "cli");
  EXPECT_EQ(t.mass_source, "cli");
  EXPECT_DOUBLE_EQ(t.subject_mass_kg, 70.0);
  // x_tm = x_lab - 1.0 t: a stance foot now slides back at 1.0 m/s.
  EXPECT_NEAR(t.right.vx_mps[Index(t.right, 1.3)], -1.0, 0.02);
}

TEST(LoadTrialSynthetic, StanceWithoutPlateComesFromKinematics) {
  TempDir d;
  SyntheticWalk w;
  w.left_plate_off_first_stance = true;  // left stance 0.5-1.1 s has no plate
  const Trial t = LoadTrial(Synthetic(d, w));
  const GaitEvent* hs = Nearest(t.events, 'L', GaitEvent::Kind::kHeelStrike, 0.5);
  const GaitEvent* to = Nearest(t.events, 'L', GaitEvent::Kind::kToeOff, 1.1);
  ASSERT_TRUE(hs && to);
  EXPECT_EQ(hs->source, "kinematics");
  EXPECT_EQ(to->source, "kinematics");
  EXPECT_NEAR(hs->t_s, 0.5, 0.04);
  EXPECT_NEAR(to->t_s, 1.1, 0.04);
  EXPECT_EQ(Nearest(t.events, 'L', GaitEvent::Kind::kHeelStrike, 1.5)->source, "grf");
  EXPECT_EQ(t.left.grf_valid[Index(t.left, 0.8)], 0);
  EXPECT_EQ(t.left.stance[Index(t.left, 0.8)], 1);
  EXPECT_EQ(t.left.grf_valid[Index(t.left, 1.3)], 1);  // swing: zero force is the truth
  EXPECT_EQ(t.right.grf_valid[Index(t.right, 0.8)], 1);
  // No whole cycle has every stance foot on a plate (left 0.5-1.1 is off): the mass comes from the one
  // whole step before it, right strike 0.0 s to left strike 0.5 s.
  EXPECT_EQ(t.grf_mass_window, "whole steps");
  EXPECT_NEAR(t.grf_mass_window_begin_s, 0.0, 0.01);
  EXPECT_LE(t.grf_mass_window_end_s, hs->t_s);
}

TEST(LoadTrialSynthetic, WithoutGrfEverythingIsKinematic) {
  TempDir d;
  TrialOptions o = Synthetic(d, SyntheticWalk{}, false);
  o.subject_mass_kg = 80;
  const Trial t = LoadTrial(o);
  EXPECT_FALSE(t.events.empty());
  for (const GaitEvent& e : t.events) EXPECT_EQ(e.source, "kinematics");
  EXPECT_TRUE(std::all_of(t.right.grf_valid.begin(), t.right.grf_valid.end(), [](auto v) { return v == 0; }));
  EXPECT_NEAR(Nearest(t.events, 'R', GaitEvent::Kind::kHeelStrike, 1.0)->t_s, 1.0, 0.04);
}

TEST(LoadTrialSynthetic, CopMapsNumberedChannels) {
  TempDir d;
  SyntheticWalk w;
  w.right_prefix = "ground_force_2_";  // numbered channels, right is the second one
  w.left_prefix = "ground_force_1_";
  const Trial t = LoadTrial(Synthetic(d, w));
  ASSERT_EQ(t.grf_channels.size(), 2u);
  for (const GrfChannelUse& c : t.grf_channels) {
    EXPECT_EQ(c.rule, "COP");
    EXPECT_EQ(c.foot, c.prefix == "ground_force_2_" ? 'R' : 'L');
  }
}

// ---- the shipped trials ----------------------------------------------------------------------

struct Shipped {
  const char* markers;
  const char* grf;
  double speed_mps;   // SOURCE.md
  double mass_kg;     // SOURCE.md
  bool treadmill;
};
const Shipped kSubject01{"opensim_gait2392_subject01/subject01_walk1.trc",
                         "opensim_gait2392_subject01/subject01_walk1_grf.mot", 1.127, 72.6, true};
const Shipped kRajagopal{"opensim_rajagopal2016_walk/motion_capture_walk.trc", "opensim_rajagopal2016_walk/grf_walk.mot",
                         1.258, 85.07, false};
const Shipped kSubject4{"addbiomech_subject4/walking1.trc", "addbiomech_subject4/walking1_grf.mot", 1.273, 62.6, false};

Trial Load(const Shipped& s, bool manifest = true) {
  TrialOptions o;
  o.markers_path = DataPath(s.markers);
  o.grf_path = DataPath(s.grf);
  o.use_manifest = manifest;
  return LoadTrial(o);
}

const GrfChannelUse* Channel(const Trial& t, const std::string& prefix) {
  for (const GrfChannelUse& c : t.grf_channels)
    if (c.prefix == prefix) return &c;
  return nullptr;
}

TEST(ShippedTrials, SpeedFrameAndMassFromTheManifest) {
  for (const Shipped* s : {&kSubject01, &kRajagopal, &kSubject4}) {
    SCOPED_TRACE(s->markers);
    const Trial t = Load(*s);
    EXPECT_EQ(t.mass_source, "manifest");
    EXPECT_NEAR(t.subject_mass_kg, s->mass_kg, 1e-9);
    EXPECT_EQ(t.treadmill, s->treadmill);
    EXPECT_EQ(t.treadmill_source, "manifest");
    EXPECT_EQ(t.speed_source, s->treadmill ? "stance-foot" : "pelvis");
    EXPECT_NEAR(t.walking_speed_mps, s->speed_mps, 0.03 * s->speed_mps);
    // The estimate from the GRF agrees with SOURCE.md's mass within 3 %.
    EXPECT_NEAR(t.grf_mass_estimate_kg, s->mass_kg, 0.03 * s->mass_kg);
    EXPECT_DOUBLE_EQ(t.sample_rate_hz, 1000.0);
    EXPECT_EQ(t.right.size(), static_cast<std::size_t>(std::lround(t.duration_s * 1000)) + 1);
  }
}

TEST(ShippedTrials, WithoutTheManifestTheDataDecide) {
  for (const Shipped* s : {&kSubject01, &kRajagopal, &kSubject4}) {
    SCOPED_TRACE(s->markers);
    const Trial t = Load(*s, false);
    EXPECT_EQ(t.treadmill_source, "auto");
    EXPECT_EQ(t.treadmill, s->treadmill);
    EXPECT_EQ(t.mass_source, "grf-estimate");
    EXPECT_NEAR(t.subject_mass_kg, s->mass_kg, 0.03 * s->mass_kg);
    EXPECT_NEAR(t.walking_speed_mps, s->speed_mps, 0.03 * s->speed_mps);
  }
}

TEST(ShippedTrials, GrfChannelMapping) {
  const Trial s1 = Load(kSubject01);
  ASSERT_TRUE(Channel(s1, "ground_force_") && Channel(s1, "1_ground_force_"));
  EXPECT_EQ(Channel(s1, "ground_force_")->foot, 'R');  // SOURCE.md: unprefixed = right (calcn_r)
  EXPECT_EQ(Channel(s1, "1_ground_force_")->foot, 'L');
  EXPECT_EQ(Channel(s1, "ground_force_")->rule, "name: OpenSim numbering");

  const Trial raj = Load(kRajagopal);
  ASSERT_TRUE(Channel(raj, "ground_force_r_") && Channel(raj, "ground_force_l_"));
  EXPECT_EQ(Channel(raj, "ground_force_r_")->foot, 'R');
  EXPECT_EQ(Channel(raj, "ground_force_l_")->foot, 'L');
  EXPECT_EQ(Channel(raj, "ground_force_l_")->rule, "name: side token");

  const Trial s4 = Load(kSubject4);
  const GrfChannelUse* c1 = Channel(s4, "ground_force_1_");
  const GrfChannelUse* c2 = Channel(s4, "ground_force_2_");
  ASSERT_TRUE(c1 && c2);
  EXPECT_EQ(c1->foot, 'R');  // SOURCE.md: _1_ is the right foot, _2_ the left
  EXPECT_EQ(c2->foot, 'L');
  EXPECT_EQ(c1->rule, "COP");
  EXPECT_EQ(c2->rule, "COP");
  // SOURCE.md: ~0.045 m to the matching foot, ~0.45 m to the other (it measured to a point, we to the
  // heel-toe segment, so ours is smaller on the matching side).
  EXPECT_LT(c1->cop_to_right_m, 0.06);
  EXPECT_GT(c1->cop_to_left_m, 0.3);
  EXPECT_LT(c2->cop_to_left_m, 0.06);
  EXPECT_GT(c2->cop_to_right_m, 0.3);
  // Every name-mapped channel agrees with its COP too.
  for (const Trial* t : {&s1, &raj})
    for (const GrfChannelUse& c : t->grf_channels)
      EXPECT_LT(c.foot == 'R' ? c.cop_to_right_m : c.cop_to_left_m, 0.06) << c.prefix;
}

TEST(ShippedTrials, Subject01HeelStrikesAndCoverage) {
  const Trial t = Load(kSubject01);
  // SOURCE.md: right heel strikes 0.618 and 1.853 s, left 1.247 and 2.460 s (GRF onset above 20 N).
  for (const auto& [foot, time] : {std::pair<char, double>{'R', 0.618}, {'R', 1.853}, {'L', 1.247}, {'L', 2.460}}) {
    const GaitEvent* e = Nearest(t.events, foot, GaitEvent::Kind::kHeelStrike, time);
    ASSERT_NE(e, nullptr);
    EXPECT_NEAR(e->t_s, time, 0.020) << foot << " " << time;
    EXPECT_EQ(e->source, "grf");
  }
  std::size_t hs = 0;
  for (const GaitEvent& e : t.events) hs += e.kind == GaitEvent::Kind::kHeelStrike ? 1 : 0;
  EXPECT_EQ(hs, 4u);
  // GRF covers the whole trial for both feet.
  for (const FootTrack* f : {&t.right, &t.left})
    EXPECT_TRUE(std::all_of(f->grf_valid.begin(), f->grf_valid.end(), [](auto v) { return v == 1; }));
}

TEST(ShippedTrials, RajagopalPlatelessStretchesFromKinematics) {
  const Trial t = Load(kRajagopal);
  // SOURCE.md: heel strikes on plates R 0.268, L 0.837, R 1.412 s.
  for (const auto& [foot, time] : {std::pair<char, double>{'R', 0.268}, {'L', 0.837}, {'R', 1.412}}) {
    const GaitEvent* e = Nearest(t.events, foot, GaitEvent::Kind::kHeelStrike, time);
    ASSERT_NE(e, nullptr);
    EXPECT_NEAR(e->t_s, time, 0.020);
    EXPECT_EQ(e->source, "grf");
  }
  // Before 0.268 s the left foot is on the floor with GRF = 0: its toe-off comes from kinematics;
  // the left stance from about 1.98 s is off the plates: its heel strike too.
  const GaitEvent* to = Nearest(t.events, 'L', GaitEvent::Kind::kToeOff, 0.4);
  ASSERT_NE(to, nullptr);
  EXPECT_EQ(to->source, "kinematics");
  EXPECT_GT(to->t_s, 0.268);
  EXPECT_LT(to->t_s, 0.6);
  const GaitEvent* hs = Nearest(t.events, 'L', GaitEvent::Kind::kHeelStrike, 1.98);
  ASSERT_NE(hs, nullptr);
  EXPECT_EQ(hs->source, "kinematics");
  EXPECT_NEAR(hs->t_s, 1.98, 0.05);
  EXPECT_EQ(t.left.grf_valid[Index(t.left, 0.1)], 0);
  EXPECT_EQ(t.left.stance[Index(t.left, 0.1)], 1);
  EXPECT_EQ(t.left.grf_valid[Index(t.left, 2.2)], 0);
  EXPECT_EQ(t.left.grf_valid[Index(t.left, 1.2)], 1);
  EXPECT_EQ(t.right.grf_valid[Index(t.right, 0.1)], 1);  // right foot in swing before 0.268 s
  // COP junk where F = 0 did not leak into the force: zero GRF where the foot is in swing.
  EXPECT_NEAR(t.right.grf_z_N[Index(t.right, 1.2)], 0.0, 1.0);
  // The mass window is SOURCE.md's stride (0.837-1.981 s).
  EXPECT_EQ(t.grf_mass_window, "whole gait cycles");
  EXPECT_NEAR(t.grf_mass_window_begin_s, 0.837, 0.02);
  EXPECT_NEAR(t.grf_mass_window_end_s, 1.981, 0.03);
}

TEST(ShippedTrials, Subject4Events) {
  const Trial t = Load(kSubject4);
  // SOURCE.md: right in contact 0.00-0.68 s and from 1.07 s, left 0.54-1.20 s.
  for (const auto& [foot, kind, time] :
       {std::tuple<char, GaitEvent::Kind, double>{'R', GaitEvent::Kind::kToeOff, 0.68},
        {'R', GaitEvent::Kind::kHeelStrike, 1.07}, {'L', GaitEvent::Kind::kHeelStrike, 0.54},
        {'L', GaitEvent::Kind::kToeOff, 1.20}}) {
    const GaitEvent* e = Nearest(t.events, foot, kind, time);
    ASSERT_NE(e, nullptr);
    EXPECT_NEAR(e->t_s, time, 0.020) << foot << " " << time;
    EXPECT_EQ(e->source, "grf");
  }
  // At t = 0 the right plate carries only ~210 N of the subject's ~614 N weight and is rising
  // (early stance), so the left foot is still on the floor, on no plate: a kinematic toe-off early on.
  const GaitEvent& first_left = *std::find_if(t.events.begin(), t.events.end(), [](const GaitEvent& e) { return e.foot == 'L'; });
  EXPECT_EQ(first_left.kind, GaitEvent::Kind::kToeOff);
  EXPECT_EQ(first_left.source, "kinematics");
  EXPECT_LT(first_left.t_s, 0.15);
}

TEST(ShippedTrials, KinematicDetectorAgreesWithThePlates) {
  // Where plates exist, the kinematic detector (used where they do not) is checked against them:
  // heel strikes within 30 ms, toe-offs within 50 ms, on all three trials (18 plate events).
  int checked = 0;
  for (const Shipped* s : {&kSubject01, &kRajagopal, &kSubject4}) {
    const Trial t = Load(*s);
    for (const GaitEvent& e : t.events) {
      if (e.source != "grf") continue;
      const GaitEvent* k = Nearest(t.kinematic_events, e.foot, e.kind, e.t_s);
      ASSERT_NE(k, nullptr);
      EXPECT_NEAR(k->t_s, e.t_s, e.kind == GaitEvent::Kind::kHeelStrike ? 0.030 : 0.050)
          << s->markers << " " << e.foot << " " << e.t_s;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 18);
}

TEST(ShippedTrials, NotesSayWhatWasDecided) {
  const Trial t = Load(kSubject4);
  EXPECT_THAT(t.filter, HasSubstr("4th-order Butterworth"));
  EXPECT_THAT(t.filter, HasSubstr("6.00 Hz"));
  EXPECT_THAT(t.filter, HasSubstr("30.0 Hz"));
  bool cop_note = false, gap_note = false;
  for (const std::string& n : t.notes) {
    cop_note = cop_note || (n.find("ground_force_1_") != std::string::npos && n.find("'COP'") != std::string::npos);
    gap_note = gap_note || n.find("r_thigh5 (121)") != std::string::npos;
  }
  EXPECT_TRUE(cop_note);
  EXPECT_TRUE(gap_note);
}

}  // namespace
}  // namespace forcebot::mocap
