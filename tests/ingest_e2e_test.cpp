// End-to-end: the ingest and the sizing on trials as other labs have them, made in the test from the
// shipped trials (nothing big shipped): a trial walking along lab Z (rotated by 90 deg) and at 45 deg,
// and one that walks, turns around and walks back (the trial spliced with its own 180-deg turned copy).
// The reference is the same trial along lab X, written through the same writer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "control/common/input_error.hpp"
#include "design/mocap/mot.hpp"
#include "design/mocap/trc.hpp"
#include "design/size_run/population.hpp"
#include "design/size_run/size_job.hpp"

namespace fs = std::filesystem;
using namespace forcebot;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_ingest_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// Horizontal map of a lab point: rotation by `deg` about +Y (lab up), then a shift.
struct Turn {
  double deg = 0, dx = 0, dz = 0;
  void Apply(double& x, double& z) const {
    const double c = std::cos(deg * kPi / 180), s = std::sin(deg * kPi / 180);
    const double xr = c * x - s * z, zr = s * x + c * z;
    x = xr + dx;
    z = zr + dz;
  }
};

void WriteTrc(const mocap::TrcData& d, const std::string& path) {
  std::ofstream f(path);
  f << "PathFileType\t4\t(X/Y/Z)\t" << path << "\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n";
  f << d.data_rate_hz << "\t" << d.data_rate_hz << "\t" << d.frames() << "\t" << d.markers.size() << "\tm\nFrame#\tTime";
  for (const auto& m : d.markers) f << "\t" << m.name << "\t\t";
  f << "\n\t";
  for (std::size_t i = 0; i < d.markers.size(); ++i) f << "\tX" << i + 1 << "\tY" << i + 1 << "\tZ" << i + 1;
  f << "\n\n";
  char b[64];
  for (std::size_t k = 0; k < d.frames(); ++k) {
    f << k + 1;
    std::snprintf(b, sizeof b, "\t%.6f", d.t_s[k]);
    f << b;
    for (const auto& m : d.markers) {
      std::snprintf(b, sizeof b, "\t%.6f\t%.6f\t%.6f", m.x_m[k], m.y_m[k], m.z_m[k]);
      f << b;
    }
    f << "\n";
  }
}

void WriteMot(const mocap::MotData& d, const std::string& path) {
  std::ofstream f(path);
  f << "grf\nversion=1\nnRows=" << d.rows() << "\nnColumns=" << d.labels.size() << "\ninDegrees=no\nendheader\n";
  for (std::size_t c = 0; c < d.labels.size(); ++c) f << (c ? "\t" : "") << d.labels[c];
  f << "\n";
  char b[64];
  for (std::size_t k = 0; k < d.rows(); ++k) {
    for (std::size_t c = 0; c < d.labels.size(); ++c) {
      std::snprintf(b, sizeof b, c ? "\t%.6f" : "%.6f", d.columns[c][k]);
      f << b;
    }
    f << "\n";
  }
}

// Turns the markers and every GRF channel (force and COP in the horizontal plane) of a trial.
void TurnTrial(mocap::TrcData& trc, mocap::MotData& mot, const Turn& t, std::size_t first_frame = 0,
               std::size_t first_row = 0) {
  for (auto& m : trc.markers)
    for (std::size_t k = first_frame; k < trc.frames(); ++k) t.Apply(m.x_m[k], m.z_m[k]);
  for (std::size_t c = 0; c < mot.labels.size(); ++c) {
    const std::string& l = mot.labels[c];
    const bool force = l.size() > 2 && l.compare(l.size() - 2, 2, "vx") == 0;
    const bool cop = l.size() > 2 && l.compare(l.size() - 2, 2, "px") == 0;
    if (!force && !cop) continue;
    const std::size_t cz = static_cast<std::size_t>(mot.FindColumn(l.substr(0, l.size() - 1) + "z"));
    Turn r = t;
    if (force) r.dx = r.dz = 0;  // a force turns, it does not move
    for (std::size_t k = first_row; k < mot.rows(); ++k) r.Apply(mot.columns[c][k], mot.columns[cz][k]);
  }
}

struct Files {
  std::string trc, grf;
  double mass_kg;
};

const Files kRajagopal{"data/mocap/opensim_rajagopal2016_walk/motion_capture_walk.trc",
                       "data/mocap/opensim_rajagopal2016_walk/grf_walk.mot", 85.07};
const Files kSubject01{"data/mocap/opensim_gait2392_subject01/subject01_walk1.trc",
                       "data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot", 72.6};

sizing::SizeOptions Options(const std::string& trc, const std::string& grf, double mass, const std::string& out) {
  sizing::SizeOptions o;
  o.trial.markers_path = trc;
  o.trial.grf_path = grf;
  o.trial.subject_mass_kg = mass;
  o.trial.use_manifest = false;  // decide everything from the data, as for another lab's files
  o.profile_path = kRoot + "/data/rig/forcebot.yaml";
  o.catalog_dir = kRoot + "/data/catalog";
  o.out_dir = out;
  return o;
}

sizing::SizeResult SizeTurned(const Files& f, const Turn& t, const std::string& dir, const std::string& name) {
  mocap::TrcData trc = mocap::ReadTrc(kRoot + "/" + f.trc);
  mocap::MotData mot = mocap::ReadMot(kRoot + "/" + f.grf);
  TurnTrial(trc, mot, t);
  WriteTrc(trc, dir + "/" + name + ".trc");
  WriteMot(mot, dir + "/" + name + ".mot");
  return sizing::RunSizing(Options(dir + "/" + name + ".trc", dir + "/" + name + ".mot", f.mass_kg, dir + "/out"));
}

void ExpectSameSizing(const sizing::SizeResult& a, const sizing::SizeResult& b, double rel) {
  EXPECT_NEAR(a.trial.walking_speed_mps, b.trial.walking_speed_mps, rel * a.trial.walking_speed_mps);
  for (const auto& [ax, bx] : {std::pair{&a.x, &b.x}, std::pair{&a.z, &b.z}}) {
    // The same selection, or none in both (the stage limits may refuse every candidate); the demand
    // figures compared on the selection, else on the top-ranked candidate.
    EXPECT_EQ(ax->selected == nullptr, bx->selected == nullptr) << ax->axis;
    const sizing::Candidate& ca = ax->selected ? *ax->selected : ax->sweep.front();
    const sizing::Candidate& cb = bx->selected ? *bx->selected : bx->sweep.front();
    EXPECT_EQ(ca.motor, cb.motor) << ax->axis;
    EXPECT_EQ(ca.gear_ratio, cb.gear_ratio) << ax->axis;
    const auto& fa = ca.figures;
    const auto& fb = cb.figures;
    EXPECT_NEAR(fa.peak_out_torque_Nm, fb.peak_out_torque_Nm, rel * fa.peak_out_torque_Nm) << ax->axis;
    EXPECT_NEAR(fa.rms_out_torque_Nm, fb.rms_out_torque_Nm, rel * fa.rms_out_torque_Nm) << ax->axis;
    EXPECT_NEAR(fa.peak_out_speed_rpm, fb.peak_out_speed_rpm, rel * fa.peak_out_speed_rpm) << ax->axis;
  }
}

class AlongLabZ : public ::testing::TestWithParam<Files> {};

// Walking along lab +Z (overground: heading from the pelvis path; treadmill: from the foot axes) gives
// the figures of the same trial along lab X, to rounding: the heading snaps to the lab axis.
TEST_P(AlongLabZ, SameFiguresAsAlongLabX) {
  const std::string dir = TempDir("z" + std::to_string(GetParam().mass_kg));
  const sizing::SizeResult along_x = SizeTurned(GetParam(), {}, dir, "x");
  const sizing::SizeResult along_z = SizeTurned(GetParam(), {90, 0.3, -0.2}, dir, "z");
  EXPECT_NEAR(along_z.trial.heading_deg, 90.0, 1e-9);
  EXPECT_TRUE(along_z.trial.heading_snapped);
  ExpectSameSizing(along_x, along_z, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shipped, AlongLabZ, ::testing::Values(kRajagopal, kSubject01),
                         [](const ::testing::TestParamInfo<Files>& p) {
                           return p.param.mass_kg == kRajagopal.mass_kg ? std::string("rajagopal")
                                                                           : std::string("subject01");
                         });

// At 45 deg no lab axis is near: the walking frame is the estimated heading itself, whose error (the
// trial's own 0.4 deg off lab X) changes the figures by well under 1 %.
TEST(Ingest, DiagonalWalkGivesTheSameFigures) {
  const std::string dir = TempDir("diag");
  const sizing::SizeResult along_x = SizeTurned(kRajagopal, {}, dir, "x");
  const sizing::SizeResult diag = SizeTurned(kRajagopal, {45, 0, 0}, dir, "d");
  EXPECT_FALSE(diag.trial.heading_snapped);
  EXPECT_NEAR(diag.trial.heading_deg, 45.0, 2.0);
  ExpectSameSizing(along_x, diag, 0.01);
}

// The Rajagopal trial, then the same trial turned by 180 deg about where the pelvis ends (S2 marker): walk along
// +X, turn around on the spot, walk back along -X. Writes DIR/turn.trc and DIR/turn.mot; returns the first
// half's last marker time.
double WriteTurnTrial(const std::string& dir) {
  mocap::TrcData a = mocap::ReadTrc(kRoot + "/" + kRajagopal.trc);
  mocap::MotData g = mocap::ReadMot(kRoot + "/" + kRajagopal.grf);
  const std::size_t n = a.frames(), rows = g.rows();
  const double dt = a.t_s[1] - a.t_s[0], dtg = g.time()[1] - g.time()[0];
  const mocap::TrcMarker& s2 = a.Marker("S2");
  const Turn back{180, s2.x_m[n - 1] + s2.x_m[0], s2.z_m[n - 1] + s2.z_m[0]};
  mocap::TrcData spliced = a;
  for (std::size_t k = 0; k < n; ++k) spliced.t_s.push_back(a.t_s[n - 1] + dt * static_cast<double>(k + 1));
  for (auto& m : spliced.markers) {
    const mocap::TrcMarker& o = a.Marker(m.name);
    m.x_m.insert(m.x_m.end(), o.x_m.begin(), o.x_m.end());
    m.y_m.insert(m.y_m.end(), o.y_m.begin(), o.y_m.end());
    m.z_m.insert(m.z_m.end(), o.z_m.begin(), o.z_m.end());
  }
  mocap::MotData gs = g;
  const double t_shift = spliced.t_s[n] - g.time()[0];
  for (std::size_t k = 0; k < rows; ++k) {
    // Rows of the second half start one GRF sample after the last marker time of the first half.
    const double t = g.time()[k] + t_shift;
    if (t <= gs.time().back() + 0.5 * dtg) continue;
    for (std::size_t c = 0; c < gs.columns.size(); ++c) gs.columns[c].push_back(c == 0 ? t : g.columns[c][k]);
    gs.line_of_row.push_back(0);
  }
  TurnTrial(spliced, gs, back, n, rows);
  WriteTrc(spliced, dir + "/turn.trc");
  WriteMot(gs, dir + "/turn.mot");
  return a.t_s[n - 1];
}

// Walk along +X, turn around on the spot, walk back along -X: two straight steady stretches, the turn
// left out and listed, the longer stretch analysed in its own walking frame.
TEST(Ingest, TurningTrialIsSplitIntoStraightSegments) {
  const std::string dir = TempDir("turn");
  const double splice_s = WriteTurnTrial(dir);
  const sizing::SizeResult r =
      sizing::RunSizing(Options(dir + "/turn.trc", dir + "/turn.mot", kRajagopal.mass_kg, dir + "/out"));
  const mocap::Trial& t = r.trial;
  int straight = 0;
  bool forward = false, backward = false, left_out = false;
  for (const mocap::WalkStretch& s : t.stretches) {
    if (s.kind == "straight steady walking") {
      ++straight;
      forward = forward || std::fabs(s.heading_deg) < 5;
      backward = backward || std::fabs(std::fabs(s.heading_deg) - 180) < 5;
      EXPECT_NEAR(s.speed_mps, 1.258, 0.1);
    } else {
      left_out = true;
      // The turn happens at the splice: what is left out surrounds it.
      EXPECT_LT(s.begin_s, splice_s + 0.6);
    }
  }
  EXPECT_EQ(straight, 2);
  EXPECT_TRUE(forward && backward && left_out);
  ASSERT_GE(t.used_stretch, 0);
  EXPECT_GE(t.duration_s, 1.5);  // most of one walk: at least a whole gait cycle (1.14 s)
  EXPECT_NEAR(t.walking_speed_mps, 1.258, 0.04);
  EXPECT_FALSE(r.x.sweep.empty() || r.z.sweep.empty());
}

// Each straight steady segment sized as its own case (`size --segments all`), and the envelope over all of them:
// the walk back is the walk out turned around, so the two segments' demands agree to a few per cent, and the
// envelope's worst case is the larger of the two. A segment that does not exist is an error naming the count.
TEST(Ingest, EverySegmentSizedAndTheEnvelopeOverAll) {
  const std::string dir = TempDir("segments");
  WriteTurnTrial(dir);
  sizing::SizeOptions base = Options(dir + "/turn.trc", dir + "/turn.mot", kRajagopal.mass_kg, dir + "/out");
  const sizing::PopulationPlan plan = sizing::PlanSegments(base);
  ASSERT_EQ(plan.cases.size(), 2u);
  EXPECT_EQ(plan.cases[0].name, "turn_90kg_seg0");
  EXPECT_EQ(plan.cases[1].options.trial.segment, 1);
  const std::vector<std::string> dirs = sizing::RunPopulation(plan, 2);
  const sizing::Envelope env = sizing::AggregateSizings(dirs, 95, sizing::LoadCatalogDir(kRoot + "/data/catalog"));
  ASSERT_EQ(env.cases.size(), 2u);
  for (const sizing::AxisEnvelope* a : {&env.x, &env.z}) {
    const sizing::EnvelopeFigure& peak = a->figures.front();  // peak torque at the gearbox output
    ASSERT_EQ(peak.values.size(), 2u);
    EXPECT_NEAR(peak.values[0], peak.values[1], 0.05 * peak.values[0]) << a->axis;
    EXPECT_DOUBLE_EQ(peak.worst, std::max(peak.values[0], peak.values[1])) << a->axis;
  }
  // The segments are the two walks, in time order, in their own walking frames.
  mocap::TrialOptions o = base.trial;
  o.segment = 0;
  const mocap::Trial out = mocap::LoadTrial(o);
  o.segment = 1;
  const mocap::Trial back = mocap::LoadTrial(o);
  EXPECT_LT(out.t0_s + out.duration_s, back.t0_s);
  EXPECT_NEAR(std::fabs(std::remainder(out.heading_deg - back.heading_deg, 360.0)), 180.0, 5.0);
  o.segment = 2;
  try {
    mocap::LoadTrial(o);
    FAIL();
  } catch (const forcebot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segment 2 asked for, but the trial has 2 straight steady segment(s)"),
              std::string::npos) << e.what();
  }
}

}  // namespace
