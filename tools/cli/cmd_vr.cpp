// `forcebot urdf` (the rig as URDF, from a profile) and `forcebot vr-play` (a recorded rig log streamed over the VR
// link in real time, for review in the browser client or Unity; every client is a viewer).
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/rig_log.hpp"
#include "control/vr/urdf.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/trial_flags.hpp"
#include "tools/cli/vr_session.hpp"
#include "tools/output/output_dir.hpp"

namespace forcebot::cli {

namespace {

struct UrdfFlags {
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  std::string out = "rig.urdf";
};

int RunUrdf(const UrdfFlags& f) {
  const profile::RigProfile prof = profile::LoadProfileOrThrow(f.profile);
  WriteFileChecked(f.out, vr::RigUrdf(prof));
  std::cout << "forcebot urdf: " << prof.name << ": joints right_x/left_x [" << prof.x.limits.min_m << ", "
            << prof.x.limits.max_m << "] m, right_z/left_z [" << prof.z.limits.min_m << ", " << prof.z.limits.max_m
            << "] m\n  wrote " << f.out << "\n";
  return 0;
}

struct PlayFlags {
  std::string log;
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  double speed = 1.0;
  std::string out = "out/vr-play";
  VrFlags vr;
};

// One log row as the loop would have seen it: readings and the controller's output (phase, events from phase
// changes, speed, travel, fault).
void RowToCycle(const runtime::RigLogTable& t, std::size_t i, runtime::RigReadings& r, control::ControllerOutput& out) {
  static const char* const kFoot[2] = {"r_", "l_"};
  r.t_s = t.Column("t_s")[i];
  for (Foot foot : kFeet) {
    const std::size_t f = Index(foot);
    const std::string p = kFoot[f];
    r.foot[f].x.position_m = t.Column(p + "x_m")[i];
    r.foot[f].z.position_m = t.Column(p + "z_m")[i];
    r.foot[f].x.velocity_mps = t.Column(p + "vx_mps")[i];
    r.foot[f].z.velocity_mps = t.Column(p + "vz_mps")[i];
    r.foot[f].force.fx_N = t.Column(p + "fx_N")[i];
    r.foot[f].force.fz_N = t.Column(p + "fz_N")[i];
    const bool stance = t.Column(p + "phase")[i] > 0.5;
    const bool was = i == 0 ? stance : t.Column(p + "phase")[i - 1] > 0.5;
    control::FootOutput& fo = out.foot[foot];
    fo.phase = stance ? control::Phase::kStance : control::Phase::kSwing;
    fo.heel_strike = stance && !was;
    fo.toe_off = !stance && was;
    fo.event_t_s = r.t_s;
  }
  out.walk_speed_mps = t.Column("walk_speed_mps")[i];
  out.travel_x_m = t.Column("travel_x_m")[i];
  out.travel_z_m = t.Column("travel_z_m")[i];
  out.fault = static_cast<control::FaultCode>(static_cast<int>(t.Column("fault")[i]));
  out.mode = control::SupervisorMode::kActive;
}

int RunVrPlay(const PlayFlags& f) {
  if (f.vr.listen.empty()) throw InputError("vr-play: --vr-listen HOST:PORT is required");
  if (!(f.speed > 0)) throw InputError("--speed: must be a positive number");
  runtime::RigLogReadOptions ro;
  ro.required.assign(runtime::kRigLogColumns, runtime::kRigLogColumns + runtime::kRigLogNumColumns);
  const runtime::RigLogTable t = runtime::ReadRigLogCsv(f.log, ro);
  const profile::RigProfile prof = profile::LoadProfileOrThrow(f.profile);
  // Live, as the rig's: vr.json (the port) is read by the clients while the log plays.
  output::OutputDir dir(f.out, output::OutputDir::Mode::kLive);
  dir.AddInput(f.log);
  dir.AddInput(f.profile);
  VrSession vr(f.vr, prof, dir.Path(), "forcebot vr-play", /*read_only=*/true);
  std::cout << "forcebot vr-play: " << f.log << ": " << t.rows << " rows, " << t.Column("t_s").back() << " s at "
            << f.speed << "x" << std::endl;
  const auto start = std::chrono::steady_clock::now();
  const double t0 = t.rows ? t.Column("t_s")[0] : 0.0;
  runtime::RigReadings r;
  control::ControllerOutput out;
  for (std::size_t i = 0; i < t.rows; ++i) {
    RowToCycle(t, i, r, out);
    std::this_thread::sleep_until(start + std::chrono::duration<double>((r.t_s - t0) / f.speed));
    vr.link()->AfterStep(r.t_s, r, out);
  }
  vr.Finish();
  for (const auto& p : dir.Commit()) std::cout << "  wrote " << p << "\n";
  return 0;
}

}  // namespace

void RegisterVr(CLI::App& app, Registry& registry) {
  auto uf = std::make_shared<UrdfFlags>();
  CLI::App* u = app.add_subcommand("urdf", "Write the rig as URDF (joint limits = the profile's travel)");
  u->add_option("--profile", uf->profile, "rig profile")->capture_default_str();
  u->add_option("--out", uf->out, "URDF file to write")->capture_default_str();
  registry.Add("urdf", [uf] { return RunUrdf(*uf); });

  auto pf = std::make_shared<PlayFlags>();
  CLI::App* p = app.add_subcommand("vr-play", "Stream a recorded rig log over the VR link in real time (viewers only)");
  p->add_option("--log", pf->log, "rig log (log.csv of replay, rig)")->required();
  p->add_option("--profile", pf->profile, "rig profile (for the URDF and the rig description)")->capture_default_str();
  p->add_option("--speed", pf->speed, "playback speed (1 = real time)")->capture_default_str();
  p->add_option("--out", pf->out, "folder for vr.json")->capture_default_str();
  AddVrFlags(p, pf->vr);
  registry.Add("vr-play", [pf] { return RunVrPlay(*pf); });
}

}  // namespace forcebot::cli
