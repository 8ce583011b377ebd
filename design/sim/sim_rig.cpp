// The simulated rig backend (equations and conventions in sim_rig.hpp). Read/Write per control cycle,
// the plant per substep; m, m/s, N, s.
#include "design/sim/sim_rig.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "control/common/input_error.hpp"
#include "design/gantry/gantry_model.hpp"
#include "design/gantry/gantry_params_from_profile.hpp"

namespace forcebot::sim {

namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kMaxAdvance_s = 10.0;  // a Read integrates at most this much (a longer gap is cut)

void Require(bool ok, const char* key, double value, const char* rule) {
  if (ok) return;
  std::ostringstream msg;
  msg << "profile: " << key << " = " << value << ": " << rule;
  throw InputError(msg.str());
}
void RequirePositive(const char* key, double v) { Require(std::isfinite(v) && v > 0, key, v, "must be > 0"); }
void RequireNonNegative(const char* key, double v) { Require(std::isfinite(v) && v >= 0, key, v, "must be >= 0"); }

void Inverse2(const double a[2][2], double out[2][2]) {
  const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  if (!(std::abs(det) > 0) || !std::isfinite(det)) throw std::logic_error("sim rig: singular 2x2 mass matrix");
  out[0][0] = a[1][1] / det;
  out[0][1] = -a[0][1] / det;
  out[1][0] = -a[1][0] / det;
  out[1][1] = a[0][0] / det;
}
void Mul2(const double a[2][2], const double b[2][2], double out[2][2]) {
  double r[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) out[i][j] = r[i][j];
}
Vec2 Mul2(const double a[2][2], const Vec2& v) { return {a[0][0] * v.x + a[0][1] * v.z, a[1][0] * v.x + a[1][1] * v.z}; }

std::uint64_t FootSeed(std::uint64_t seed, int foot) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(foot + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

SimRig::SimRig(const profile::RigProfile& profile, const SimOptions& options) : profile_(profile), options_(options) {
  Build(profile, UserMotion{});
}

SimRig::SimRig(const profile::RigProfile& profile, const UserMotion& motion, const SimOptions& options)
    : profile_(profile), options_(options) {
  Build(profile, motion);
}

SimRig::~SimRig() = default;

void SimRig::Build(const profile::RigProfile& pr, const UserMotion& motion) {
  const SimOptions& o = options_;
  RequirePositive("control.period_s", pr.control.period_s);
  RequireNonNegative("axes.x.velocity_loop.delay_s", pr.x.velocity_loop.delay_s);
  RequireNonNegative("axes.z.velocity_loop.delay_s", pr.z.velocity_loop.delay_s);
  RequireNonNegative("axes.x.mechanics.coulomb_friction_N", pr.x.mechanics.coulomb_friction_N);
  RequireNonNegative("axes.z.mechanics.coulomb_friction_N", pr.z.mechanics.coulomb_friction_N);
  RequireNonNegative("axes.x.mechanics.viscous_friction_Ns_per_m", pr.x.mechanics.viscous_friction_Ns_per_m);
  RequireNonNegative("axes.z.mechanics.viscous_friction_Ns_per_m", pr.z.mechanics.viscous_friction_Ns_per_m);
  Require(std::isfinite(pr.x.limits.min_m) && std::isfinite(pr.x.limits.max_m) && pr.x.limits.min_m < pr.x.limits.max_m,
          "axes.x.limits.max_m", pr.x.limits.max_m, "must be finite and > axes.x.limits.min_m");
  Require(std::isfinite(pr.z.limits.min_m) && std::isfinite(pr.z.limits.max_m) && pr.z.limits.min_m < pr.z.limits.max_m,
          "axes.z.limits.max_m", pr.z.limits.max_m, "must be finite and > axes.z.limits.min_m");
  RequirePositive("sensor.stiffness_N_per_m", pr.sensor.stiffness_N_per_m);
  RequireNonNegative("sensor.damping_Ns_per_m", pr.sensor.damping_Ns_per_m);
  RequireNonNegative("sensor.noise_N", pr.sensor.noise_N);
  RequireNonNegative("sensor.quantisation_N", pr.sensor.quantisation_N);
  Require(pr.sensor.latency_cycles >= 0 && pr.sensor.latency_cycles <= 1000, "sensor.latency_cycles",
          pr.sensor.latency_cycles, "must be in [0, 1000]");
  RequirePositive("user.mass_kg", pr.user.mass_kg);
  RequireNonNegative("user.leg_stiffness_N_per_m", pr.user.leg_stiffness_N_per_m);
  RequireNonNegative("user.leg_damping_Ns_per_m", pr.user.leg_damping_Ns_per_m);
  RequireNonNegative("user.leg_mass_kg", pr.user.leg_mass_kg);
  RequirePositive("safety.estop_heartbeat_period_s", pr.safety.estop_heartbeat_period_s);
  Require(std::isfinite(pr.workspace.x_center_m), "workspace.x_center_m", pr.workspace.x_center_m, "must be finite");
  Require(std::isfinite(pr.workspace.ground_z_m), "workspace.ground_z_m", pr.workspace.ground_z_m, "must be finite");
  RequirePositive("(sim option) time_scale", o.time_scale);
  RequirePositive("(sim option) substep_s", o.substep_s);
  RequireNonNegative("(sim option) foot_plate_mass_kg", o.foot_plate_mass_kg);
  RequireNonNegative("(sim option) limit_switch_travel_m", o.limit_switch_travel_m);
  RequirePositive("(sim option) coulomb_smoothing_mps", o.coulomb_smoothing_mps);
  Require(std::isfinite(o.start_t_s), "(sim option) start_t_s", o.start_t_s, "must be finite");
  plate_mass_kg_ = pr.user.leg_mass_kg + o.foot_plate_mass_kg;
  RequirePositive("user.leg_mass_kg + (sim option) foot_plate_mass_kg", plate_mass_kg_);

  period_s_ = pr.control.period_s;
  drive_params_[0] = DriveParamsFromAxis(pr.x, "x", o.drive);
  drive_params_[1] = DriveParamsFromAxis(pr.z, "z", o.drive);
  k_rubber_ = pr.sensor.stiffness_N_per_m;
  c_rubber_ = pr.sensor.damping_Ns_per_m;
  limit_min_[0] = pr.x.limits.min_m;
  limit_max_[0] = pr.x.limits.max_m;
  limit_min_[1] = pr.z.limits.min_m;
  limit_max_[1] = pr.z.limits.max_m;
  hb_period_s_ = pr.safety.estop_heartbeat_period_s;

  // Substep: h = period / n, n = ceil(period / h_max).
  double h_max = std::min({o.substep_s, pr.x.velocity_loop.tau_s / 50, pr.z.velocity_loop.tau_s / 50,
                           0.1 / std::sqrt(k_rubber_ / plate_mass_kg_)});
  if (c_rubber_ > 0) h_max = std::min(h_max, 0.2 * plate_mass_kg_ / c_rubber_);
  const double n_sub = std::max(1.0, std::ceil(period_s_ / h_max - 1e-9));
  h_nominal_s_ = period_s_ / n_sub;

  delay_cycles_[0] = static_cast<int>(std::lround(pr.x.velocity_loop.delay_s / period_s_));
  delay_cycles_[1] = static_cast<int>(std::lround(pr.z.velocity_loop.delay_s / period_s_));
  Require(delay_cycles_[0] <= 1000 && delay_cycles_[1] <= 1000, "axes.*.velocity_loop.delay_s",
          std::max(pr.x.velocity_loop.delay_s, pr.z.velocity_loop.delay_s), "must be <= 1000 control periods");
  ring_slots_ = static_cast<std::size_t>(std::max(delay_cycles_[0], delay_cycles_[1])) + 1;
  initial_cmd_.velocity_mps = 0;
  initial_cmd_.enable = o.start_enabled;
  cmd_ring_.assign(ring_slots_ * 4, initial_cmd_);

  // Gantry (Simbody) and its forward dynamics taken apart: a = a0 + Minv F_act + MinvL F_load at v = 0.
  gantry::GantryParams gp = gantry::GantryParamsFromProfile(pr, kGravity_mps2);
  gp.coulomb_smoothing_mps = o.coulomb_smoothing_mps;
  gantry_ = std::make_unique<gantry::GantryModel>(gp);
  const gantry::GantryState rest{{0, 0}, {0, 0}};
  const gantry::AxisPair a0 = gantry_->ForwardDynamics(rest, {0, 0}, {0, 0});
  double minv[2][2], minv_l[2][2];
  for (int j = 0; j < 2; ++j) {
    const gantry::AxisPair unit{j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0};
    const gantry::AxisPair aa = gantry_->ForwardDynamics(rest, unit, {0, 0});
    const gantry::AxisPair al = gantry_->ForwardDynamics(rest, {0, 0}, unit);
    minv[0][j] = aa.x - a0.x;
    minv[1][j] = aa.z - a0.z;
    minv_l[0][j] = al.x - a0.x;
    minv_l[1][j] = al.z - a0.z;
  }
  double ms[2][2];
  Inverse2(minv, ms);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) mr_[i][j] = ms[i][j] + (i == j ? drive_params_[i].reflected_mass_kg : 0.0);
  Inverse2(mr_, G_);
  Mul2(G_, ms, GMs_);
  Mul2(GMs_, minv_l, GL_);
  const Vec2 g0 = Mul2(GMs_, Vec2{a0.x, a0.z});
  g0_[0] = g0.x;
  g0_[1] = g0.z;
  // Check the linear form against Simbody's forward dynamics at moving states (friction on).
  const struct {
    gantry::GantryState s;
    gantry::AxisPair f, l;
  } checks[] = {{{{0.21, 0.33}, {0.8, -0.45}}, {350, 1200}, {-40, -900}},
                {{{-0.37, 0.05}, {-1.6, 0.02}}, {-900, 80}, {25, -60}}};
  for (const auto& c : checks) {
    const gantry::AxisPair as = gantry_->ForwardDynamics(c.s, c.f, c.l);
    const Vec2 simbody = Mul2(GMs_, Vec2{as.x, as.z});
    const gantry::AxisPair fr = gantry_->Friction(c.s.v_mps);
    const Vec2 lin_act = Mul2(G_, Vec2{c.f.x - fr.x, c.f.z - fr.z});
    const Vec2 lin_load = Mul2(GL_, Vec2{c.l.x, c.l.z});
    const Vec2 lin{g0_[0] + lin_act.x + lin_load.x, g0_[1] + lin_act.z + lin_load.z};
    const auto close = [](double u, double v) { return std::abs(u - v) <= 1e-9 * std::max(1.0, std::abs(v)); };
    if (!close(lin.x, simbody.x) || !close(lin.z, simbody.z))
      throw std::logic_error("sim rig: linear plant differs from Simbody's forward dynamics");
  }

  SensorParams sp;
  sp.noise_N = pr.sensor.noise_N;
  sp.quantisation_N = pr.sensor.quantisation_N;
  sp.latency_cycles = pr.sensor.latency_cycles;
  sensors_.clear();
  sensors_.emplace_back(sp, FootSeed(o.seed, 0));
  sensors_.emplace_back(sp, FootSeed(o.seed, 1));

  law_.leg_stiffness_N_per_m = pr.user.leg_stiffness_N_per_m;
  law_.leg_damping_Ns_per_m = pr.user.leg_damping_Ns_per_m;
  law_.leg_mass_kg = pr.user.leg_mass_kg;
  law_.swing_blend_fraction = o.swing_blend_fraction;
  Require(std::isfinite(o.swing_blend_fraction) && o.swing_blend_fraction > 0 && o.swing_blend_fraction <= 1,
          "(sim option) swing_blend_fraction", o.swing_blend_fraction, "must be in (0, 1]");

  UserModel& um = user_model_;
  um = UserModel{};
  um.mass_kg = pr.user.mass_kg;
  um.leg_stiffness_N_per_m = pr.user.leg_stiffness_N_per_m;
  um.leg_damping_Ns_per_m = pr.user.leg_damping_Ns_per_m;
  um.leg_mass_kg = pr.user.leg_mass_kg;
  um.leg_stiffness_min_N_per_m = pr.user.leg_stiffness_min_N_per_m;
  um.leg_stiffness_max_N_per_m = pr.user.leg_stiffness_max_N_per_m;
  um.leg_damping_min_Ns_per_m = pr.user.leg_damping_min_Ns_per_m;
  um.leg_damping_max_Ns_per_m = pr.user.leg_damping_max_Ns_per_m;
  um.foot_plate_mass_kg = o.foot_plate_mass_kg;
  um.rubber_stiffness_N_per_m = k_rubber_;
  um.rubber_damping_Ns_per_m = c_rubber_;
  um.time_scale = o.time_scale;
  um.stance_blend_trial_s = o.stance_blend_trial_s;
  um.weight_share_ramp_trial_s = o.weight_share_ramp_trial_s;
  um.swing_blend_fraction = o.swing_blend_fraction;
  um.law =
      "F_x = K_leg (x_ref - x_foot) + C_leg (vx_ref - vx_foot) + m_leg ax_ref - s grf_x; "
      "F_z = (1 - w) [K_leg (z_ref - z_foot) + C_leg (vz_ref - vz_foot) + m_leg az_ref] - s grf_z "
      "(stance load; weight share where no plate); reference = trial placed on the rig, time / K, adapted to a "
      "flat-strapped plate: stance no-slip on the belt from the landing point and flat on the ground; swing x "
      "leaves the belt continuously and covers the extra distance within the trial's own peak swing speed, "
      "swing z lifts from the foot's toe-off height and lands on the landing ground; after the trial the user stands "
      "(stance feet stop sliding, a swing foot is set down, the weight shared; design/sim/virtual_user.hpp)";

  has_user_ = !motion.empty();
  if (has_user_) {
    PlacementParams pp;
    pp.x_center_m = pr.workspace.x_center_m;
    pp.ground_z_m = pr.workspace.ground_z_m;
    pp.time_scale = o.time_scale;
    pp.user_mass_kg = pr.user.mass_kg;
    pp.trial_start_s = std::isnan(o.trial_start_s) ? (motion.foot[0].t_s.empty() ? 0.0 : motion.foot[0].t_s[0])
                                                    : o.trial_start_s;
    pp.stance_blend_trial_s = o.stance_blend_trial_s;
    pp.weight_share_ramp_trial_s = o.weight_share_ramp_trial_s;
    pp.swing_blend_fraction = o.swing_blend_fraction;
    motion_ = PlaceUserMotion(motion, pp);
    um.active = true;
    um.source = motion.source;
    um.subject_mass_kg = motion.subject_mass_kg;
    um.mass_scale = motion_.mass_scale;
    um.trial_start_s = motion_.trial_start_s;
    um.duration_s = motion_.duration_s;
    um.walking_speed_trial_mps = motion.walking_speed_mps;
    um.walking_speed_mps = motion_.walking_speed_mps;
    um.x_offset_m = motion_.x_offset_m;
    for (int f = 0; f < 2; ++f) {
      um.z_offset_m[f] = motion_.foot[f].z_offset_m;
      um.stance_z_tm_m[f] = motion_.foot[f].stance_z_tm_m;
      um.weight_share_samples[f] = static_cast<int>(
          std::count(motion_.foot[f].weight_share.begin(), motion_.foot[f].weight_share.end(), std::uint8_t{1}));
    }
  }
  for (int f = 0; f < 2; ++f) foot_[f].landing = LandingState{};
}

FootRef SimRig::ReferenceAt(int foot, double t_s) const noexcept {
  const int f = foot & 1;
  if (!has_user_) return FootRef{foot_[f].q.x, foot_[f].q.z, 0, 0, 0, 0};
  const double t_rel = t_s - options_.start_t_s;
  return Reference(foot_[f], SampleFoot(motion_, f, t_rel), t_rel);
}

FootRef SimRig::Reference(const FootState& f, const UserSample& s, double t_rel_s) const noexcept {
  return UserReference(law_, s, f.landing, profile_.workspace.ground_z_m, motion_.walking_speed_mps, t_rel_s);
}

std::string SimRig::UserModelJson() const { return sim::UserModelJson(user_model_); }

Vec2 SimRig::HoldForce(const Vec2& plate_force_N) const {
  // 0 = g0 + G F_act + GL F  ->  F_act = -(M + R) (g0 + GL F)
  const Vec2 gl = Mul2(GL_, plate_force_N);
  return Mul2(mr_, Vec2{-(g0_[0] + gl.x), -(g0_[1] + gl.z)});
}

Vec2 SimRig::RubberForce(const FootState& f) const noexcept {
  return {k_rubber_ * (f.p.x - f.q.x) + c_rubber_ * (f.u.x - f.v.x),
          k_rubber_ * (f.p.z - f.q.z) + c_rubber_ * (f.u.z - f.v.z)};
}

void SimRig::ResetFoot(int fi, double x_m, double z_m, bool prime_sensor) {
  FootState& f = foot_[fi];
  f.q = {std::clamp(x_m, limit_min_[0], limit_max_[0]), std::clamp(z_m, limit_min_[1], limit_max_[1])};
  f.v = {0, 0};
  const double t_rel = t_prev_s_ - options_.start_t_s;
  Vec2 plate_force = f.user_extra_N;
  if (has_user_) {
    f.sample = SampleFoot(motion_, fi, t_rel);
    f.was_stance = f.sample.stance;
    // The foot is where the platform is: a stance foot stands there (anchor), a swing foot lifts from there.
    f.landing.x_anchor_m = f.q.x;
    f.landing.t_anchor_s = t_rel;
    f.landing.x_takeoff_m = f.q.x;
    f.landing.dz_takeoff_m = f.q.z - f.sample.z_m;
    f.ref = Reference(f, f.sample, t_rel);
    // Static part at the reference: the foot exactly on its trajectory (feed-forward and stance load only).
    const Vec2 uf = UserForce(law_, f.sample, f.ref, {f.ref.x_m, f.ref.z_m}, {f.ref.vx_mps, f.ref.vz_mps});
    plate_force.x += uf.x;
    plate_force.z += uf.z;
  }
  // The rubber carries the plate force statically: p - q = F / k.
  f.p = {f.q.x + plate_force.x / k_rubber_, f.q.z + plate_force.z / k_rubber_};
  f.u = {0, 0};
  const Vec2 hold = HoldForce({plate_force.x + f.external_N.x, plate_force.z + f.external_N.z});
  const int ax = 2 * fi;
  DriveReset(drive_params_[0], f.drive[0], f.q.x, hold.x, initial_cmd_.enable && !drive_fault_[ax]);
  DriveReset(drive_params_[1], f.drive[1], f.q.z, hold.z, initial_cmd_.enable && !drive_fault_[ax + 1]);
  f.drive[0].fault = drive_fault_[ax];
  f.drive[1].fault = drive_fault_[ax + 1];
  f.user_force_N = plate_force;
  f.actuator_N = hold;
  if (prime_sensor) sensors_[static_cast<std::size_t>(fi)].Prime(t_prev_s_, period_s_, plate_force.x, plate_force.z);
}

bool SimRig::Start(std::string& error) {
  error.clear();
  t_prev_s_ = options_.start_t_s;
  writes_ = 0;
  std::fill(cmd_ring_.begin(), cmd_ring_.end(), initial_cmd_);
  hb_last_s_ = options_.start_t_s;
  substeps_ = 0;
  for (int f = 0; f < 2; ++f) sensors_[static_cast<std::size_t>(f)].Reseed(FootSeed(options_.seed, f));
  for (int f = 0; f < 2; ++f) {
    double x = profile_.workspace.x_center_m, z = profile_.workspace.ground_z_m;
    if (placed_[f]) {
      x = start_xz_[f][0];
      z = start_xz_[f][1];
    } else if (has_user_) {
      const UserSample s0 = SampleFoot(motion_, f, 0.0);
      foot_[f].landing.dz_takeoff_m = 0;
      foot_[f].landing.x_takeoff_m = s0.x_m;
      foot_[f].landing.x_anchor_m = s0.x_m;
      foot_[f].landing.t_anchor_s = 0;
      const FootRef r = Reference(foot_[f], s0, 0.0);
      x = r.x_m;
      z = r.z_m;
    }
    ResetFoot(f, x, z, true);
  }
  started_ = true;
  UpdateTruth(t_prev_s_);
  return true;
}

void SimRig::Stop() { started_ = false; }

const runtime::AxisCommand& SimRig::ActiveCommand(int axis) const noexcept {
  // The command written at write index w - 1 - d (the latest has index writes_ - 1).
  const auto d = static_cast<std::uint64_t>(delay_cycles_[axis % 2]);
  if (writes_ < d + 1) return initial_cmd_;
  const std::uint64_t index = writes_ - 1 - d;
  return cmd_ring_[static_cast<std::size_t>(index % ring_slots_) * 4 + static_cast<std::size_t>(axis)];
}

void SimRig::Write(double /*t_s*/, const runtime::RigCommands& commands) noexcept {
  const std::size_t slot = static_cast<std::size_t>(writes_ % ring_slots_);
  for (std::size_t a = 0; a < 4; ++a) cmd_ring_[slot * 4 + a] = commands.axis[a];
  ++writes_;
}

void SimRig::Substep(double t_s, double h) noexcept {
  const double t_rel = t_s - options_.start_t_s;
  for (int fi = 0; fi < 2; ++fi) {
    FootState& f = foot_[fi];
    Vec2 fu = f.user_extra_N;
    if (has_user_) {
      f.sample = SampleFoot(motion_, fi, t_rel);
      if (f.was_stance && !f.sample.stance) {  // toe-off: the swing starts from where the foot is
        f.landing.x_takeoff_m = f.p.x;
        f.landing.dz_takeoff_m = f.p.z - f.sample.z_m;
      } else if (!f.was_stance && f.sample.stance) {  // heel strike: the foot stays where it landed, on the belt
        f.landing.x_anchor_m = f.p.x;
        f.landing.t_anchor_s = t_rel;
      }
      f.was_stance = f.sample.stance;
      f.ref = Reference(f, f.sample, t_rel);
      const Vec2 uf = UserForce(law_, f.sample, f.ref, f.p, f.u);
      fu.x += uf.x;
      fu.z += uf.z;
    }
    f.user_force_N = fu;
    const Vec2 fr = RubberForce(f);
    const Vec2 a_plate{(fu.x - fr.x) / plate_mass_kg_, (fu.z - fr.z) / plate_mass_kg_};

    const int ax = 2 * fi;
    const runtime::AxisCommand& cx = ActiveCommand(ax);
    const runtime::AxisCommand& cz = ActiveCommand(ax + 1);
    const Vec2 act{DriveStep(drive_params_[0], f.drive[0], cx.velocity_mps, cx.enable, h),
                   DriveStep(drive_params_[1], f.drive[1], cz.velocity_mps, cz.enable, h)};
    f.actuator_N = act;
    const Vec2 load{fr.x + f.external_N.x, fr.z + f.external_N.z};
    Vec2 a;
    if (options_.plant == PlantPath::kSimbodyPerSubstep) {
      const gantry::AxisPair as = gantry_->ForwardDynamics({{f.q.x, f.q.z}, {f.v.x, f.v.z}}, {act.x, act.z}, {load.x, load.z});
      a = Mul2(GMs_, Vec2{as.x, as.z});
    } else {
      const gantry::AxisPair fric = gantry_->Friction({f.v.x, f.v.z});
      const Vec2 ga = Mul2(G_, Vec2{act.x - fric.x, act.z - fric.z});
      const Vec2 gl = Mul2(GL_, load);
      a = {g0_[0] + ga.x + gl.x, g0_[1] + ga.z + gl.z};
    }
    // Semi-implicit Euler.
    f.v.x += a.x * h;
    f.v.z += a.z * h;
    f.q.x += f.v.x * h;
    f.q.z += f.v.z * h;
    f.u.x += a_plate.x * h;
    f.u.z += a_plate.z * h;
    f.p.x += f.u.x * h;
    f.p.z += f.u.z * h;
    // End stops: inelastic.
    if (f.q.x < limit_min_[0]) { f.q.x = limit_min_[0]; f.v.x = std::max(0.0, f.v.x); }
    if (f.q.x > limit_max_[0]) { f.q.x = limit_max_[0]; f.v.x = std::min(0.0, f.v.x); }
    if (f.q.z < limit_min_[1]) { f.q.z = limit_min_[1]; f.v.z = std::max(0.0, f.v.z); }
    if (f.q.z > limit_max_[1]) { f.q.z = limit_max_[1]; f.v.z = std::min(0.0, f.v.z); }
    DriveMeasure(drive_params_[0], f.drive[0], f.q.x, h);
    DriveMeasure(drive_params_[1], f.drive[1], f.q.z, h);
  }
  ++substeps_;
}

void SimRig::UpdateTruth(double t_s) noexcept {
  truth_.t_s = t_s;
  for (int fi = 0; fi < 2; ++fi) {
    const FootState& f = foot_[fi];
    FootTruth& ft = truth_.foot[fi];
    ft.x_m = f.q.x;
    ft.z_m = f.q.z;
    ft.vx_mps = f.v.x;
    ft.vz_mps = f.v.z;
    ft.plate_x_m = f.p.x;
    ft.plate_z_m = f.p.z;
    ft.plate_vx_mps = f.u.x;
    ft.plate_vz_mps = f.u.z;
    ft.user_fx_N = f.user_force_N.x;
    ft.user_fz_N = f.user_force_N.z;
    const Vec2 fr = RubberForce(f);
    ft.sensor_fx_N = fr.x;
    ft.sensor_fz_N = fr.z;
    ft.actuator_fx_N = f.actuator_N.x;
    ft.actuator_fz_N = f.actuator_N.z;
    ft.torque_x_Nm = f.drive[0].torque_Nm;
    ft.torque_z_Nm = f.drive[1].torque_Nm;
    if (has_user_) {
      const UserSample r = SampleFoot(motion_, fi, t_s - options_.start_t_s);
      const FootRef ref = Reference(f, r, t_s - options_.start_t_s);
      ft.ref_x_m = ref.x_m;
      ft.ref_z_m = ref.z_m;
      ft.ref_vx_mps = ref.vx_mps;
      ft.ref_vz_mps = ref.vz_mps;
      ft.stance = r.stance;
      const double pos = (t_s - options_.start_t_s) / motion_.dt_s;
      const std::size_t i = pos <= 0 ? 0 : std::min(motion_.n - 1, static_cast<std::size_t>(pos));
      ft.weight_share = motion_.foot[fi].weight_share[i] != 0;
    } else {
      ft.ref_x_m = f.q.x;
      ft.ref_z_m = f.q.z;
      ft.ref_vx_mps = ft.ref_vz_mps = 0;
      ft.stance = false;
      ft.weight_share = false;
    }
  }
  const double t_rel = t_s - options_.start_t_s;
  truth_.walking_speed_mps = has_user_ ? motion_.walking_speed_mps : 0.0;
  const double t_walk = has_user_ ? std::clamp(t_rel, 0.0, motion_.duration_s) : 0.0;
  truth_.travel_x_m = truth_.walking_speed_mps * t_walk;
  truth_.travel_z_m = 0.0;
  truth_.trial_ended = has_user_ && t_rel > motion_.duration_s;
  truth_.substeps = substeps_;
}

void SimRig::Read(double t_s, runtime::RigReadings& out) noexcept {
  out.t_s = t_s;
  if (!started_) {
    for (auto& f : out.foot) f = runtime::FootReading{};
    out.estop_heartbeat_s = 0;
    out.estop_pressed = false;
    out.io = io_health_;
    return;
  }
  if (t_s > t_prev_s_) {
    double t0 = t_prev_s_;
    if (t_s - t0 > kMaxAdvance_s) t0 = t_s - kMaxAdvance_s;
    const double dt = t_s - t0;
    const double n = std::max(1.0, std::ceil(dt / h_nominal_s_ - 1e-9));
    const double h = dt / n;
    const auto steps = static_cast<std::uint64_t>(n);
    for (std::uint64_t i = 0; i < steps; ++i) Substep(t0 + static_cast<double>(i) * h, h);
    t_prev_s_ = t_s;
  }
  if (hb_running_ && t_s >= options_.start_t_s) {
    hb_last_s_ = options_.start_t_s + std::floor((t_s - options_.start_t_s) / hb_period_s_ + 1e-9) * hb_period_s_;
  }
  UpdateTruth(t_s);
  for (int fi = 0; fi < 2; ++fi) {
    const FootState& f = foot_[fi];
    runtime::FootReading& r = out.foot[fi];
    r.force = sensors_[static_cast<std::size_t>(fi)].Sample(t_s, truth_.foot[fi].sensor_fx_N, truth_.foot[fi].sensor_fz_N);
    for (int a = 0; a < 2; ++a) {
      runtime::AxisReading& ar = a == 0 ? r.x : r.z;
      const double q = a == 0 ? f.q.x : f.q.z;
      const int axis = 2 * fi + a;
      ar.position_m = DrivePosition_m(drive_params_[a], f.drive[a]);
      ar.velocity_mps = f.drive[a].velocity_mps;
      ar.limit_min = q <= limit_min_[a] + options_.limit_switch_travel_m || limit_override_[axis][0] != 0;
      ar.limit_max = q >= limit_max_[a] - options_.limit_switch_travel_m || limit_override_[axis][1] != 0;
      ar.drive = f.drive[a].fault ? kSimDriveFault : Health{};
      ar.enabled = f.drive[a].enabled;
    }
  }
  out.estop_heartbeat_s = hb_last_s_;
  out.estop_pressed = estop_pressed_;
  out.io = io_health_;
}

void SimRig::PlacePlatform(int foot, double x_m, double z_m) {
  const int f = foot & 1;
  start_xz_[f][0] = x_m;
  start_xz_[f][1] = z_m;
  placed_[f] = true;
  if (started_) ResetFoot(f, x_m, z_m, false);
}

void SimRig::SetUserForce(int foot, double fx_N, double fz_N) { foot_[foot & 1].user_extra_N = {fx_N, fz_N}; }
void SimRig::SetExternalForce(int foot, double fx_N, double fz_N) { foot_[foot & 1].external_N = {fx_N, fz_N}; }
void SimRig::SetLandingHeight(int foot, double ground_z_m) {
  foot_[foot & 1].landing.dz_land_m = ground_z_m - profile_.workspace.ground_z_m;
}
void SimRig::StopHeartbeat() { hb_running_ = false; }
void SimRig::ResumeHeartbeat() { hb_running_ = true; }
void SimRig::PressEstop(bool pressed) { estop_pressed_ = pressed; }
void SimRig::InjectSensorFault(int foot, SensorFault fault) { sensors_[static_cast<std::size_t>(foot & 1)].SetFault(fault); }
void SimRig::SetSensorStatus(int foot, std::uint32_t status) {
  sensors_[static_cast<std::size_t>(foot & 1)].SetStatus(status);
}
void SimRig::InjectDriveFault(int axis, bool fault) {
  const int a = axis & 3;
  drive_fault_[a] = fault;
  foot_[a / 2].drive[a % 2].fault = fault;
}
void SimRig::ForceLimitSwitch(int axis, LimitSide side, bool pressed) {
  limit_override_[axis & 3][side == LimitSide::kMin ? 0 : 1] = pressed ? 1 : 0;
}
void SimRig::InjectIoFault(std::uint16_t code, const char* cause_name) {
  io_health_ = code == 0 ? Health{} : Health{HealthLevel::kFault, code, cause_name ? cause_name : "injected"};
}

}  // namespace forcebot::sim
