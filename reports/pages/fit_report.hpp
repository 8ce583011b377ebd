// The fitting commands' report pages (`forcebot fit admittance`, `forcebot fit plant`): report.html + report.md +
// PNGs in the fit's output folder, from the in-process fit results (design/fit/fit_io.hpp). Report time only.
//
// Admittance page, per axis (x, z): the swing effort (RMS of the platform force over the swing, N) and the
// stability margin (1 - max |pole| over the user box) over the fit's (m_v, c_v) grid, drawn against log10 of
// the gains (the grid is log-spaced), the feasibility boundary (cells meeting every requirement: margin, damping
// ratio, gain margin) drawn as a thick line, the required margin as a bold contour, the fitted point and the
// paper's (8 kg, 4 N·s/m) marked; a table of fitted vs paper (gains, swing RMS / peak, margin, damping ratio,
// gain and phase margin) with the requirements beside them; the fit's explanation and the transition gains'
// message; then the closed-loop check (full replays of the trial for the box's corner users, fitted and paper's
// gains) with sustained oscillation marked bad.
// Plant page, per log axis (r_x, r_z, l_x, l_z): the measured and commanded velocity and the fitted model's
// simulated output (fit::SimulatePlant, the ZOH recursion of plant_id.hpp, started from the measured value)
// over the window_s stretch of fault-free log where the command moves most, and the residual; a table of
// gain, tau and delay with their standard deviations, NRMSE, identifiable and the message.
#pragma once

#include <string>
#include <vector>

#include "control/runtime/rig_log.hpp"
#include "design/fit/closed_loop_check.hpp"
#include "design/fit/fit_io.hpp"
#include "reports/draw/plot.hpp"
#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs {

// ---- admittance ----

// closed_loop_check: the fit's closed-loop check (design/fit/closed_loop_check.hpp); nullptr or no runs: not run
// (the page says so).
RunReport BuildFitAdmittanceReport(const fit::AdmittanceFitReport& report, const fit::ClosedLoopCheck* closed_loop_check,
                                   const ReportOptions& options = {});
std::vector<std::string> WriteFitAdmittanceReport(const fit::AdmittanceFitReport& report,
                                                  const fit::ClosedLoopCheck* closed_loop_check, const std::string& dir,
                                                  const ReportOptions& options = {});
// The effort and margin maps of one axis (two panels side by side).
reports::Figure AdmittanceMapFigure(const fit::AxisAdmittanceFit& axis, const ReportOptions& options = {});
// The feasibility boundary of a grid in (log10 m_v, log10 c_v): the cell edges between a feasible and an
// infeasible cell, as one line with NaN breaks (cells centred on the grid values).
reports::LineSeries FeasibleBoundary(const fit::Heatmap& grid);

// ---- plant ----

// The stretch of one log axis the overlay shows, and the model's output over it.
struct PlantOverlay {
  std::size_t begin = 0;             // first row shown
  std::vector<double> t_s, command_mps, measured_mps, model_mps;  // model: NaN where not simulated
  double rms_residual_mps = 0;      // over the stretch
};
// The window_s stretch of valid rows (finite, fault 0) where std(command) is largest (the whole valid run when
// shorter); the model simulated from the measured value 0.1 s before it (or at its start).
PlantOverlay PlantOverlayOf(const fit::PlantFit& fit, const runtime::RigLogTable& log, double window_s = 3.0);
reports::Figure PlantOverlayFigure(const fit::PlantFit& fit, const PlantOverlay& overlay,
                                   const ReportOptions& options = {});

RunReport BuildFitPlantReport(const fit::PlantFitReport& report, const runtime::RigLogTable& log,
                              const ReportOptions& options = {}, double window_s = 3.0);
std::vector<std::string> WriteFitPlantReport(const fit::PlantFitReport& report, const runtime::RigLogTable& log,
                                             const std::string& dir, const ReportOptions& options = {});
// Reads report.log_path (runtime::ReadRigLogCsv) and writes the page.
std::vector<std::string> WriteFitPlantReport(const fit::PlantFitReport& report, const std::string& dir,
                                             const ReportOptions& options = {});

}  // namespace forcebot::report_jobs
