// The closed-loop replay's report page (`forcebot replay`, `forcebot rig --backend sim`): report.html +
// report.md + PNGs in the replay output folder, from the run's rig log (one row per control cycle), its
// truth (the virtual user's stance, the commanded ground) and its metrics (replay.json). Report time only.
//
// The paper's three measurements (section 6), for the right foot as the paper shows them:
//   1. velocity tracking: target (the command), actual and error per axis against time, stance shaded,
//      with the delay of the actual behind the target by cross-correlation over the swings;
//   2. interaction-force vectors along the platform's x-z path (this run's terrain);
//   3. force, velocity and position per axis against time, stance shaded;
// then the walking-speed estimate against the truth and the travel, a fault timeline (supervisor mode and
// fault code against time, and the transitions), the metrics with the targets beside them marked
// good/bad, the step heights, the virtual user's parameters echoed, and a render strip.
#pragma once

#include <string>
#include <vector>

#include "design/replay/replay_job.hpp"
#include "design/replay/tracking_delay.hpp"
#include "reports/draw/plot.hpp"
#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs {

// How many times BuildReplayReport calls options.on_step (figures and the render), for a progress line.
inline constexpr std::size_t kReplayReportSteps = 6;

// The page, figures and strip rendered into it; nothing written yet.
RunReport BuildReplayReport(const replay::ReplayResult& result, const ReportOptions& options = {});
// Builds the page and writes dir/report.html, dir/report.md and the images (dir created). Returns
// report.html, report.md, then the images.
std::vector<std::string> WriteReplayReport(const replay::ReplayResult& result, const std::string& dir,
                                           const ReportOptions& options = {});

// One foot's log columns (foot 0 = right, 1 = left), stance = the controller's phase.
struct FootLog {
  std::vector<double> t_s, fx_N, fz_N, x_m, z_m, vx_mps, vz_mps, vx_cmd_mps, vz_cmd_mps;
  std::vector<bool> stance, true_stance;
};
FootLog FootOf(const replay::ReplayResult& result, int foot);

// The delay of the measured velocity behind the command, per axis, over the foot's swings (controller
// phase) outside +-transition_window_s of every phase change: replay::EstimateDelay (tracking_delay.hpp).
struct TrackingDelay {
  replay::DelayEstimate x, z;
};
TrackingDelay EstimateTrackingDelay(const replay::ReplayResult& result, int foot, double max_lag_s = 0.15);

// One row of the metrics table: the figure, the target it is held to ("" when none) and whether it meets it.
struct MetricRow {
  std::string name, value, target, source;
  bool judged = false;  // false: no target, no mark
  bool good = false;
};
std::vector<MetricRow> ReplayMetricRows(const replay::ReplayResult& result);

// The figures on the page (tests and other pages use them). foot: 0 right, 1 left.
reports::Figure ReplayTrackingFigure(const replay::ReplayResult& result, int foot, const ReportOptions& options = {});
reports::Figure ReplayForcePathFigure(const replay::ReplayResult& result, int foot, const ReportOptions& options = {});
reports::Figure ReplayAxesFigure(const replay::ReplayResult& result, int foot, const ReportOptions& options = {});
reports::Figure ReplaySpeedFigure(const replay::ReplayResult& result, const ReportOptions& options = {});
reports::Figure ReplayFaultFigure(const replay::ReplayResult& result, const ReportOptions& options = {});

}  // namespace forcebot::report_jobs
