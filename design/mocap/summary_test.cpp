// Tests of the trial summary: a synthetic walker with known step length and clearance, and the three
// shipped trials against SOURCE.md's reference table (step length, clearance, peak speeds and
// accelerations of the heel and toe markers), the paper's workspace and the peak GRF.
#include "design/mocap/summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "design/mocap/synthetic_walk.hpp"
#include "design/mocap/test_files.hpp"
#include "design/mocap/trc.hpp"

namespace forcebot::mocap {
namespace {

using testing::DataPath;
using testing::SyntheticWalk;
using testing::TempDir;

TEST(Summary, SyntheticWalkerKnownAnswers) {
  TempDir d;
  const SyntheticWalk w;
  TrialOptions o;
  o.markers_path = d.Write("w.trc", w.Trc());
  o.grf_path = d.Write("w.mot", w.Mot());
  o.use_manifest = false;
  const Trial t = LoadTrial(o);
  const TrialSummary s = Summarize(t);
  // Step = half the 1.2 m stride; heel-to-heel at heel strike and footprint to footprint agree here
  // because the synthetic heel does not roll.
  ASSERT_EQ(s.right.step_length_heel_m.size(), 2u);  // right strikes at 0.0 and 1.0 s
  EXPECT_NEAR(s.right.step_length_heel_m[0], 0.6, 0.01);
  EXPECT_NEAR(s.right.step_length_heel_m[1], 0.6, 0.01);
  ASSERT_EQ(s.left.step_length_heel_m.size(), 2u);
  EXPECT_NEAR(s.left.step_length_heel_m[1], 0.6, 0.01);
  ASSERT_EQ(s.left.stride_length_m.size(), 1u);
  EXPECT_NEAR(s.left.stride_length_m[0], 1.2, 0.01);
  EXPECT_NEAR(s.right.step_length_world_m[0], 0.6, 0.01);
  // Swing: half-sine rise of 0.10 m over 0.4 s; the 6 Hz filter keeps nearly all of it.
  EXPECT_NEAR(s.right.heel.clearance_m, 0.10, 0.005);
  // Peak swing speed of a half-cosine: stride / swing time * pi / 2 = 1.2 / 0.4 * 1.571 = 4.71 m/s (world).
  EXPECT_NEAR(s.right.heel.peak_vx_world_mps, 4.712, 0.1);
  EXPECT_NEAR(s.right.heel.peak_vx_tm_mps, 4.712 - 1.2, 0.1);
  // 700 N plateaus; the 30 Hz zero-lag filter overshoots the ramp-to-plateau corners by ~1.3 %.
  EXPECT_NEAR(s.peak_grf_z_N, 700, 15);
  EXPECT_DOUBLE_EQ(s.peak_grf_z_bw, s.peak_grf_z_N / (t.subject_mass_kg * kGravity_mps2));
}

struct Row {  // SOURCE.md reference table, one marker
  double clearance_m, vx_world_mps, vx_tm_mps, vz_mps, ax_bw_mps2, az_bw_mps2;  // ax/az: its 6 Hz Butterworth column
};

void ExpectRow(const PointSummary& p, const Row& r, double tol_v, double tol_a, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_NEAR(p.clearance_m, r.clearance_m, tol_v * r.clearance_m);
  EXPECT_NEAR(p.peak_vx_world_mps, r.vx_world_mps, tol_v * r.vx_world_mps);
  EXPECT_NEAR(p.peak_vx_tm_mps, r.vx_tm_mps, tol_v * r.vx_tm_mps);
  EXPECT_NEAR(p.peak_vz_mps, r.vz_mps, tol_a * r.vz_mps);  // a small, filter-sensitive peak
  EXPECT_NEAR(p.peak_ax_mps2, r.ax_bw_mps2, tol_a * r.ax_bw_mps2);
  EXPECT_NEAR(p.peak_az_mps2, r.az_bw_mps2, tol_a * r.az_bw_mps2);
}

Trial LoadShipped(const std::string& trc, const std::string& mot) {
  TrialOptions o;
  o.markers_path = DataPath(trc);
  o.grf_path = DataPath(mot);
  return LoadTrial(o);
}

void ExpectWorkspaceFits(const TrialSummary& s) {
  // The paper's workspace, 1.0 m x 0.5 m, holds the reference point's treadmill-frame path.
  EXPECT_LT(s.overall.tm_x_excursion_m, 1.0);
  EXPECT_LT(s.overall.z_excursion_m, 0.5);
  EXPECT_GT(s.overall.tm_x_excursion_m, 0.5);  // and it is a walk, not a stand
}

// Tolerances: SOURCE.md used a 3-sample moving average and central differences; we use a 6 Hz zero-lag
// Butterworth and spline derivatives. Clearance and vx: 10 %; vz (against its moving-average column)
// and accelerations (against its 6 Hz Butterworth column): 15 % for subject01 (60 Hz), 20 % for the
// 100 Hz trials, whose toe push-off peaks are the most filter-sensitive figures.
TEST(Summary, Subject01AgainstSource) {
  const Trial t = LoadShipped("opensim_gait2392_subject01/subject01_walk1.trc",
                              "opensim_gait2392_subject01/subject01_walk1_grf.mot");
  const TrialSummary s = Summarize(t);
  ExpectRow(s.right.heel, {0.261, 3.66, 2.54, 1.44, 28.7, 16.2}, 0.10, 0.15, "R.Heel");
  ExpectRow(s.right.toe, {0.139, 4.08, 2.96, 1.15, 27.6, 25.1}, 0.10, 0.15, "R.Toe.Tip");
  ExpectRow(s.left.heel, {0.253, 3.61, 2.49, 1.44, 28.2, 17.4}, 0.10, 0.15, "L.Heel");
  ExpectRow(s.left.toe, {0.126, 4.09, 2.97, 1.07, 29.2, 23.4}, 0.10, 0.15, "L.Toe.Tip");
  // TM excursion of the markers (SOURCE.md: 0.74 / 0.83 / 0.75 / 0.84 m).
  EXPECT_NEAR(s.right.heel.tm_x_excursion_m, 0.74, 0.03);
  EXPECT_NEAR(s.left.toe.tm_x_excursion_m, 0.84, 0.03);
  // Heel-to-heel at heel strike 0.650-0.666 m; belt-frame step 0.69-0.70 m; stride 1.39-1.40 m (+-0.01).
  std::size_t steps = 0;
  for (const FootSummary* f : {&s.right, &s.left}) {
    for (double x : f->step_length_heel_m) {
      EXPECT_GT(x, 0.645);
      EXPECT_LT(x, 0.671);
      ++steps;
    }
    for (double x : f->step_length_world_m) {
      EXPECT_GT(x, 0.68);
      EXPECT_LT(x, 0.71);
    }
    for (double x : f->stride_length_m) {
      EXPECT_GT(x, 1.38);
      EXPECT_LT(x, 1.41);
    }
  }
  EXPECT_EQ(steps, 4u);
  // Peak vertical GRF (SOURCE.md: 805 N = 1.13 BW right, 811 N = 1.14 BW left), 30 Hz filtered.
  EXPECT_NEAR(s.right.peak_grf_z_N, 805, 10);
  EXPECT_NEAR(s.left.peak_grf_z_N, 811, 10);
  EXPECT_NEAR(s.left.peak_grf_z_bw, 1.14, 0.02);
  ExpectWorkspaceFits(s);
}

TEST(Summary, RajagopalAgainstSource) {
  const Trial t = LoadShipped("opensim_rajagopal2016_walk/motion_capture_walk.trc", "opensim_rajagopal2016_walk/grf_walk.mot");
  const TrialSummary s = Summarize(t);
  ExpectRow(s.right.heel, {0.292, 4.36, 3.11, 1.90, 46.7, 26.9}, 0.10, 0.20, "R.Heel");
  ExpectRow(s.right.toe, {0.175, 4.55, 3.29, 1.59, 39.6, 37.4}, 0.10, 0.20, "R.Toe");
  ExpectRow(s.left.heel, {0.294, 4.46, 3.20, 2.00, 47.4, 26.9}, 0.10, 0.20, "L.Heel");
  ExpectRow(s.left.toe, {0.171, 4.53, 3.27, 1.56, 38.7, 36.6}, 0.10, 0.20, "L.Toe");
  // SOURCE.md: step lengths 0.70-0.72 m, stride 1.42 m (footprint to footprint, overground).
  for (const FootSummary* f : {&s.right, &s.left}) {
    for (double x : f->step_length_world_m) {
      EXPECT_GT(x, 0.69);
      EXPECT_LT(x, 0.73);
    }
    for (double x : f->stride_length_m) EXPECT_NEAR(x, 1.42, 0.02);
  }
  EXPECT_NEAR(s.right.peak_grf_z_N, 943, 10);
  EXPECT_NEAR(s.left.peak_grf_z_N, 931, 10);
  ExpectWorkspaceFits(s);
}

TEST(Summary, Subject4AgainstSource) {
  const Trial t = LoadShipped("addbiomech_subject4/walking1.trc", "addbiomech_subject4/walking1_grf.mot");
  const TrialSummary s = Summarize(t);
  ExpectRow(s.right.heel, {0.239, 3.94, 2.67, 1.56, 29.3, 24.0}, 0.10, 0.20, "r_calc");
  ExpectRow(s.right.toe, {0.089, 4.31, 3.04, 0.87, 34.7, 17.5}, 0.10, 0.20, "r_toe");
  ExpectRow(s.left.heel, {0.254, 4.10, 2.83, 1.65, 31.2, 21.8}, 0.10, 0.20, "L_calc");
  ExpectRow(s.left.toe, {0.107, 4.49, 3.22, 0.86, 35.4, 19.4}, 0.10, 0.20, "L_toe");
  // SOURCE.md: step length L->R 0.66 m (the right heel strike at 1.07 s).
  ASSERT_EQ(s.right.step_length_world_m.size(), 1u);
  EXPECT_NEAR(s.right.step_length_world_m[0], 0.66, 0.02);
  EXPECT_NEAR(s.right.peak_grf_z_N, 736, 10);
  EXPECT_NEAR(s.left.peak_grf_z_N, 682, 10);
  EXPECT_NEAR(s.right.peak_grf_z_bw, 1.20, 0.02);
  ExpectWorkspaceFits(s);
}

// SOURCE.md's reference table came from a script that was not kept. Its clearance column is re-derived here
// by hand from the raw markers with the method SOURCE.md states: a centred 3-sample moving average of the
// height, the first and last 3 samples left out, max minus the 5th percentile (linear interpolation). The
// re-derived values must agree with the table to its printed precision (0.001 m), and our summary (6 Hz
// Butterworth, spline) with them within 5 %: both filters pass the 1-2 Hz swing almost whole; they differ at
// the push-off transient that sets the toe's peak height. (The table's speed columns are not reproduced by
// the stated method better than ~3 %, so the speed tolerances above stay 10 %.)
double SourceMdClearance(const TrcMarker& m) {
  std::vector<double> h;
  for (std::size_t k = 3; k + 3 < m.y_m.size(); ++k) h.push_back((m.y_m[k - 1] + m.y_m[k] + m.y_m[k + 1]) / 3.0);
  std::vector<double> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  const double pos = 0.05 * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const double p5 = sorted[lo] + (sorted[std::min(lo + 1, sorted.size() - 1)] - sorted[lo]) * (pos - static_cast<double>(lo));
  return sorted.back() - p5;
}

TEST(Summary, Subject01ClearanceRederivedByHandFromTheMarkers) {
  const std::string trc = "opensim_gait2392_subject01/subject01_walk1.trc";
  const TrcData raw = ReadTrc(DataPath(trc));
  const TrialSummary s = Summarize(LoadShipped(trc, "opensim_gait2392_subject01/subject01_walk1_grf.mot"));
  const struct {
    const char* marker;
    double table_m;
    const PointSummary* ours;
  } rows[] = {{"R.Heel", 0.261, &s.right.heel}, {"R.Toe.Tip", 0.139, &s.right.toe},
              {"L.Heel", 0.253, &s.left.heel}, {"L.Toe.Tip", 0.126, &s.left.toe}};
  for (const auto& r : rows) {
    const double hand = SourceMdClearance(raw.Marker(r.marker));
    EXPECT_NEAR(hand, r.table_m, 0.0005 + 1e-9) << r.marker << ": SOURCE.md's table is not re-derivable";
    EXPECT_NEAR(r.ours->clearance_m, hand, 0.05 * hand) << r.marker;
  }
}

}  // namespace
}  // namespace forcebot::mocap
