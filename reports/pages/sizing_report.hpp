// The sizing run's report page (`forcebot size`): report.html + report.md + its PNGs in the sizing output
// folder, with the same figures as sizing.md (the paper's Table 1 beside ours, the selection with margins,
// the candidates and why they fail, the assumptions with the unverified ones marked) and the plots
// sizing.md cannot hold: torque and speed against time per axis and foot with the motor's limits
// (motor shaft and gearbox output), stance shaded; operating points over the top candidates' torque-speed
// envelopes; an offscreen render of the gantries at four moments of the gait. Report time only.
//
//   const sizing::SizeResult r = sizing::RunSizing(options);
//   sizing::WriteSizingOutputs(r);
//   report_jobs::WriteSizingReport(r, r.options.out_dir);   // -> out/sizing/report.html, report.md, *.png
#pragma once

#include <string>
#include <vector>

#include "design/size_run/size_job.hpp"
#include "reports/draw/plot.hpp"
#include "reports/draw/report.hpp"
#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs {

// How many times BuildSizingReport calls options.on_step (figures and the render), for a progress line.
inline constexpr std::size_t kSizingReportSteps = 7;

// The page, figures rendered (MathGL) and the strip rendered (OSMesa) into it; nothing written yet.
RunReport BuildSizingReport(const sizing::SizeResult& result, const ReportOptions& options = {});

// The figures on the page, for tests and other pages. axis: "x" or "z".
//   SizingTimeFigure: torque (top row) and speed (bottom row) against time, right foot left, left foot right,
//     stance shaded; limit lines: momentary, rated, -rated, -momentary, RMS over whole cycles (torque) and
//     max, rated, -rated, -max (speed); at the gearbox output the motor's limits go through the gear
//     (x ratio x efficiency, / ratio) and the gearbox's finite torque limits and the paper's need follow.
//   SizingEnvelopeFigure: one TorqueSpeedPanel per top candidate (the chosen one first, then the paper's
//     drivetrain, then the next passing ones; at most 4), motor shaft, both feet, plus the RMS points.
reports::Figure SizingTimeFigure(const sizing::SizeResult& result, const std::string& axis, bool motor_side,
                                 const ReportOptions& options = {});
reports::Figure SizingEnvelopeFigure(const sizing::SizeResult& result, const std::string& axis,
                                     const ReportOptions& options = {});

// Builds the page and writes dir/report.html, dir/report.md and the images beside them (dir created).
// Returns the paths written: report.html, report.md, then the images.
std::vector<std::string> WriteSizingReport(const sizing::SizeResult& result, const std::string& dir,
                                           const ReportOptions& options = {});

}  // namespace forcebot::report_jobs
