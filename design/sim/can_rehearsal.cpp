// The CAN rehearsal backend: the simulated rig behind simulated CAN devices (see can_rehearsal.hpp).
#include "design/sim/can_rehearsal.hpp"

#include <algorithm>

#include "control/can/bus_plan.hpp"
#include "control/can/can_json.hpp"
#include "control/can/sim_can_devices.hpp"
#include "control/common/input_error.hpp"

namespace forcebot::sim {

// One axis: the simulated drive, its layout entry and the drivetrain's metres per encoder count.
struct CanRehearsal::AxisLink {
  can::cia402::SimDrive* drive = nullptr;
  RigAxis axis;
  double direction = 1, offset_m = 0, m_per_count = 1;
};

struct CanRehearsal::SensorLink {
  can::ati::SimAti* sensor = nullptr;
  const can::AtiLayout* layout = nullptr;
  Foot foot = Foot::kRight;
};

CanRehearsal::CanRehearsal(const profile::RigProfile& profile, const can::BusLayout& layout, SimRig& plant,
                           bool dry_run)
    : layout_(layout), plant_(plant), dry_run_(dry_run) {
  devices_ = std::make_unique<can::SimCanDevices>(layout_);
  clock_ = std::make_unique<can::SimCanClock>(*devices_);
  can::CanBackendOptions bo = can::BackendOptionsFromProfile(profile, dry_run);
  backend_ = std::make_unique<can::CanRigBackend>(layout_, devices_->Buses(), clock_.get(), bo);
  for (const auto& bus : layout_.buses) {
    for (const auto& d : bus.drives) {
      const can::cia402::DriveUnits& u = d.axis == Axis::kX ? bo.io.units_x : bo.io.units_z;
      AxisLink l;
      l.drive = &devices_->Drive(d.foot, d.axis);
      l.axis = {d.foot, d.axis};
      l.direction = d.direction;
      l.offset_m = d.position_offset_m;
      l.m_per_count = u.MetresPerCount();
      l.drive->FollowPlant(true);
      axes_.push_back(l);
    }
    for (const auto& a : bus.ati) sensors_.push_back({&devices_->Ati(a.foot), &a, a.foot});
  }
  clock_->after_step = [this](double) { PlantStep(); };
}

CanRehearsal::~CanRehearsal() = default;

bool CanRehearsal::Start(std::string& error) {
  if (!plant_.Start(error)) return false;
  running_ = false;
  have_prev_ = false;
  // The devices answer the start-up with the platforms where the plant starts, and no load on them.
  plant_.Read(0.0, plant_readings_);
  FeedDevices(false);
  return backend_->Start(error);
}

void CanRehearsal::Read(double t_s, runtime::RigReadings& out) noexcept {
  loop_t_s_ = t_s;
  if (!running_) {
    running_ = true;
    load_t0_s_ = clock_->Now() + backend_->CycleSeconds();  // this cycle's bus time (AtLoopTime advances one cycle)
    wire0_.clear();
    for (std::size_t i = 0; i < devices_->NumBuses(); ++i) {
      const std::uint64_t* w = devices_->Bus(i).WireFramesByDlc();
      wire0_.emplace_back(w, w + 9);
    }
  }
  backend_->Read(t_s, out);  // advances the devices (and the plant, PlantStep) to this cycle's bus time
}

void CanRehearsal::Write(double t_s, const runtime::RigCommands& commands) noexcept {
  backend_->Write(t_s, commands);
}

void CanRehearsal::PlantStep() noexcept {
  if (!running_ || dry_run_) return;  // a dry run never enables a drive: the plant stays frozen, the user off
  // v_rig = direction * commanded counts/s * m/count; the drives hold (enabled) whatever their CiA 402 state says:
  // a drive that is not enabled commands 0.
  for (const AxisLink& l : axes_) {
    runtime::AxisCommand& c = plant_commands_.axis[l.axis.Ordinal()];
    c.velocity_mps = l.direction * l.drive->CommandedVelocityCountsPerS() * l.m_per_count;
    c.enable = true;
  }
  if (have_prev_) {
    plant_commands_.t_s = prev_loop_t_s_;
    plant_.Write(prev_loop_t_s_, plant_commands_);
  }
  plant_.Read(loop_t_s_, plant_readings_);
  prev_loop_t_s_ = loop_t_s_;
  have_prev_ = true;
  FeedDevices(true);
}

void CanRehearsal::FeedDevices(bool user_on) noexcept {
  for (const AxisLink& l : axes_) {
    const runtime::FootReading& fr = plant_readings_.foot[Index(l.axis.foot)];
    const runtime::AxisReading& a = l.axis.axis == Axis::kX ? fr.x : fr.z;
    const double x_drive_m = (a.position_m - l.offset_m) / l.direction;
    const double v_drive_mps = a.velocity_mps / l.direction;
    l.drive->SetFeedback(x_drive_m / l.m_per_count, v_drive_mps / l.m_per_count);
    // 0x60FD bit 0 = negative limit, bit 1 = positive; the rig's lower switch is the drive's negative one when
    // direction = +1.
    const bool neg = l.direction > 0 ? a.limit_min : a.limit_max;
    const bool pos = l.direction > 0 ? a.limit_max : a.limit_min;
    l.drive->SetDigitalInputs((neg ? 1u : 0u) | (pos ? 2u : 0u));
  }
  for (const SensorLink& s : sensors_) {
    const runtime::ForceReading& f = plant_readings_.foot[Index(s.foot)].force;
    double rig[6] = {0, 0, 0, 0, 0, 0};
    if (user_on && f.valid) {
      rig[0] = f.fx_N, rig[1] = f.fy_N, rig[2] = f.fz_N;
      rig[3] = f.tx_Nm, rig[4] = f.ty_Nm, rig[5] = f.tz_Nm;
    }
    double sensor[6];
    s.layout->RigToSensor(rig, sensor);
    can::ati::Wrench w;
    for (int i = 0; i < 6; ++i) w[i] = sensor[i];
    s.sensor->SetWrench(w);
  }
}

void CanRehearsal::MeasureBusLoad() {
  const double window_s = clock_->Now() - load_t0_s_;
  const can::BusPlan plan = can::PlanBuses(layout_);
  bus_load_.clear();
  for (std::size_t i = 0; i < devices_->NumBuses() && i < wire0_.size(); ++i) {
    const std::uint64_t* w = devices_->Bus(i).WireFramesByDlc();
    double bits = 0;
    std::uint64_t frames = 0;
    for (int dlc = 0; dlc <= 8; ++dlc) {
      const std::uint64_t n = w[dlc] - wire0_[i][static_cast<std::size_t>(dlc)];
      frames += n;
      bits += double(n) * can::WorstCaseFrameBits(dlc);
    }
    CanBusLoad l;
    l.bus = layout_.buses[i].name;
    l.planned_load = plan.buses[i].load;
    l.window_s = window_s;
    l.frames = frames;
    l.measured_load = window_s > 0 ? bits / (layout_.buses[i].bitrate_bps * window_s) : 0.0;
    bus_load_.push_back(l);
  }
}

void CanRehearsal::Stop() {
  if (running_) MeasureBusLoad();
  running_ = false;  // the plant freezes; the user steps off the platforms
  FeedDevices(false);
  backend_->Stop();
  plant_.Stop();
}

can::CanReport CanRehearsal::TypedReport() const {
  can::CanReport r = backend_->Report();
  r.backend = "can-sim";
  r.bus_load = bus_load_;
  return r;
}

nlohmann::json CanRehearsal::Report() const { return can::ToJson(TypedReport()); }

void CanRehearsal::InjectBusOff(int bus) {
  if (bus >= 0 && static_cast<std::size_t>(bus) < layout_.buses.size()) devices_->Bus(static_cast<std::size_t>(bus)).InjectBusOff(false);
}

}  // namespace forcebot::sim
