// Start-up and shutdown sequencing of the CAN backend (see can_backend.hpp): interface checks, the RigIo start-up
// sequence with its steps, the unload wait and the ordered disable. Slow path.
#include <cmath>
#include <cstdio>

#include "control/can/bus_plan.hpp"
#include "control/can/can_backend.hpp"
#include "control/can/socketcan_bus.hpp"
#include "control/can/text_format.hpp"

namespace forcebot::can {

double CanRigBackend::TickAndProcess() {
  now_s_ = clock_->Tick(cycle_s_);
  for (CanBus* b : buses_) b->SetUnstampedTime(now_s_);
  io_->Process(now_s_);
  return now_s_;
}


void CanRigBackend::Log(const std::string& m) const {
  if (options_.log) options_.log(m);
}

void CanRigBackend::Settle(double seconds) {
  const double end = now_s_ + seconds;
  while (now_s_ < end) {
    TickAndProcess();
  }
}

// 1. The interfaces: up, and (SocketCAN) at the layout's bitrate. Fills report_.buses.
bool CanRigBackend::CheckInterfaces(std::string& error) {
  const BusPlan plan = PlanBuses(layout_);
  std::string problems;
  report_.interfaces_checked = true;
  for (size_t i = 0; i < buses_.size(); ++i) {
    const BusEntry& e = layout_.buses[i];
    const std::string who = "bus " + e.name + " (" + e.interface + ")";
    BusCheckReport br;
    br.name = e.name;
    br.interface = e.interface;
    br.bitrate_bps = e.bitrate_bps;
    br.planned_load = plan.buses[i].load;
    if (CanBus* s = buses_[i]; s->HasInterface()) {
      br.has_interface = true;
      s->RefreshState();
      InterfaceInfo info;
      std::string qerr;
      if (s->QueryInterface(&info, &qerr)) {
        br.netlink = info;
        if (std::fabs(double(info.bitrate_bps) - e.bitrate_bps) > 0.5) {
          problems += "  " + who + ": the interface runs at " + std::to_string(info.bitrate_bps) +
                      " bit/s, the layout says " + FmtF(e.bitrate_bps, 0) +
                      " (ip link set " + e.interface + " type can bitrate ...)\n";
        }
        const BusState ns = StateFromNetlink(info.netlink_state);
        if (ns == BusState::kBusOff || ns == BusState::kDown) {
          problems += "  " + who + ": interface state " + info.state_name + "\n";
        }
      } else if (options_.require_bitrate) {
        problems += "  " + who + ": " + qerr + "\n";
      }
    }
    br.state = buses_[i]->State();
    if (br.state == BusState::kBusOff || br.state == BusState::kDown) {
      problems += "  " + who + ": " + BusStateName(br.state) + "\n";
    }
    report_.buses.push_back(std::move(br));
  }
  if (!problems.empty()) {
    error = "CAN interfaces not ready, the rig does not start:\n" + problems;
    report_.error = error;
    outcome_ = StopOutcome::kFailed;
    return false;
  }
  return true;
}

bool CanRigBackend::Start(std::string& error) {
  report_ = CanReport{};
  report_.dry_run = options_.io.dry_run;
  outcome_ = StopOutcome::kNotRun;
  io_health_ = Health{};
  first_fault_ = -1;
  reason_upgraded_ = false;
  reason_[0] = '\0';
  started_ = false;
  failed_in_ = RigIoPhase::kIdle;
  aborted_ = false;

  if (!CheckInterfaces(error)) return false;

  // 2. The sequence: configure (every node must answer), start, tare, enable.
  Log("start-up: checking every node, configuring; stay off the platforms (the force sensors are tared)");
  now_s_ = clock_->Tick(cycle_s_);
  const double t0 = now_s_;
  RunStartupSequence(t0);
  startup_s_ = now_s_ - t0;
  report_.sequence_ran = true;
  report_.startup_s = startup_s_;
  ReportNodesAndTares();

  const RigIoPhase p = io_->Phase();
  if (!IsRunPhase(p)) {
    EndFailedStartup(t0, error);
    return false;
  }
  report_.phase = p;
  Log(std::string("start-up: ") + (p == RigIoPhase::kReady ? "dry run ready (drives at Ready to switch on)"
                                                            : "running (drives enabled)") +
      " after " + FmtF(startup_s_, 3) + " s");
  started_ = true;
  return true;
}

// RigIo's start-up from now_s_ = t0, one cycle per clock tick, each phase change a step (with its duration).
void CanRigBackend::RunStartupSequence(double t0) {
  io_->BeginStartup(now_s_);
  RigIoPhase last = io_->Phase();
  std::vector<StartupStep>& steps = report_.startup_steps;
  steps.push_back({last, 0.0, 0.0});
  while (true) {
    TickAndProcess();
    const RigIoPhase p = io_->Phase();
    if (p != last) {
      steps.back().duration_s = now_s_ - t0 - steps.back().start_s;
      steps.push_back({p, now_s_ - t0, 0.0});
      if (p == RigIoPhase::kFailed) failed_in_ = last;
      if (p == RigIoPhase::kTaring) Log("start-up: every node answered; taring the force sensors");
      if (p == RigIoPhase::kEnabling) Log(options_.io.dry_run ? "start-up: dry run, not enabling the drives"
                                                               : "start-up: enabling the drives");
      last = p;
    }
    if (IsRunPhase(p) || p == RigIoPhase::kFailed) return;
    const bool aborted = options_.abort && options_.abort->load(std::memory_order_relaxed);
    if (aborted || now_s_ - t0 > options_.start_timeout_s) {
      failed_in_ = p;
      aborted_ = aborted;
      io_->RequestShutdown(now_s_);
      return;
    }
  }
}

// The start-up did not reach a run phase: let the disable requests go out and the drives settle (nothing was
// enabled), then say where and why it failed.
void CanRigBackend::EndFailedStartup(double t0, std::string& error) {
  const double end = now_s_ + options_.stop_timeout_s;
  while (io_->Phase() != RigIoPhase::kFailed && io_->Phase() != RigIoPhase::kStopped && now_s_ < end) {
    TickAndProcess();
  }
  Settle(options_.io.state_timeout_s);
  error = std::string("CAN start-up failed while ") + RigIoPhaseName(failed_in_) +
          (aborted_ ? " (aborted by a signal)" : now_s_ - t0 > options_.start_timeout_s ? " (start-up timeout)" : "") +
          ", the drives were not enabled:\n" + FaultReport();
  report_.phase = io_->Phase();
  report_.failed_in = failed_in_;
  report_.error = error;
  outcome_ = StopOutcome::kFailed;
}

// The start-up report's nodes (serials, names, firmware) and tares (the untared mean wrench per sensor).
void CanRigBackend::ReportNodesAndTares() {
  report_.nodes = io_->NodeReport();
  for (const auto& n : report_.nodes) Log("  " + n);
  for (Foot f : kFeet) {
    TareReport t;
    if (io_->TareWrench(f, &t.untared)) {
      t.sensor = ati_[f]->name;
      t.foot = f;
      report_.tare.push_back(std::move(t));
    }
  }
}

bool CanRigBackend::PlatformsUnloaded(double now_s) const {
  const RigIoInputs& in = io_->Inputs();
  for (const FootIo& f : in.foot) {
    const ati::AtiReading& r = f.force;
    if (!r.valid || ati::StatusHealth(r.status).level == HealthLevel::kFault ||
        now_s - r.t_s > options_.io.sensor_timeout_s) {
      return false;  // no fresh reading the sensor itself trusts: loaded, as far as we know
    }
    const double F = std::sqrt(r.wrench.fx_N * r.wrench.fx_N + r.wrench.fy_N * r.wrench.fy_N +
                               r.wrench.fz_N * r.wrench.fz_N);
    if (!(F < options_.unload_force_N)) return false;
  }
  return true;
}

void CanRigBackend::Stop() {
  if (!started_) return;
  started_ = false;
  io_->SetCommands(RigIoCommands{});
  if (io_->Phase() == RigIoPhase::kRunning) {
    // The drives are enabled and holding: disable only once nobody stands on the platforms.
    Log("stop: holding at zero velocity; waiting for the platforms to unload (|F| < " +
        FmtF(options_.unload_force_N, 0) + " N on both)");
    const double t0 = now_s_;
    double unloaded_since = -1.0;
    while (true) {
      TickAndProcess();
      if (PlatformsUnloaded(now_s_)) {
        if (unloaded_since < 0) unloaded_since = now_s_;
        if (now_s_ - unloaded_since >= options_.unload_settle_s) break;
      } else {
        unloaded_since = -1.0;
      }
      if (now_s_ - t0 > options_.unload_timeout_s) {
        outcome_ = StopOutcome::kLeftHolding;
        Log("stop: the platforms did not unload (or their load is unknown) within " +
            FmtF(options_.unload_timeout_s, 1) +
            " s: the drives are NOT disabled; they quick-stop and hold when the host heartbeat ends. Power "
            "them down once the user is off.");
        return;
      }
    }
  }
  Log("stop: decelerate, hold, disable in order");
  const double t0 = now_s_;
  io_->RequestShutdown(now_s_);
  while (io_->Phase() != RigIoPhase::kStopped && io_->Phase() != RigIoPhase::kFailed &&
         now_s_ - t0 <= options_.stop_timeout_s) {
    TickAndProcess();
  }
  outcome_ = io_->Phase() == RigIoPhase::kStopped || io_->Phase() == RigIoPhase::kFailed ? StopOutcome::kDisabled
                                                                                          : StopOutcome::kTimeout;
  // A few more cycles so the last controlwords reach the drives.
  Settle(10 * cycle_s_);
  Log(std::string("stop: ") + StopOutcomeName(outcome_));
}

}  // namespace forcebot::can
