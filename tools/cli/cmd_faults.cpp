// `forcebot faults`: random fault schedules (design/sim/fault_schedule.hpp). The real controller against the
// ideal-gantry rig (the bulk), a sample on the simulated rig and on the CAN rehearsal; writes faults.json with the
// count, the faults injected by kind, each property's checked and passing counts, and every failing schedule's
// seed and description (`--replay-seed SEED` runs that one schedule again and prints its properties).
// Exit 0 when every property holds on every schedule, 3 when one fails, 2 for bad input.
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "design/mocap/manifest.hpp"
#include "design/mocap/trial.hpp"
#include "design/sim/fault_schedule.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/flag_bounds.hpp"
#include "tools/cli/trial_flags.hpp"
#include "tools/output/output_dir.hpp"

namespace forcebot::cli {

namespace {

struct FaultsFlags {
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  std::string manifest = SourceDir() + "/data/mocap/trials.yaml";
  long count = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string plant = "ideal";
  long sim_sample = 100;
  long can_sample = 10;
  std::uint64_t replay_seed = 0;
  bool replay = false;
  std::string out = "out/faults";
};

sim::PlantKind ParsePlant(const std::string& s) {
  if (s == "ideal") return sim::PlantKind::kIdeal;
  if (s == "sim") return sim::PlantKind::kSim;
  if (s == "can-sim") return sim::PlantKind::kCanSim;
  throw InputError("--plant '" + s + "': one of ideal, sim, can-sim");
}

struct Trials {
  std::vector<sim::UserMotion> motion;
  std::vector<std::string> names;
};

Trials LoadTrials(const std::string& manifest) {
  Trials t;
  for (const mocap::ManifestEntry& e : mocap::ReadManifest(manifest)) {
    mocap::TrialOptions o;
    o.markers_path = e.markers_path;
    o.grf_path = e.grf_path;
    o.manifest_path = manifest;
    t.motion.push_back(sim::UserMotionFromTrial(mocap::LoadTrial(o)));
    t.names.push_back(e.name);
  }
  if (t.motion.empty()) throw InputError(manifest + ": no trials");
  return t;
}

nlohmann::json TallyJson(const sim::PlantTally& t) {
  nlohmann::json kinds = nlohmann::json::object(), props = nlohmann::json::object();
  for (int k = 0; k < sim::kNumFaultKinds; ++k)
    kinds[sim::FaultKindName(static_cast<sim::FaultKind>(k))] = t.kinds[static_cast<std::size_t>(k)];
  for (int p = 0; p < sim::kNumProperties; ++p)
    props[sim::PropertyName(static_cast<sim::Property>(p))] = {{"checked", t.checked[static_cast<std::size_t>(p)]},
                                                               {"pass", t.pass[static_cast<std::size_t>(p)]}};
  return {{"schedules", t.schedules},
          {"passed", t.passed},
          {"cycles", t.cycles},
          {"held_dragged", t.held_dragged},
          {"held_speed_max_mps", t.held_speed_max_mps},
          {"soft_overshoot_max_m", t.soft_overshoot_max_m},
          {"seconds", t.seconds},
          {"schedules_per_s", t.seconds > 0 ? static_cast<double>(t.schedules) / t.seconds : 0.0},
          {"faults_by_kind", kinds},
          {"properties", props}};
}

int RunReplaySeed(const FaultsFlags& f, const profile::RigProfile& prof, const Trials& trials) {
  const sim::PlantKind plant = ParsePlant(f.plant);
  const sim::ScheduleSpace space = sim::SpaceFromProfile(prof, trials.motion, plant == sim::PlantKind::kCanSim);
  const sim::FaultSchedule s = sim::GenerateSchedule(space, f.replay_seed);
  const sim::ScheduleResult r = sim::RunSchedule(prof, f.profile, trials.motion, s, plant);
  std::cout << "forcebot faults --replay-seed " << f.replay_seed << " on the " << sim::PlantName(plant) << " rig: "
            << sim::Describe(s, trials.names) << "\n  " << r.cycles << " cycles"
            << (r.backend_fault.empty() ? std::string() : ", the backend reported " + r.backend_fault) << "\n";
  for (int p = 0; p < sim::kNumProperties; ++p) {
    const sim::PropertyOutcome& o = r.property[static_cast<std::size_t>(p)];
    std::cout << "  " << std::left << std::setw(15) << sim::PropertyName(static_cast<sim::Property>(p))
              << (!o.checked ? "not exercised" : o.pass ? "pass" : "FAIL: " + o.why) << "\n";
  }
  return r.pass() ? 0 : 3;
}

int RunFaults(const FaultsFlags& f) {
  const profile::RigProfile prof = profile::LoadProfileOrThrow(f.profile);
  const Trials trials = LoadTrials(f.manifest);
  if (f.replay) return RunReplaySeed(f, prof, trials);
  output::OutputDir out(f.out);
  sim::CampaignOptions o;
  o.count = f.count;
  o.seed = f.seed;
  o.jobs = f.jobs;
  o.bulk = ParsePlant(f.plant);
  o.sim_sample = std::min(f.sim_sample, f.count);
  o.can_sample = f.can_sample;
  const auto t0 = std::chrono::steady_clock::now();
  const sim::CampaignResult r = sim::RunCampaign(prof, f.profile, trials.motion, trials.names, o);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j;
  j["count"] = o.count;
  j["seed"] = o.seed;
  j["jobs"] = o.jobs;
  j["bulk_plant"] = sim::PlantName(o.bulk);
  j["wall_seconds"] = wall_s;
  j["trials"] = trials.names;
  j["plants"] = nlohmann::json::object();
  for (int p = 0; p < 3; ++p)
    if (r.plant[static_cast<std::size_t>(p)].schedules > 0)
      j["plants"][sim::PlantName(static_cast<sim::PlantKind>(p))] = TallyJson(r.plant[static_cast<std::size_t>(p)]);
  j["failures"] = nlohmann::json::array();
  for (const sim::CampaignFailure& fl : r.failures)
    j["failures"].push_back({{"plant", sim::PlantName(fl.plant)},
                             {"seed", fl.seed},
                             {"description", fl.description},
                             {"failed", fl.failed},
                             {"replay", "forcebot faults --plant " + std::string(sim::PlantName(fl.plant)) +
                                            " --replay-seed " + std::to_string(fl.seed)}});
  const std::string path = out.Path() + "/faults.json";
  {
    std::ofstream os(path);
    os << j.dump(2) << "\n";
    os.close();
    if (!os) throw std::runtime_error("cannot write " + out.Final(path));
  }
  out.AddInput(f.profile);
  out.AddInput(f.manifest);
  out.Commit();

  std::cout << "forcebot faults: " << o.count << " schedules on the " << sim::PlantName(o.bulk) << " rig, seed "
            << o.seed << ", " << o.jobs << " job(s), " << std::fixed << std::setprecision(1) << wall_s << " s\n";
  bool all = true;
  for (int p = 0; p < 3; ++p) {
    const sim::PlantTally& t = r.plant[static_cast<std::size_t>(p)];
    if (t.schedules == 0) continue;
    std::cout << "  " << sim::PlantName(static_cast<sim::PlantKind>(p)) << ": " << t.passed << " / " << t.schedules
              << " schedules pass, " << std::setprecision(0)
              << (t.seconds > 0 ? static_cast<double>(t.schedules) / t.seconds : 0.0) << " schedules/s per job; "
              << t.held_dragged << " with a held axis pushed faster than " << std::setprecision(1)
              << sim::kHeldDraggedSpeed_mps
              << " m/s by the user (fastest " << std::setprecision(2) << t.held_speed_max_mps << " m/s); furthest past a "
              << "soft limit " << std::setprecision(1) << t.soft_overshoot_max_m * 1e3 << " mm\n";
    for (int q = 0; q < sim::kNumProperties; ++q)
      std::cout << "    " << std::left << std::setw(15) << sim::PropertyName(static_cast<sim::Property>(q))
                << t.pass[static_cast<std::size_t>(q)] << " / " << t.checked[static_cast<std::size_t>(q)] << "\n";
    all = all && t.passed == t.schedules;
  }
  for (std::size_t i = 0; i < r.failures.size() && i < 10; ++i)
    std::cout << "  FAIL " << sim::PlantName(r.failures[i].plant) << " seed " << r.failures[i].seed << ": "
              << r.failures[i].failed.front() << "\n";
  std::cout << "  wrote " << out.Final(path) << "\n";
  return all ? 0 : 3;
}

}  // namespace

void RegisterFaults(CLI::App& app, Registry& registry) {
  auto f = std::make_shared<FaultsFlags>();
  CLI::App* cmd = app.add_subcommand(
      "faults", "Random fault schedules: the real controller against simulated rigs with faults injected at random "
                "times for random users and the shipped trials; every safety property checked on every cycle");
  cmd->add_option("--count", f->count, "schedules on the bulk plant")->capture_default_str()
      ->check(WholeWithin(1, 100000000, "the number of schedules"));
  cmd->add_option("--seed", f->seed, "campaign seed")->capture_default_str()->check(bounds::Seed());
  cmd->add_option("--jobs", f->jobs, "threads")->capture_default_str()->check(WholeWithin(1, 256, "threads"));
  cmd->add_option("--plant", f->plant, "bulk plant: ideal (ideal gantries), sim (the simulated rig), can-sim")
      ->capture_default_str();
  cmd->add_option("--sim-sample", f->sim_sample, "of the schedules, how many also run on the simulated rig")
      ->capture_default_str()->check(WholeWithin(0, 100000000, "the simulated-rig sample"));
  cmd->add_option("--can-sample", f->can_sample, "CAN schedules (bus-off, ...) on the CAN rehearsal")
      ->capture_default_str()->check(WholeWithin(0, 100000000, "the CAN rehearsal sample"));
  cmd->add_option("--replay-seed", f->replay_seed, "run the one schedule of this seed (from faults.json) on --plant")
      ->check(bounds::Seed())
      ->each([f](const std::string&) { f->replay = true; });
  cmd->add_option("--profile", f->profile, "rig profile")->capture_default_str()->check(CLI::ExistingFile);
  cmd->add_option("--manifest", f->manifest, "trials (data/mocap/trials.yaml's format)")->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", f->out, "output folder (faults.json, manifest.json)")->capture_default_str();
  registry.Add("faults", [f] { return RunFaults(*f); });
}

}  // namespace forcebot::cli
