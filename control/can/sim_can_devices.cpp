// The simulated CAN side of a rig (see sim_rig.hpp).
#include "control/can/sim_can_devices.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "control/can/candump.hpp"

namespace forcebot::can {

SimCanDevices::SimCanDevices(const BusLayout& layout, uint32_t serial_base) : layout_(layout) {
  for (const auto& e : layout_.buses) {
    auto bus = std::make_unique<MemoryBus>(e.name, e.bitrate_bps);
    for (const auto& d : e.drives) {
      cia402::SimDriveConfig c;
      c.node_id = d.node_id;
      c.serial = serial_base + uint32_t(d.node_id);
      c.device_name = "SimDrive " + std::to_string(d.node_id);
      drives_.push_back(std::make_unique<cia402::SimDrive>(c));
      drive_key_.push_back({d.foot, d.axis});
      bus->Attach(drives_.back().get());
    }
    for (const auto& a : e.ati) {
      ati::SimAtiConfig c;
      c.base_id = a.base_id;
      c.cal = ati::MakeDemoCalibration(a.foot == Foot::kRight ? "FT-R-001" : "FT-L-002");
      const int16_t off[6] = {int16_t(a.foot == Foot::kRight ? 120 : -60), -80, 300, -15, 44, -210};
      std::memcpy(c.sg_offset, off, sizeof off);
      atis_.push_back(std::make_unique<ati::SimAti>(c));
      ati_foot_.push_back(a.foot);
      bus->Attach(atis_.back().get());
    }
    if (e.estop.present) {
      estop_ = std::make_unique<SimEstop>(e.estop.id, e.estop.dlc, e.estop.period_s);
      bus->Attach(estop_.get());
    }
    buses_.push_back(std::move(bus));
  }
}

std::vector<CanBus*> SimCanDevices::Buses() {
  std::vector<CanBus*> out;
  for (auto& b : buses_) out.push_back(b.get());
  return out;
}

cia402::SimDrive& SimCanDevices::Drive(Foot f, Axis a) {
  for (size_t i = 0; i < drives_.size(); ++i) {
    if (drive_key_[i] == RigAxis{f, a}) return *drives_[i];
  }
  throw std::out_of_range(std::string("SimCanDevices: no drive for foot ") + FootName(f) + " axis " + AxisName(a));
}

ati::SimAti& SimCanDevices::Ati(Foot f) {
  for (size_t i = 0; i < atis_.size(); ++i) {
    if (ati_foot_[i] == f) return *atis_[i];
  }
  throw std::out_of_range(std::string("SimCanDevices: no ATI sensor for foot ") + FootName(f));
}

std::vector<cia402::SimDrive*> SimCanDevices::Drives() {
  std::vector<cia402::SimDrive*> out;
  for (auto& d : drives_) out.push_back(d.get());
  return out;
}

void SimCanDevices::SetTime(double t_s) {
  for (auto& b : buses_) b->SetTime(t_s);
}

void SimCanDevices::EnableTrace(bool on) {
  for (auto& b : buses_) b->EnableTrace(on);
}

std::string SimCanDevices::CandumpCapture() const {
  struct Line {
    double t;
    size_t bus, seq;
    const CanFrame* f;
  };
  std::vector<Line> lines;
  for (size_t i = 0; i < buses_.size(); ++i) {
    const auto& tr = buses_[i]->Trace();
    for (size_t k = 0; k < tr.size(); ++k) lines.push_back({tr[k].frame.t_s, i, k, &tr[k].frame});
  }
  std::stable_sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) { return a.t < b.t; });
  std::string out;
  for (const auto& l : lines) out += FormatCandumpLine(*l.f, layout_.buses[l.bus].interface) + "\n";
  return out;
}

double SimCanClock::Tick(double cycle_s) {
  cycle_s_ = cycle_s;
  in_loop_ = false;
  Advance(t_s_ + cycle_s);
  return t_s_;
}

double SimCanClock::AtLoopTime(double loop_t_s) noexcept {
  if (!in_loop_) {
    offset_s_ = t_s_ + cycle_s_ - loop_t_s;
    in_loop_ = true;
  }
  Advance(offset_s_ + loop_t_s);
  return t_s_;
}

void SimCanClock::Advance(double t_s) noexcept {
  t_s_ = t_s;
  if (before_step) before_step(t_s);  // an exception here ends the (test) program: noexcept
  rig_.SetTime(t_s);
  if (after_step) after_step(t_s);
}

}  // namespace forcebot::can
