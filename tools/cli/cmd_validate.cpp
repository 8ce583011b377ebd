// `forcebot validate`: the bed against the paper's experiment (section 6). Every trial of the manifest, at 0.4 m/s
// flat and 0.2 m/s on a slope and on uneven ground, with the paper's configuration and with the profile's own,
// on the chosen bed; writes validation.json and validation.md (design/replay/paper_validation.hpp) into --out and
// prints the flat 0.4 m/s figures beside the paper's.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/profile/profile_io.hpp"
#include "design/replay/paper_controller.hpp"
#include "design/replay/paper_validation.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/profile_checks.hpp"
#include "tools/cli/trial_flags.hpp"
#include "tools/output/output_dir.hpp"

namespace forcebot::cli {

namespace {

struct ValidateFlags {
  std::string manifest = SourceDir() + "/data/mocap/trials.yaml";
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  std::string bed = "scaled";
  int cycles = 3;
  std::uint64_t seed = 1;
  std::string out = "out/validate";
};

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw InputError(path + ": cannot write");
  f << text;
  CloseChecked(f, path);
}

int RunValidate(const ValidateFlags& f) {
  output::OutputDir out(f.out, output::OutputDir::Mode::kBatch);
  const profile::RigProfile p = profile::LoadProfileOrThrow(f.profile);
  CheckAdmittanceStable(p, f.profile);  // the profile's own gains must hold for its whole user box
  replay::ValidationOptions o;
  o.manifest_path = f.manifest;
  o.profile_path = f.profile;
  o.bed = f.bed;
  o.cycles = f.cycles;
  o.seed = f.seed;
  o.paper_note = AdmittanceInstability(replay::WithPaperController(p), f.profile + " (with the paper's controller)");
  if (!o.paper_note.empty()) std::cerr << "forcebot validate: warning: " << o.paper_note << "\n";
  o.cases = replay::DefaultValidationCases(replay::WriteDefaultUnevenTerrain(out.Path() + "/uneven_steps.txt"));
  out.AddInput(f.manifest);
  out.AddInput(f.profile);
  const replay::ValidationResult r = replay::RunValidation(p, o);
  WriteText(out.Path() + "/validation.json", replay::ValidationJson(r).dump(2) + "\n");
  WriteText(out.Path() + "/validation.md", replay::ValidationMarkdown(r));
  out.Commit();
  std::cout << "forcebot validate: bed " << f.bed << ", " << r.rows.size() << " trial x terrain cases, paper's "
            << "configuration and the profile's\n";
  for (const auto& row : r.rows) {
    if (!row.c.Judged()) continue;
    std::cout << "  " << row.trial << " flat 0.4 m/s (" << row.bed_summary << ")\n";
    for (std::size_t i = 0; i < replay::kNumPaperFigures; ++i) {
      const auto& fig = replay::kPaperFigures[i];
      char buf[240];
      std::snprintf(buf, sizeof buf, "    %-30s paper %-26s band %g..%g %s: paper config %.3g, shipped %.3g\n", fig.key,
                    fig.paper, fig.lo, fig.hi, fig.unit, replay::FigureValue(row.paper_config, i),
                    replay::FigureValue(row.shipped, i));
      std::cout << buf;
    }
  }
  std::cout << "  wrote " << out.Final(out.Path() + "/validation.json") << "\n  wrote "
            << out.Final(out.Path() + "/validation.md") << "\n";
  return 0;
}

}  // namespace

void RegisterValidate(CLI::App& app, Registry& registry) {
  auto f = std::make_shared<ValidateFlags>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "The bed against the paper's experiment (section 6): every manifest trial at 0.4 m/s flat and 0.2 m/s "
                  "on a slope and uneven ground, the paper's configuration and the profile's, beside the paper's figures");
  cmd->add_option("--manifest", f->manifest, "trial manifest")->capture_default_str()->check(CLI::ExistingFile);
  cmd->add_option("--profile", f->profile, "rig profile (its own controller is the shipped one)")->capture_default_str();
  cmd->add_option("--bed", f->bed, "scaled | stretch (as replay --bed)")
      ->capture_default_str()
      ->check(CLI::IsMember({"scaled", "stretch"}));
  cmd->add_option("--cycles", f->cycles, "gait cycles per run")->capture_default_str()->check(CLI::Range(2, 20));
  cmd->add_option("--seed", f->seed, "sensor-noise seed")->capture_default_str()->check(bounds::Seed());
  cmd->add_option("--out", f->out, "output folder")->capture_default_str();
  registry.Add("validate", [f] { return RunValidate(*f); });
}

}  // namespace forcebot::cli
