// `forcebot render`: a whole run drawn from its rig log (log.csv, from `replay`, `rig` or the real rig) as a
// PNG sequence (frame_00000.png ...) in --out, and replay.mp4 when ffmpeg is on PATH (reports/pages/render_job).
// Progress on a terminal, quiet otherwise.
#include <iostream>
#include <memory>

#include "reports/draw/progress.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/flag_bounds.hpp"
#include "tools/output/output_dir.hpp"
#include "reports/pages/render_job.hpp"

namespace forcebot::cli {

namespace {

struct RenderFlags {
  std::string log;
  std::string profile;
  std::string out = "out/render";
  std::size_t every = 20;
  int width_px = 640, height_px = 400;
  double trace_s = 1.5;
  bool no_mp4 = false;
};

int RunRender(const RenderFlags& f) {
  report_jobs::RenderJobOptions o;
  o.log_path = f.log;
  o.profile_path = f.profile;
  output::OutputDir out(f.out);  // lock, work folder; Commit below puts it in place
  o.out_dir = out.Path();
  o.every = f.every;
  o.width_px = f.width_px;
  o.height_px = f.height_px;
  o.trace_s = f.trace_s;
  o.mp4 = !f.no_mp4;
  std::unique_ptr<reports::Progress> progress;
  o.on_start = [&progress](std::size_t frames) {
    progress = std::make_unique<reports::Progress>("forcebot render", frames);
  };
  o.on_frame = [&progress] {
    if (progress) progress->Advance();
  };
  const report_jobs::RenderJobResult r = report_jobs::RunRenderJob(o);
  for (const auto& in : {f.log, f.profile}) out.AddInput(in);
  out.Commit();
  if (progress) progress->Finish();
  std::cout << "forcebot render: " << f.log << " (" << r.cycles << " cycles), every " << f.every << " cycles, "
            << f.width_px << "x" << f.height_px << " px, geometry from " << r.profile_source << "\n"
            << "  renderer: " << r.renderer << "\n"
            << "  wrote " << r.frames.size() << " frames: " << (r.frames.empty() ? std::string() : out.Final(r.frames.front()))
            << (r.frames.size() > 1 ? " ... " + out.Final(r.frames.back()) : std::string()) << "\n";
  if (!r.mp4_path.empty())
    std::cout << "  wrote " << out.Final(r.mp4_path) << " (" << r.fps << " frames per second)\n";
  else
    std::cout << "  no MP4: " << r.mp4_note << "\n";
  return 0;
}

}  // namespace

void RegisterRender(CLI::App& app, Registry& registry) {
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a run from its rig log (log.csv): a PNG sequence of the two gantries with the platforms' "
                "traces, and an MP4 when ffmpeg is installed");
  cmd->add_option("--log", flags->log, "rig log (log.csv from replay, rig or the real rig)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--profile", flags->profile,
                  "rig profile for the geometry (default: the profile in log.json beside the log)");
  cmd->add_option("--out", flags->out, "output folder for the frames")->capture_default_str();
  cmd->add_option("--every", flags->every, "render every Nth control cycle")->capture_default_str()
      ->check(WholeWithin(1, 1000000, "render every Nth control cycle"));
  cmd->add_option("--width", flags->width_px, "frame width [px]")->capture_default_str()->check(CLI::Range(64, 4096));
  cmd->add_option("--height", flags->height_px, "frame height [px] (a 30 px caption is added below)")
      ->capture_default_str()
      ->check(CLI::Range(64, 4096));
  cmd->add_option("--trace-s", flags->trace_s, "length of each platform's trace [s]")->capture_default_str()
      ->check(Within(0, 60, "s", "the platform trace length"));
  cmd->add_flag("--no-mp4", flags->no_mp4, "PNG frames only, even when ffmpeg is installed");
  registry.Add("render", [flags] { return RunRender(*flags); });
}

}  // namespace forcebot::cli
