// `forcebot rig --backend can` (see rig_can.hpp).
#include "tools/cli/rig_can.hpp"

#include <signal.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

#include "control/can/bus_plan.hpp"
#include "control/can/can_backend.hpp"
#include "control/can/can_json.hpp"
#include "control/can/can_session.hpp"
#include "control/can/rig_io.hpp"
#include "control/can/socketcan_bus.hpp"
#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/core/controller.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_controller.hpp"
#include "control/runtime/rig_log.hpp"
#include "tools/cli/profile_checks.hpp"
#include "tools/output/output_dir.hpp"

namespace forcebot::cli {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into it");

extern "C" void OnStopSignal(int) { g_stop.store(true, std::memory_order_relaxed); }

// SIGINT / SIGTERM -> the session's safe stop (the default action would kill the loop with the drives enabled).
void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

constexpr double kLogSeconds = 120.0;

// 1. Everything that can be checked before touching a bus: the profile, its layout within budget and at the
// profile's period, the admittance stable, the duration.
struct CheckedRig {
  profile::RigProfile profile;
  can::BusLayout layout;
  control::ControllerParams params;
};

CheckedRig CheckBeforeTheBus(const RigCanOptions& o) {
  CheckedRig r;
  r.profile = profile::LoadProfileOrThrow(o.profile);
  CheckAdmittanceStable(r.profile, o.profile);  // stable for the profile's whole user box, before any bus is opened
  if (r.profile.bus_yaml.empty()) {
    throw InputError(o.profile + ": no `bus:` section: the CAN bus layout (control/can/default_bus.yaml) is needed");
  }
  r.layout = can::LoadBusLayout(o.profile);
  can::RequireWithinBudget(r.layout);
  for (const auto& b : r.layout.buses) {
    if (std::fabs(b.cycle_s - r.profile.control.period_s) > 1e-12) {
      throw InputError(o.profile + ": bus " + b.name + " cycle_s " + std::to_string(b.cycle_s) +
                       " differs from control.period_s " + std::to_string(r.profile.control.period_s) +
                       ": one control cycle drives every bus");
    }
  }
  r.params = control::ParamsFromProfile(r.profile);
  if (o.duration_s < 0 || !std::isfinite(o.duration_s)) throw InputError("--duration: must be >= 0");
  return r;
}

// 2. One raw CAN socket per bus of the layout; empty (with the reason printed) if one cannot be opened.
std::vector<std::unique_ptr<can::SocketCanBus>> OpenBuses(const can::BusLayout& layout, const char* who) {
  const double clock_offset_s = can::RealtimeToMonotonicOffset();
  std::vector<std::unique_ptr<can::SocketCanBus>> sockets;
  for (size_t i = 0; i < layout.buses.size(); ++i) {
    can::SocketCanOptions so;
    so.interface = layout.buses[i].interface;
    so.rx_ids = can::RxIdsFor(layout, i);
    so.clock_offset_s = clock_offset_s;
    std::string err;
    auto s = can::SocketCanBus::Open(so, &err);
    if (!s) {
      std::cerr << who << ": error: cannot open bus " << layout.buses[i].name << " (" << so.interface
                << "): " << err << "\n  nothing was started; the drives were not touched\n";
      return {};
    }
    sockets.push_back(std::move(s));
  }
  return sockets;
}

// The run's own part of can_report.json: the loop, how it ended, the supervisor's verdict.
nlohmann::json RunReport(const can::CanSessionResult& res, const runtime::RigLog& log) {
  return {{"loop",
           {{"cycles", res.loop.cycles},
            {"overruns", res.loop.overruns},
            {"step_median_us", res.loop.step_median_us},
            {"step_p99_us", res.loop.step_p99_us},
            {"step_max_us", res.loop.step_max_us},
            {"loop_s", res.loop.loop_s}}},
          {"stop_cause", control::StopCauseName(res.stop_cause)},
          {"supervisor_fault", control::FaultName(res.fault)},
          {"fault_cause", res.cause_name},
          {"supervisor_mode", control::ModeName(res.mode)},
          {"log_rows_dropped", log.dropped()}};
}

void PrintOutcome(const char* who, const can::CanSessionResult& res, const can::CanRigBackend& backend,
                  bool clean_stop) {
  std::cout << who << ": " << res.loop.cycles << " cycles, " << res.loop.overruns << " overruns, step median "
            << res.loop.step_median_us << " us, max " << res.loop.step_max_us << " us\n"
            << "  ended by: " << control::StopCauseName(res.stop_cause)
            << (res.fault == control::FaultCode::kNone
                    ? std::string()
                    : std::string(" (") + control::FaultName(res.fault) + ": " + res.cause_name + ")")
            << ", supervisor " << control::ModeName(res.mode)
            << "\n  shutdown: " << can::StopOutcomeName(backend.Outcome()) << "\n";
  if (!clean_stop) std::cout << "  stop faults:\n" << backend.FaultReport();
}

}  // namespace

int RunRigCan(const RigCanOptions& o) {
  const char* who = "forcebot rig --backend can";
  const CheckedRig rig = CheckBeforeTheBus(o);
  const auto sockets = OpenBuses(rig.layout, who);
  if (sockets.size() != rig.layout.buses.size()) return 2;
  std::vector<can::CanBus*> buses;
  for (const auto& s : sockets) buses.push_back(s.get());

  // 3. Start-up (no drive is enabled unless every step passed).
  g_stop.store(false);
  InstallStopHandlers();
  for (const auto& w : runtime::SetupRealtime(80)) std::cerr << who << ": warning: " << w << "\n";
  can::CanBackendOptions bo = can::BackendOptionsFromProfile(rig.profile, o.dry_run);
  bo.log = [who](const std::string& m) { std::cerr << who << ": " << m << "\n"; };
  bo.abort = &g_stop;
  can::MonotonicBusClock clock;
  can::CanRigBackend backend(rig.layout, buses, &clock, bo);
  std::string error;
  output::OutputDir out(o.out_dir, output::OutputDir::Mode::kLive);  // lock; the log is written in place
  out.AddInput(o.profile);
  const std::string report_path = out.Path() + "/can_report.json";
  auto write_report = [&](const nlohmann::json& extra) {
    nlohmann::json j = can::ToJson(backend.Report());
    j["profile"] = o.profile;
    for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
    WriteFileChecked(report_path, j.dump(2) + "\n");
  };
  if (!backend.Start(error)) {
    std::cerr << who << ": " << error;
    write_report({});
    std::cerr << who << ": wrote " << report_path << "\n";
    return 1;
  }
  std::cerr << backend.ReportText();

  // 4. The loop, ended by the supervisor's safe stop (duration, signal or fault), then the shutdown sequence.
  runtime::RigController controller(rig.params, 0.0);
  VrSession vr(o.vr, rig.profile, out.Path(), who);
  controller.SetHook(vr.hook());
  can::CanSessionOptions so;
  so.period_s = rig.profile.control.period_s;
  so.duration_s = o.duration_s > 0 ? o.duration_s : 1e9;
  so.activate = !o.dry_run;
  so.realtime = true;
  const double log_s = std::fmin(so.duration_s + so.max_stop_s + 1.0, kLogSeconds);
  runtime::RigLog log(runtime::CheckedLogRows(log_s, so.period_s, "rig --backend can"));
  log.StreamTo(out.Path() + "/log.csv");  // readable up to the last 20 ms after a crash
  std::cerr << who << ": running" << (o.dry_run ? " (dry run: drives not enabled)" : "")
            << (o.duration_s > 0 ? " for " + std::to_string(o.duration_s) + " s" : " until SIGINT / SIGTERM") << "\n";
  const can::CanSessionResult res = can::RunCanSession(backend, controller, so, &g_stop, &log);
  backend.Stop();

  log.FinishStream();
  runtime::WriteRigLogCsv(log.rows(), out.Path() + "/log.csv");
  vr.Finish();
  // Typed: the run ended by a request (end of run, signal) and no fault came before or after it.
  const bool clean_stop = control::IsStopRequest(res.stop_cause) && res.fault == control::FaultCode::kNone;
  write_report(RunReport(res, log));
  PrintOutcome(who, res, backend, clean_stop);
  out.Commit();
  std::cout << "  wrote " << report_path << "\n  wrote " << out.Path() << "/log.csv\n";
  return clean_stop && backend.Outcome() == can::StopOutcome::kDisabled ? 0 : 3;
}

}  // namespace forcebot::cli
