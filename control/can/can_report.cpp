// The CAN backend's reports (see can_backend.hpp): the fault report, the JSON start-up report, its text form.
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

nlohmann::json CanRigBackend::Report() const {
  nlohmann::json j = report_;
  nlohmann::json faults = nlohmann::json::array();
  const RigIoFaults& f = io_->Faults();
  for (int i = 0; i < f.size; ++i) faults.push_back(RigIoFaults::Describe(f.entries[i]));
  j["faults"] = faults;
  j["reason"] = reason_;
  j["stop_outcome"] = StopOutcomeName(outcome_);
  const LatencyFigures l = ForceToCommandLatency();
  j["force_to_command_latency_us"] = {{"median", l.median_us}, {"p99", l.p99_us}, {"max", l.max_us},
                                      {"samples", l.samples},
                                      {"definition", "per new force reading: from the receive stamp of its last "
                                                     "frame to the send time of the RPDOs carrying the command "
                                                     "computed from it"}};
  return j;
}

std::string CanRigBackend::ReportText() const {
  const nlohmann::json j = Report();
  std::string s = std::string("CAN rig") + (options_.io.dry_run ? " (dry run)" : "") + "\n";
  if (j.contains("buses")) {
    for (const auto& b : j["buses"]) {
      s += "  bus " + b["name"].get<std::string>() + " on " + b["interface"].get<std::string>() + ": " +
           b["state"].get<std::string>() + ", planned load " + FmtF(100.0 * b["planned_load"].get<double>(), 1) + " %" +
           "\n";
    }
  }
  if (j.contains("nodes")) {
    for (const auto& n : j["nodes"]) s += "  " + n.get<std::string>() + "\n";
  }
  if (j.contains("tare")) {
    for (const auto& t : j["tare"]) {
      const auto& F = t["untared_force_N"];
      s += "  tare " + t["sensor"].get<std::string>() + ": untared F = (" + FmtF(F[0].get<double>(), 1) + ", " +
           FmtF(F[1].get<double>(), 1) + ", " + FmtF(F[2].get<double>(), 1) + ") N\n";
    }
  }
  if (j.contains("startup_s")) s += "  start-up " + FmtF(j["startup_s"].get<double>(), 3) + " s" + "\n";
  if (j.contains("phase")) s += "  phase " + j["phase"].get<std::string>() + "\n";
  const std::string faults = FaultReport();
  if (!faults.empty()) s += "  stop faults:\n" + faults;
  s += "  shutdown: " + std::string(StopOutcomeName(outcome_)) + "\n";
  return s;
}

}  // namespace forcebot::can
