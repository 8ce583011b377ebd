// forcebot: the one command-line program of the toolchain. Each subcommand lives in its own file
// (cmd_<name>.cpp) and registers itself here. Exit status: 0 done, 2 bad input (a clear message on
// stderr naming what and where), 1 anything else that went wrong.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "control/common/input_error.hpp"
#include "tools/cli/commands.hpp"
#include "tools/output/output_dir.hpp"

namespace {

// Parses and runs one forcebot command line (a fresh CLI each time: options do not leak between steps).
int RunCommandLine(const std::vector<std::string>& args) {
  CLI::App app{"forcebot"};
  forcebot::cli::Registry registry;
  forcebot::cli::RegisterAll(app, registry);
  std::vector<std::string> command_line{"forcebot"};
  command_line.insert(command_line.end(), args.begin(), args.end());
  forcebot::output::SetCommandLine(command_line);  // this step's own line in its manifest.json
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes a reversed vector
  app.parse(reversed);
  return registry.Run(app.get_subcommands().front()->get_name());
}

// The main job, `forcebot` with no arguments: the whole pipeline on the shipped subject01 trial.
//   1. size        -> out/sizing  (motors and gear ratios; profile.yaml with the selected drivetrain)
//   2. fit         -> out/fit     (admittance gains for that rig, verified in closed loop)
//   3. replay      -> out/replay  (the controller with the fitted profile, 0.4 m/s, 3 gait cycles)
// Each step's report page lands beside its outputs. Stops at the first step that fails on bad input.
int RunPipeline() {
  std::cout << "forcebot: the main job: size -> fit admittance -> replay (shipped subject01 trial); see README.md\n\n";
  const int size_rc = RunCommandLine({"size", "--out", "out/sizing"});
  if (size_rc != 0 && size_rc != 3) return size_rc;
  std::cout << "\n";
  const int fit_rc = RunCommandLine({"fit", "admittance", "--profile", "out/sizing/profile.yaml", "--out", "out/fit"});
  if (fit_rc != 0 && fit_rc != 3) return fit_rc;
  std::cout << "\n";
  const int replay_rc = RunCommandLine(
      {"replay", "--profile", "out/fit/profile.yaml", "--time-scale", "2.8", "--cycles", "3", "--out", "out/replay"});
  if (replay_rc != 0 && replay_rc != 3) return replay_rc;
  return size_rc != 0 ? size_rc : fit_rc != 0 ? fit_rc : replay_rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"forcebot: sizing, gain fitting, mocap replay and rig control for the ForceBot locomotion interface"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", forcebot::output::VersionLine());
  forcebot::output::SetCommandLine(argc, argv);
  forcebot::cli::Registry registry;
  forcebot::cli::RegisterAll(app, registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    // No subcommand: the main job, the whole pipeline.
    if (app.get_subcommands().empty()) return RunPipeline();
    return registry.Run(app.get_subcommands().front()->get_name());
  } catch (const forcebot::InputError& e) {
    std::cerr << "forcebot: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "forcebot: failed: " << e.what() << "\n";
    return 1;
  }
}
