// The rig's CAN I/O sequencer and cyclic exchange (see rig_io.hpp).
#include "control/can/rig_io.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "control/can/bus_plan.hpp"
#include "control/can/canopen.hpp"
#include "control/common/input_error.hpp"

namespace forcebot::can {

using cia402::Cia402Drive;
using cia402::DriveState;

const char* RigIoPhaseName(RigIoPhase p) {
  switch (p) {
    case RigIoPhase::kIdle: return "idle";
    case RigIoPhase::kCheckingBuses: return "checking_buses";
    case RigIoPhase::kConfiguring: return "configuring";
    case RigIoPhase::kStarting: return "starting";
    case RigIoPhase::kTaring: return "taring";
    case RigIoPhase::kEnabling: return "enabling";
    case RigIoPhase::kRunning: return "running";
    case RigIoPhase::kReady: return "ready_dry_run";
    case RigIoPhase::kStopping: return "stopping";
    case RigIoPhase::kHolding: return "holding";
    case RigIoPhase::kDisabling: return "disabling";
    case RigIoPhase::kStopped: return "stopped";
    case RigIoPhase::kFailed: return "failed";
  }
  return "?";
}

struct RigIo::BusIo {
  CanBus* bus = nullptr;
  const BusEntry* entry = nullptr;
  std::string name;  // "bus right (can0)": fault source
  std::vector<std::unique_ptr<Cia402Drive>> drives;
  std::vector<std::unique_ptr<ati::AtiSensor>> sensors;
  std::vector<int> poll_every;
  uint64_t cycle = 0;
  double last_host_hb_s = -1e9;
  bool off = false;
  double last_restart_s = -1e9;
  uint64_t last_dropped = 0;
  bool estop_seen = false, estop_lost = false, estop_pressed = false;
  double estop_last_s = 0.0;
};

namespace {
constexpr double kRestartEvery_s = 0.1;
bool Started(RigIoPhase p) { return p != RigIoPhase::kIdle && p != RigIoPhase::kCheckingBuses && p != RigIoPhase::kConfiguring; }
// The untared mean wrench the tare removed: w = diag(u/Cp) C b (ComputeWrench with sg = 0, bias = -b).
bool TareOf(const ati::AtiSensor& a, ati::Wrench* out) {
  if (!a.TareDone() || !a.Cal().Complete()) return false;
  const int16_t zero[6] = {0, 0, 0, 0, 0, 0};
  double neg[6];
  for (int j = 0; j < 6; ++j) neg[j] = -a.Bias()[j];
  *out = ati::ComputeWrench(a.Cal(), zero, neg);
  return true;
}

bool BeforeRunning(RigIoPhase p) {
  return p == RigIoPhase::kCheckingBuses || p == RigIoPhase::kConfiguring || p == RigIoPhase::kStarting ||
         p == RigIoPhase::kTaring || p == RigIoPhase::kEnabling;
}
}  // namespace

RigIo::RigIo(const BusLayout& layout, std::vector<CanBus*> buses, RigIoOptions options)
    : layout_(layout), options_(std::move(options)) {
  if (buses.size() != layout_.buses.size()) {
    throw InputError(layout_.origin + ": " + std::to_string(layout_.buses.size()) + " buses in the layout, " +
                     std::to_string(buses.size()) + " interfaces given");
  }
  RequireWithinBudget(layout_);
  cycle_s_ = layout_.buses.empty() ? 0.001 : layout_.buses[0].cycle_s;
  for (const auto& e : layout_.buses) {
    if (std::fabs(e.cycle_s - cycle_s_) > 1e-12) {
      throw InputError(layout_.origin + ": bus " + e.name + " has cycle_s " + std::to_string(e.cycle_s) +
                       ", the others " + std::to_string(cycle_s_) + ": one control cycle drives every bus");
    }
  }
  for (size_t i = 0; i < layout_.buses.size(); ++i) {
    const BusEntry& e = layout_.buses[i];
    auto b = std::make_unique<BusIo>();
    b->bus = buses[i];
    b->entry = &e;
    b->name = "bus " + e.name + " (" + e.interface + ")";
    for (const auto& d : e.drives) {
      cia402::DriveConfig c;
      c.layout = d;
      c.units = d.axis == Axis::kX ? options_.units_x : options_.units_z;
      c.host_node_id = layout_.host_node_id;
      c.host_heartbeat_timeout_s = layout_.host_heartbeat_timeout_s;
      c.cycle_s = e.cycle_s;
      c.sdo_timeout_s = options_.sdo_timeout_s;
      c.state_timeout_s = options_.state_timeout_s;
      b->drives.push_back(std::make_unique<Cia402Drive>(c, &faults_));
    }
    for (const auto& a : e.ati) {
      const double poll_s = a.poll_every_cycles * e.cycle_s;
      if (poll_s >= options_.sensor_timeout_s) {
        throw InputError(layout_.origin + ": ATI " + a.name + " polled every " + std::to_string(poll_s * 1e3) +
                         " ms cannot meet sensor_timeout_s " + std::to_string(options_.sensor_timeout_s * 1e3) +
                         " ms");
      }
      ati::AtiConfig c;
      c.name = a.name;
      c.base_id = a.base_id;
      c.calibration = a.calibration;
      c.late_after_s = e.cycle_s;
      b->sensors.push_back(std::make_unique<ati::AtiSensor>(c, &faults_));
      b->poll_every.push_back(a.poll_every_cycles);
    }
    buses_.push_back(std::move(b));
  }
  inputs_.estop_present = false;
  for (const auto& b : buses_) {
    if (b->entry->estop.present) inputs_.estop_present = true;
    for (const auto& d : b->drives) {
      const auto& L = d->Config().layout;
      inputs_.foot[L.foot].axis[L.axis].present = true;
    }
    for (size_t k = 0; k < b->sensors.size(); ++k) inputs_.foot[b->entry->ati[k].foot].sensor_present = true;
  }
}

RigIo::~RigIo() = default;

void RigIo::BeginStartup(double now_s) {
  faults_.Clear();
  phase_ = RigIoPhase::kCheckingBuses;
  startup_t_s_ = phase_t_s_ = last_s_ = now_s;
  commands_ = RigIoCommands{};
  disabling_to_sod_ = false;
  for (auto& b : buses_) {
    b->estop_seen = b->estop_lost = b->estop_pressed = false;
    b->estop_last_s = now_s;
  }
}

void RigIo::RequestShutdown(double now_s) {
  faults_.Raise(FaultCode::kStopRequested, "host", now_s);
  if (phase_ == RigIoPhase::kRunning || phase_ == RigIoPhase::kEnabling || phase_ == RigIoPhase::kReady) {
    BeginShutdown(now_s);
  } else if (!Started(phase_) || phase_ == RigIoPhase::kStarting || phase_ == RigIoPhase::kTaring) {
    if (phase_ != RigIoPhase::kIdle) Fail(now_s);
  }
}

bool RigIo::AllDrives(bool (*pred)(const Cia402Drive&)) const {
  for (const auto& b : buses_) {
    for (const auto& d : b->drives) {
      if (!pred(*d)) return false;
    }
  }
  return true;
}

void RigIo::RequestAll(DriveState s, double now_s) {
  for (auto& b : buses_) {
    for (auto& d : b->drives) {
      if (d->Phase() == cia402::DrivePhase::kOperational) d->RequestState(s, now_s);
    }
  }
}

void RigIo::BeginShutdown(double now_s) { EnterPhase(RigIoPhase::kStopping, now_s); }

void RigIo::Fail(double now_s) {
  EnterPhase(RigIoPhase::kFailed, now_s);
  for (FootIo& f : inputs_.foot) {
    for (AxisIo& a : f.axis) a.v_cmd_mps = 0.0;
  }
  RequestAll(DriveState::kSwitchOnDisabled, now_s);
}

// The controller's state: bus-off (with a restart every kRestartEvery_s), down, error passive.
void RigIo::CheckBusState(BusIo& b, double now_s) {
  const BusState s = b.bus->State();
  if (s == BusState::kBusOff) {
    if (!b.off) {
      b.off = true;
      faults_.Raise(FaultCode::kBusOff, b.name.c_str(), now_s);
    }
    if (now_s - b.last_restart_s >= kRestartEvery_s) {
      b.last_restart_s = now_s;
      if (b.bus->Restart()) {
        b.off = false;
      } else if (!faults_.Has(FaultCode::kBusRestartFailed, b.name.c_str())) {
        faults_.Raise(FaultCode::kBusRestartFailed, b.name.c_str(), now_s);
      }
    }
  } else if (s == BusState::kDown) {
    if (!faults_.Has(FaultCode::kBusDown, b.name.c_str())) faults_.Raise(FaultCode::kBusDown, b.name.c_str(), now_s);
  } else if (s == BusState::kErrorPassive) {
    if (!faults_.Has(FaultCode::kBusErrorPassive, b.name.c_str())) {
      faults_.Raise(FaultCode::kBusErrorPassive, b.name.c_str(), now_s);
    }
  }
}

// An error frame: bus-off, controller overflow, error passive.
void RigIo::OnErrorFrame(BusIo& b, const CanFrame& f, double now_s) {
  if ((f.id & kErrBusOff) && !b.off) {
    b.off = true;
    faults_.Raise(FaultCode::kBusOff, b.name.c_str(), now_s);
  }
  if ((f.id & kErrController) && (f.data[1] & (kErrCtrlRxOverflow | kErrCtrlTxOverflow))) {
    faults_.Raise(FaultCode::kRxOverflow, b.name.c_str(), now_s, f.data[1]);
  }
  if ((f.id & kErrController) && (f.data[1] & (kErrCtrlRxPassive | kErrCtrlTxPassive))) {
    faults_.Raise(FaultCode::kBusErrorPassive, b.name.c_str(), now_s, f.data[1]);
  }
}

// The E-stop receiver's heartbeat: its time and button are readings (the supervisor judges them while the rig
// runs); before the drives run, a pressed button fails the start-up.
void RigIo::OnEstopFrame(BusIo& b, const CanFrame& f, double now_s) {
  b.estop_seen = true;
  b.estop_lost = false;
  b.estop_last_s = f.t_s;
  b.estop_pressed = f.dlc >= 1 && f.data[0] != 0;
  if (b.estop_pressed && BeforeRunning(phase_)) faults_.Raise(FaultCode::kEstopPressed, "estop", now_s, f.data[0]);
}

// A heartbeat / boot-up from a node the layout does not know (a wrong node id, a stray device). Before the drives
// run it is an error (the rig does not enable); while running it is only logged. True if the frame was one.
bool RigIo::OnUnknownNode(BusIo& b, const CanFrame& f, double now_s) {
  if (f.id <= 0x700 || f.id > 0x77F || f.id == canopen::HeartbeatId(layout_.host_node_id)) return false;
  for (auto& d : b.drives) {
    if (f.id == canopen::HeartbeatId(d->Config().layout.node_id)) return false;
  }
  faults_.Raise(FaultCode::kUnknownNode, BeforeRunning(phase_) ? Severity::kStop : Severity::kWarn, b.name.c_str(),
                now_s, f.id - 0x700);
  return true;
}

void RigIo::ReadBus(BusIo& b, double now_s) {
  CheckBusState(b, now_s);
  const EstopLayout& es = b.entry->estop;
  CanFrame f;
  for (int n = 0; n < options_.max_frames_per_cycle && b.bus->TryRead(f); ++n) {
    if (f.err) {
      OnErrorFrame(b, f, now_s);
    } else if (es.present && f.id == es.id && !f.ext) {
      OnEstopFrame(b, f, now_s);
    } else if (!OnUnknownNode(b, f, now_s)) {
      bool taken = false;
      for (auto& d : b.drives) taken = taken || d->OnFrame(f);
      for (auto& a : b.sensors) taken = taken || a->OnFrame(f);
    }
  }
  const uint64_t dropped = b.bus->Stats().rx_dropped;
  if (dropped > b.last_dropped) {
    faults_.Raise(FaultCode::kRxOverflow, b.name.c_str(), now_s, uint32_t(dropped - b.last_dropped));
    b.last_dropped = dropped;
  }
  // Start-up: the sequencer does not enable without the E-stop's heartbeat. Running: the supervisor judges its age.
  if (es.present && BeforeRunning(phase_) && !b.estop_lost &&
      now_s - b.estop_last_s > es.missed_periods * es.period_s) {
    b.estop_lost = true;
    faults_.Raise(FaultCode::kEstopHeartbeatLost, "estop", now_s, uint32_t((now_s - b.estop_last_s) * 1e3));
  }
}

void RigIo::WriteBus(BusIo& b, double now_s) {
  const BusState s = b.bus->State();
  if (s == BusState::kBusOff || s == BusState::kDown || phase_ == RigIoPhase::kIdle) return;
  const BusEntry& e = *b.entry;
  if (Started(phase_)) {
    for (auto& d : b.drives) d->WriteCyclic(b.cycle, *b.bus);
    if (e.sync && b.cycle % uint64_t(e.sync_every_cycles) == 0) {
      if (b.bus->TryWrite(canopen::SyncFrame(e.sync_id))) {
        for (auto& d : b.drives) d->OnSyncSent();
      } else {
        faults_.Raise(FaultCode::kTxRefused, b.name.c_str(), now_s, e.sync_id);
      }
    }
    const bool polling = phase_ != RigIoPhase::kStarting && phase_ != RigIoPhase::kFailed;
    for (size_t k = 0; k < b.sensors.size(); ++k) {
      if (polling && b.sensors[k]->State() == ati::AtiState::kReady && b.cycle % uint64_t(b.poll_every[k]) == 0) {
        b.sensors[k]->Poll(now_s, *b.bus);
      }
    }
  }
  if (now_s - b.last_host_hb_s >= layout_.host_heartbeat_period_s - 1e-9) {
    if (b.bus->TryWrite(canopen::HeartbeatFrame(layout_.host_node_id, canopen::NmtState::kOperational))) {
      b.last_host_hb_s = now_s;
    }
  }
  ++b.cycle;
}

void RigIo::Process(double now_s) {
  ProcessRx(now_s);
  ProcessTx(now_s);
  Publish(now_s);
}

void RigIo::ProcessRx(double now_s) {
  dt_s_ = now_s - last_s_;
  last_s_ = now_s;
  for (auto& b : buses_) ReadBus(*b, now_s);
  for (auto& b : buses_) {
    for (auto& d : b->drives) d->Process(now_s, *b->bus);
    for (auto& a : b->sensors) a->Process(now_s, *b->bus);
  }
  if (BeforeRunning(phase_) && now_s - startup_t_s_ > options_.startup_timeout_s) {
    faults_.Raise(FaultCode::kStartupTimeout, "rig", now_s, uint32_t(phase_));
  }
  // A stop fault before anything is enabled fails the start-up; while enabling it starts the shutdown. While the rig
  // runs it is only reported (Faults()): the supervisor makes the safe stop, the shutdown waits for RequestShutdown.
  if (faults_.stop_requested) {
    if (BeforeRunning(phase_) && phase_ != RigIoPhase::kEnabling) {
      Fail(now_s);
    } else if (phase_ == RigIoPhase::kEnabling) {
      BeginShutdown(now_s);
    }
  }
  switch (phase_) {
    case RigIoPhase::kCheckingBuses: StepCheckingBuses(now_s); break;
    case RigIoPhase::kConfiguring: StepConfiguring(now_s); break;
    case RigIoPhase::kStarting: StepStarting(now_s); break;
    case RigIoPhase::kTaring: StepTaring(now_s); break;
    case RigIoPhase::kEnabling: StepEnabling(now_s); break;
    case RigIoPhase::kStopping:
    case RigIoPhase::kHolding:
    case RigIoPhase::kDisabling: StepShutdown(now_s); break;
    case RigIoPhase::kIdle:
    case RigIoPhase::kRunning:
    case RigIoPhase::kReady:
    case RigIoPhase::kStopped:
    case RigIoPhase::kFailed: break;
  }
  Publish(now_s);
}

void RigIo::EnterPhase(RigIoPhase p, double now_s) {
  phase_ = p;
  phase_t_s_ = now_s;
}

namespace {
bool NotFaulted(const Cia402Drive& d) { return d.Phase() != cia402::DrivePhase::kFault; }
}  // namespace

// Every bus up, then NMT pre-operational and each node's configuration.
void RigIo::StepCheckingBuses(double now_s) {
  bool ok = true;
  for (auto& b : buses_) {
    const BusState s = b->bus->State();
    if (s == BusState::kBusOff || s == BusState::kDown) {
      faults_.Raise(FaultCode::kBusDown, b->name.c_str(), now_s, uint32_t(s));
      ok = false;
    }
  }
  if (!ok) {
    Fail(now_s);
    return;
  }
  for (auto& b : buses_) {
    b->bus->TryWrite(canopen::NmtFrame(canopen::NmtCommand::kEnterPreOperational, 0));
    for (auto& d : b->drives) d->BeginConfigure(now_s);
    for (auto& a : b->sensors) a->BeginStartup(now_s);
  }
  EnterPhase(RigIoPhase::kConfiguring, now_s);
}

// Every drive configured (SDO) and every sensor ready, then NMT start.
void RigIo::StepConfiguring(double now_s) {
  bool done = true;
  for (auto& b : buses_) {
    for (auto& d : b->drives) done = done && d->Phase() == cia402::DrivePhase::kConfigured;
    for (auto& a : b->sensors) done = done && a->State() == ati::AtiState::kReady;
  }
  if (!AllDrives(NotFaulted)) {
    Fail(now_s);
  } else if (done) {
    for (auto& b : buses_) {
      for (auto& d : b->drives) d->Start(now_s, *b->bus);
    }
    EnterPhase(RigIoPhase::kStarting, now_s);
  }
}

// Every drive operational, then the tare.
void RigIo::StepStarting(double now_s) {
  if (!AllDrives(NotFaulted)) {
    Fail(now_s);
  } else if (AllDrives([](const Cia402Drive& d) { return d.Phase() == cia402::DrivePhase::kOperational; })) {
    for (auto& b : buses_) {
      for (auto& a : b->sensors) a->BeginTare(options_.tare_samples);
    }
    EnterPhase(RigIoPhase::kTaring, now_s);
  }
}

// Every sensor tared (and, with tare_max_force_N, unloaded), the E-stop heard and released: then enable (a dry run:
// only to Ready to switch on).
void RigIo::StepTaring(double now_s) {
  bool done = true;
  for (auto& b : buses_) {
    for (auto& a : b->sensors) done = done && a->TareDone();
  }
  bool estop_released = true;
  for (auto& b : buses_) {
    if (b->entry->estop.present) estop_released = estop_released && b->estop_seen && !b->estop_pressed;
  }
  if (done && options_.tare_max_force_N > 0) {
    CheckTareUnloaded(now_s);
    if (faults_.stop_requested) {
      Fail(now_s);
      return;
    }
  }
  if (done && estop_released) {
    RequestAll(options_.dry_run ? DriveState::kReadyToSwitchOn : DriveState::kOperationEnabled, now_s);
    EnterPhase(RigIoPhase::kEnabling, now_s);
  }
}

// A sensor whose untared mean |F| exceeds tare_max_force_N: someone on the platform (tare_loaded).
void RigIo::CheckTareUnloaded(double now_s) {
  for (auto& b : buses_) {
    for (auto& a : b->sensors) {
      ati::Wrench w;
      if (!TareOf(*a, &w)) continue;
      const double f = std::sqrt(w.fx_N * w.fx_N + w.fy_N * w.fy_N + w.fz_N * w.fz_N);
      if (f > options_.tare_max_force_N) {
        faults_.Raise(FaultCode::kTareLoaded, a->Config().name.c_str(), now_s, uint32_t(std::lround(f)));
      }
    }
  }
}

// Every drive at its requested state: running (or the dry run's ready), the drives supervised.
void RigIo::StepEnabling(double now_s) {
  if (!AllDrives([](const Cia402Drive& d) { return d.AtTarget(); })) return;
  for (auto& b : buses_) {
    for (auto& d : b->drives) d->Supervise(true);
  }
  EnterPhase(options_.dry_run ? RigIoPhase::kReady : RigIoPhase::kRunning, now_s);
}

// The shutdown sequence: the commands decelerated to 0 (ProcessTx), held hold_s, then disable in order (disable
// operation -> shutdown -> disable voltage), each transition within state_timeout_s.
void RigIo::StepShutdown(double now_s) {
  if (phase_ == RigIoPhase::kStopping) {
    bool all_zero = true;
    for (const FootIo& f : inputs_.foot) {
      for (const AxisIo& a : f.axis) all_zero = all_zero && a.v_cmd_mps == 0.0;
    }
    if (all_zero) EnterPhase(RigIoPhase::kHolding, now_s);
  } else if (phase_ == RigIoPhase::kHolding) {
    if (now_s - phase_t_s_ >= options_.hold_s) {
      RequestAll(DriveState::kReadyToSwitchOn, now_s);
      disabling_to_sod_ = false;
      EnterPhase(RigIoPhase::kDisabling, now_s);
    }
  } else if (phase_ == RigIoPhase::kDisabling) {
    const bool there = AllDrives([](const Cia402Drive& d) {
      return d.Phase() != cia402::DrivePhase::kOperational || d.AtTarget() || d.Status().state == DriveState::kFault;
    });
    if (there || now_s - phase_t_s_ > options_.state_timeout_s) {
      if (!disabling_to_sod_) {
        RequestAll(DriveState::kSwitchOnDisabled, now_s);
        disabling_to_sod_ = true;
        phase_t_s_ = now_s;
      } else {
        EnterPhase(RigIoPhase::kStopped, now_s);
      }
    }
  }
}

void RigIo::ProcessTx(double now_s) {
  const double dt = dt_s_;
  // The axis commands for this cycle.
  //   running: v = command;  stopping: v(k) = sign(v(k-1)) max(|v(k-1)| - a dt, 0);  else 0
  for (auto& b : buses_) {
    for (auto& d : b->drives) {
      const auto& L = d->Config().layout;
      double& v = inputs_.foot[L.foot].axis[L.axis].v_cmd_mps;
      if (phase_ == RigIoPhase::kRunning) {
        v = commands_.v_drive_mps[L.foot][L.axis];
      } else if (phase_ == RigIoPhase::kStopping) {
        const double step = options_.stop_decel_mps2 * (dt > 0 ? dt : 0.0);
        v = std::fabs(v) <= step ? 0.0 : v - std::copysign(step, v);
      } else {
        v = 0.0;
      }
      d->SetTargetVelocity(v);
    }
  }
  for (auto& b : buses_) WriteBus(*b, now_s);
}

void RigIo::Publish(double now_s) {
  inputs_.phase = phase_;
  inputs_.t_s = now_s;
  for (auto& b : buses_) {
    for (auto& d : b->drives) {
      const auto& L = d->Config().layout;
      inputs_.foot[L.foot].axis[L.axis].drive = d->Status();
    }
    for (size_t k = 0; k < b->sensors.size(); ++k) {
      inputs_.foot[b->entry->ati[k].foot].force = b->sensors[k]->Reading();
    }
    if (b->entry->estop.present) {
      inputs_.estop_pressed = b->estop_pressed;
      inputs_.estop_last_s = b->estop_seen ? b->estop_last_s : -1.0;
    }
  }
}

std::vector<std::string> RigIo::NodeReport() const {
  std::vector<std::string> out;
  char line[256];
  for (const auto& b : buses_) {
    for (const auto& d : b->drives) {
      std::snprintf(line, sizeof line, "%s: drive %s node %d: serial %u, name '%s', %s", b->name.c_str(), d->Name(),
                    d->Config().layout.node_id, d->Serial(), d->DeviceName(), cia402::DrivePhaseName(d->Phase()));
      out.push_back(line);
    }
    for (const auto& a : b->sensors) {
      const ati::Calibration& c = a->Cal();
      std::snprintf(line, sizeof line,
                    "%s: ATI %s base 0x%02X: serial '%s', firmware %u.%u.%u, calibration %u, units %s/%s, counts "
                    "%u/%u, %s",
                    b->name.c_str(), a->Config().name.c_str(), a->Config().base_id, c.serial, c.fw_major, c.fw_minor,
                    c.fw_build, c.index, ati::ForceUnitName(c.force_unit), ati::TorqueUnitName(c.torque_unit),
                    c.counts_per_force, c.counts_per_torque, ati::AtiStateName(a->State()));
      out.push_back(line);
    }
  }
  return out;
}

std::vector<uint32_t> RigIo::RxIds(size_t bus) const { return RxIdsFor(layout_, bus); }

std::vector<uint32_t> RxIdsFor(const BusLayout& layout, size_t bus) {
  std::vector<uint32_t> ids;
  if (bus >= layout.buses.size()) return ids;
  const BusEntry& e = layout.buses[bus];
  for (const auto& L : e.drives) {
    ids.push_back(canopen::SdoServerToClientId(L.node_id));
    ids.push_back(canopen::HeartbeatId(L.node_id));
    ids.push_back(canopen::EmcyId(L.node_id));
    for (const auto& p : L.tpdo) ids.push_back(canopen::TpdoId(p.number, L.node_id));
  }
  for (const auto& a : e.ati) {
    for (int op = 0; op < 16; ++op) ids.push_back(ati::FrameId(a.base_id, op));
  }
  if (e.estop.present) ids.push_back(e.estop.id);
  return ids;
}

const cia402::Cia402Drive* RigIo::Drive(Foot f, Axis a) const {
  for (const auto& b : buses_) {
    for (const auto& d : b->drives) {
      if (d->Config().layout.foot == f && d->Config().layout.axis == a) return d.get();
    }
  }
  return nullptr;
}

const ati::AtiSensor* RigIo::Sensor(Foot f) const {
  for (const auto& b : buses_) {
    for (size_t k = 0; k < b->sensors.size(); ++k) {
      if (b->entry->ati[k].foot == f) return b->sensors[k].get();
    }
  }
  return nullptr;
}

bool RigIo::TareWrench(Foot f, ati::Wrench* out) const {
  const ati::AtiSensor* a = Sensor(f);
  return a && TareOf(*a, out);
}

}  // namespace forcebot::can
