// The loop side of the VR link. See link.hpp.
#include "control/vr/link.hpp"

#include <cmath>

#include "control/runtime/loop.hpp"

namespace forcebot::vr {

VrLink::VrLink(std::size_t input_capacity) { records_.reserve(input_capacity); }

void VrLink::BeforeStep(double t_s, control::ControllerInput& in, runtime::CycleRequests& requests) noexcept {
  const std::uint64_t hb = heartbeats_.load(std::memory_order_relaxed);
  if (hb != heartbeats_seen_) {
    heartbeats_seen_ = hb;
    heartbeat_t_s_ = t_s;
  }
  in.vr_heartbeat_t_s = heartbeat_t_s_;
  // Inputs: a bounded number per cycle (the queue holds at most 255; the server's rate limit keeps it short).
  VrInput v;
  for (int n = 0; n < 16 && inputs_.TryPop(v); ++n) {
    if (v.kind == InputKind::kStepHeight) step_height_m_[v.foot & 1u] = v.value;
    if (v.kind == InputKind::kSlope) requests.slope_deg = v.value;
    if (records_.size() < records_.capacity()) {  // within capacity: no allocation
      records_.push_back({t_s, v.kind, v.foot, v.value, v.vr_t_s, v.contact, stance_[v.foot & 1u]});
    } else {
      ++records_dropped_;
    }
  }
  // The supervisor judges the link (kVrLinkLost); here only the terrain's part of the reaction: with the link lost,
  // the VR side's terrain is forgotten and the virtual ground is flat until the VR side says otherwise again.
  if (link_lost_) {
    step_height_m_ = {0.0, 0.0};
    requests.slope_deg = 0.0;
    link_lost_ = false;
  }
  // The height goes to the foot that lands next: the one in swing (both in swing: the one that left first).
  int swing = -1;
  for (int f = 0; f < 2; ++f)
    if (!stance_[static_cast<std::size_t>(f)] &&
        (swing < 0 || time_in_phase_s_[static_cast<std::size_t>(f)] > time_in_phase_s_[static_cast<std::size_t>(swing)]))
      swing = f;
  if (swing >= 0 && std::isfinite(step_height_m_[static_cast<std::size_t>(swing)]))
    in.next_step_height_m = step_height_m_[static_cast<std::size_t>(swing)];
}

void VrLink::Attach(runtime::RigController* controller) noexcept {
  std::lock_guard<std::mutex> lock(controller_mutex_);
  controller_ = controller;
  if (controller_ && stop_pending_) controller_->RequestStop(control::StopCause::kVr);
  stop_pending_ = stop_pending_ && !controller_;
}

void VrLink::RequestStop() noexcept {
  std::lock_guard<std::mutex> lock(controller_mutex_);
  if (controller_) {
    controller_->RequestStop(control::StopCause::kVr);
  } else {
    stop_pending_ = true;
  }
}

void VrLink::AfterStep(double t_s, const runtime::RigReadings& r, const control::ControllerOutput& out) noexcept {
  link_lost_ = (out.present_mask & control::FaultBit(control::FaultCode::kVrLinkLost)) != 0;
  VrSnapshot& s = snapshots_.Back();
  s.seq = ++seq_;
  s.t_s = t_s;
  s.mono_s = runtime::MonotonicNow_s();
  for (Foot foot : kFeet) {
    const std::size_t f = Index(foot);
    const runtime::FootReading& fr = r.foot[f];
    const control::FootOutput& fo = out.foot[foot];
    FootSnapshot& fs = s.feet[f];
    fs.x_m = fr.x.position_m;
    fs.z_m = fr.z.position_m;
    fs.vx_mps = fr.x.velocity_mps;
    fs.vz_mps = fr.z.velocity_mps;
    fs.fx_N = fr.force.fx_N;
    fs.fz_N = fr.force.fz_N;
    fs.stance = fo.phase == control::Phase::kStance;
    fs.next_step_height_m = step_height_m_[f];
    stance_[f] = fs.stance;
    time_in_phase_s_[f] = fo.time_in_phase_s;
    if (fo.heel_strike || fo.toe_off) {
      events_[event_count_ % VrSnapshot::kEventRing] = {static_cast<std::uint8_t>(f),
                                                        fo.heel_strike ? EventKind::kHeelStrike : EventKind::kToeOff,
                                                        fo.event_t_s};
      ++event_count_;
    }
  }
  s.walk_speed_mps = out.walk_speed_mps;
  s.travel_x_m = out.travel_x_m;
  s.travel_z_m = out.travel_z_m;
  s.fault = static_cast<std::uint8_t>(out.fault);
  s.stop_cause = static_cast<std::uint8_t>(out.stop_cause);
  s.mode = static_cast<std::uint8_t>(out.mode);
  s.event_count = event_count_;
  s.events = events_;
  snapshots_.Publish();
}

}  // namespace forcebot::vr
