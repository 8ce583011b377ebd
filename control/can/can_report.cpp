// The CAN backend's reports (see can_backend.hpp, can_report.hpp): the fault report, the typed start-up report, its
// text form. JSON is written at the edge (can_json.cpp).
#include "control/can/can_report.hpp"

#include "control/can/can_backend.hpp"
#include "control/can/text_format.hpp"

namespace forcebot::can {

std::string CanRigBackend::FaultReport() const {
  std::string s;
  const RigIoFaults& f = io_->Faults();
  for (int i = 0; i < f.size; ++i) {
    if (f.entries[i].severity == Severity::kStop) s += "  " + RigIoFaults::Describe(f.entries[i]) + "\n";
  }
  if (f.overflowed) s += "  (more faults were dropped: the record is full)\n";
  return s;
}

CanReport CanRigBackend::Report() const {
  CanReport r = report_;
  const RigIoFaults& f = io_->Faults();
  r.faults.clear();
  for (int i = 0; i < f.size; ++i) r.faults.push_back(RigIoFaults::Describe(f.entries[i]));
  r.reason = reason_;
  r.stop_outcome = outcome_;
  r.force_to_command_latency = ForceToCommandLatency();
  return r;
}

std::string CanRigBackend::ReportText() const { return CanReportText(Report(), FaultReport()); }

std::string CanReportText(const CanReport& r, const std::string& stop_faults) {
  std::string s = std::string("CAN rig") + (r.dry_run ? " (dry run)" : "") + "\n";
  for (const BusCheckReport& b : r.buses) {
    s += "  bus " + b.name + " on " + b.interface + ": " + BusStateName(b.state) + ", planned load " +
         FmtF(100.0 * b.planned_load, 1) + " %\n";
  }
  for (const std::string& n : r.nodes) s += "  " + n + "\n";
  for (const TareReport& t : r.tare) {
    s += "  tare " + t.sensor + ": untared F = (" + FmtF(t.untared.fx_N, 1) + ", " + FmtF(t.untared.fy_N, 1) + ", " +
         FmtF(t.untared.fz_N, 1) + ") N\n";
  }
  if (r.sequence_ran) s += "  start-up " + FmtF(r.startup_s, 3) + " s\n";
  if (r.phase) s += std::string("  phase ") + RigIoPhaseName(*r.phase) + "\n";
  if (!stop_faults.empty()) s += "  stop faults:\n" + stop_faults;
  s += "  shutdown: " + std::string(StopOutcomeName(r.stop_outcome)) + "\n";
  return s;
}

}  // namespace forcebot::can
