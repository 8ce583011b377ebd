// The real rig's hardware backend over the CAN protocol layer (see can_backend.hpp): options, construction and the
// real-time half (Read, Write, the I/O's health, the force-to-command latency). Start-up and shutdown sequencing is
// can_sequence.cpp, the reports can_report.cpp.
#include "control/can/can_backend.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <utility>

#include "control/can/text_format.hpp"
#include "control/common/input_error.hpp"

namespace forcebot::can {

// ---- options ----

CanBackendOptions BackendOptionsFromProfile(const profile::RigProfile& p, bool dry_run) {
  CanBackendOptions o;
  auto units = [](const profile::Drivetrain& d) {
    cia402::DriveUnits u;
    u.encoder_counts_per_rev = d.encoder_counts_per_rev;
    u.gear_ratio = d.gear_ratio;
    u.travel_per_rev_m = d.travel_per_rev_m;
    return u;
  };
  o.io.units_x = units(p.x.drivetrain);
  o.io.units_z = units(p.z.drivetrain);
  o.io.dry_run = dry_run;
  o.io.sensor_timeout_s = p.safety.sensor_timeout_s;
  o.io.stop_decel_mps2 = p.safety.stop_decel_mps2;
  o.io.tare_max_force_N = 250.0;
  o.estop_period_s = p.safety.estop_heartbeat_period_s;
  o.estop_missed_periods = p.safety.estop_missed_periods;
  return o;
}

const char* StopOutcomeName(StopOutcome o) {
  switch (o) {
    case StopOutcome::kNotRun: return "not_run";
    case StopOutcome::kDisabled: return "disabled";
    case StopOutcome::kLeftHolding: return "left_holding";
    case StopOutcome::kTimeout: return "timeout";
    case StopOutcome::kFailed: return "start_up_failed";
  }
  return "?";
}

// ---- backend ----

CanRigBackend::CanRigBackend(const BusLayout& layout, std::vector<CanBus*> buses, BusClock* clock,
                             CanBackendOptions options)
    : layout_(layout), buses_(std::move(buses)), clock_(clock), options_(std::move(options)) {
  if (!clock_) throw InputError("CanRigBackend: no bus clock");
  const EstopLayout* estop = nullptr;
  for (size_t i = 0; i < layout_.buses.size(); ++i) {
    const BusEntry& e = layout_.buses[i];
    if (e.estop.present) {
      estop = &e.estop;
      if (options_.estop_period_s > 0 && std::fabs(e.estop.period_s - options_.estop_period_s) > 1e-9) {
        throw InputError(layout_.origin + ": bus.buses[" + std::to_string(i) + "].estop.period_s " +
                         FmtG(e.estop.period_s) + " s differs from the profile's safety.estop_heartbeat_period_s " +
                         FmtG(options_.estop_period_s) + " s (one receiver, one period)");
      }
      if (options_.estop_missed_periods > 0 && e.estop.missed_periods != options_.estop_missed_periods) {
        throw InputError(layout_.origin + ": bus.buses[" + std::to_string(i) + "].estop.missed_periods " +
                         std::to_string(e.estop.missed_periods) + " differs from the profile's safety.estop_missed_periods " +
                         std::to_string(options_.estop_missed_periods));
      }
    }
  }
  if (!estop) {
    throw InputError(layout_.origin + ": the bus layout has no E-stop receiver (bus.buses[].estop): the safety "
                                      "supervisor needs its heartbeat, the rig cannot run without it");
  }
  // Every axis driven, every foot sensed, and the per-axis mapping.
  PerRigAxis<bool> have_drive;
  for (const auto& e : layout_.buses) {
    for (const auto& d : e.drives) {
      AxisMap& m = axis_[d.foot][d.axis];
      m.direction = d.direction;
      m.offset_m = d.position_offset_m;
      const PdoLayout* v = d.TpdoWith(0x606C);
      m.velocity_every_cycle = v && v->every_cycles == 1;
      have_drive[d.foot][d.axis] = true;
    }
    for (const auto& a : e.ati) ati_[a.foot] = &a;
  }
  for (RigAxis a : kRigAxes) {
    if (!have_drive[a]) {
      throw InputError(layout_.origin + ": the bus layout has no drive for foot " + FootName(a.foot) + " axis " +
                       AxisName(a.axis) + " (the controller drives all four axes)");
    }
  }
  for (Foot f : kFeet) {
    if (!ati_[f]) {
      throw InputError(layout_.origin + ": the bus layout has no ATI sensor for foot " + FootName(f));
    }
  }
  // RigIo checks the load budget (with suggestions), the bus count and the cycles.
  io_ = std::make_unique<RigIo>(layout_, buses_, options_.io);
  latency_ = std::make_unique<runtime::StepTimer>();
  cycle_s_ = io_->CycleSeconds();
}

CanRigBackend::~CanRigBackend() = default;

namespace {

// A sensor's status bits reach the supervisor as the reading's own health (ati::StatusHealth): the I/O's health
// does not repeat them. (Limit switches, sensor age and range and the E-stop while running are not recorded by the
// I/O layer at all: the supervisor judges them from the readings.)
bool JudgedBySupervisor(FaultCode c) { return ati::IsStatusBitFault(c); }

}  // namespace

void CanRigBackend::UpdateIoHealth() noexcept {
  const RigIoFaults& f = io_->Faults();
  if (io_health_.level == HealthLevel::kFault) {
    // A drive's statusword shows Fault a frame before its EMCY says why: name the EMCY (once).
    const FaultCode first = FaultCode(io_health_.cause);
    if (!reason_upgraded_ && first_fault_ >= 0 &&
        (first == FaultCode::kDriveFault || first == FaultCode::kDriveLeftOperation ||
         first == FaultCode::kDriveQuickStop)) {
      const char* source = f.entries[first_fault_].source;
      for (int i = 0; i < f.size; ++i) {
        if (f.entries[i].code == FaultCode::kEmcy && std::strcmp(f.entries[i].source, source) == 0) {
          RigIoFaults::DescribeTo(f.entries[i], reason_, sizeof reason_);
          reason_upgraded_ = true;
          break;
        }
      }
    }
    return;
  }
  if (f.stop_requested) {
    for (int i = 0; i < f.size; ++i) {
      if (f.entries[i].severity == Severity::kStop && !JudgedBySupervisor(f.entries[i].code)) {
        RigIoFaults::DescribeTo(f.entries[i], reason_, sizeof reason_);
        io_health_ = {HealthLevel::kFault, uint16_t(f.entries[i].code), reason_};
        first_fault_ = i;
        return;
      }
    }
    if (f.overflowed) {
      std::snprintf(reason_, sizeof reason_, "rig i/o: a stop fault (the fault record is full)");
      io_health_ = {HealthLevel::kFault, uint16_t(FaultCode::kCount), reason_};
      return;
    }
  }
  if (!IsRunPhase(io_->Phase())) {
    std::snprintf(reason_, sizeof reason_, "rig i/o: not running (phase %s)", RigIoPhaseName(io_->Phase()));
    io_health_ = {HealthLevel::kFault, uint16_t(FaultCode::kCount), reason_};
  }
}

void CanRigBackend::Read(double t_s, runtime::RigReadings& out) noexcept {
  now_s_ = clock_->AtLoopTime(t_s);
  for (CanBus* b : buses_) b->SetUnstampedTime(now_s_);
  io_->ProcessRx(now_s_);
  const double off_s = now_s_ - t_s;  // bus clock - loop clock, this cycle
  const RigIoInputs& in = io_->Inputs();
  out.t_s = t_s;
  for (Foot f : kFeet) {
    const FootIo& fi = in.foot[f];
    runtime::FootReading& fr = out.foot[Index(f)];
    const PerAxis<runtime::AxisReading*> axes{{&fr.x, &fr.z}};
    for (Axis a : kAxes) {
      const cia402::DriveStatus& d = fi.axis[a].drive;
      const AxisMap& m = axis_[f][a];
      runtime::AxisReading& r = *axes[a];
      r.position_m = m.direction * d.position_m + m.offset_m;
      r.velocity_mps = m.direction * (m.velocity_every_cycle ? d.velocity_mps : d.velocity_from_position_mps);
      r.limit_min = m.direction > 0 ? d.limit_negative : d.limit_positive;
      r.limit_max = m.direction > 0 ? d.limit_positive : d.limit_negative;
      r.drive_fault = d.state == cia402::DriveState::kFault || d.state == cia402::DriveState::kFaultReactionActive;
      r.enabled = d.state == cia402::DriveState::kOperationEnabled;
    }
    const ati::AtiReading& s = fi.force;
    double ws[6], wr[6];
    for (int i = 0; i < 6; ++i) ws[i] = s.wrench[i];
    ati_[f]->SensorToRig(ws, wr);
    fr.force.fx_N = wr[0];
    fr.force.fy_N = wr[1];
    fr.force.fz_N = wr[2];
    fr.force.tx_Nm = wr[3];
    fr.force.ty_Nm = wr[4];
    fr.force.tz_Nm = wr[5];
    fr.force.stamp_s = s.t_s - off_s;
    force_rx_s_[f] = s.t_s;
    force_seq_[f] = s.valid ? s.seq : 0;
    fr.force.seq = uint32_t(s.seq);
    fr.force.status = s.status;
    fr.force.health = s.valid ? ati::StatusHealth(s.status) : Health{};
    fr.force.valid = s.valid;
  }
  out.estop_heartbeat_s =
      in.estop_last_s >= 0 ? in.estop_last_s - off_s : std::numeric_limits<double>::quiet_NaN();
  out.estop_pressed = in.estop_pressed;
  UpdateIoHealth();
  out.io = io_health_;
}

void CanRigBackend::Write(double, const runtime::RigCommands& commands) noexcept {
  RigIoCommands c;
  for (RigAxis a : kRigAxes) {
    // Rig frame -> drive frame; the supervisor has judged and limited the command (no second clamp here).
    const runtime::AxisCommand& ac = commands.axis[a.Ordinal()];
    c.v_drive_mps[a] = axis_[a].direction * (ac.enable ? ac.velocity_mps : 0.0);
  }
  io_->SetCommands(c);
  io_->ProcessTx(now_s_);
  // The RPDOs just sent carry the command computed from this cycle's readings: time each new reading to them.
  const double sent_s = clock_->Now();
  for (Foot f : kFeet) {
    if (force_seq_[f] == 0 || force_seq_[f] == counted_seq_[f]) continue;
    counted_seq_[f] = force_seq_[f];
    latency_->Add((sent_s - force_rx_s_[f]) * 1e6);
  }
}

LatencyFigures CanRigBackend::ForceToCommandLatency() const {
  LatencyFigures l;
  l.samples = latency_->count();
  if (l.samples == 0) return l;
  l.median_us = latency_->Quantile(0.5);
  l.p99_us = latency_->Quantile(0.99);
  l.max_us = latency_->max_us();
  return l;
}

}  // namespace forcebot::can
