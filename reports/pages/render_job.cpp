// The render job: rig log -> scenes -> PNG frames (OSMesa) -> MP4 (ffmpeg, when installed).
#include "reports/pages/render_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/core/supervisor.hpp"
#include "control/profile/profile_io.hpp"
#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs {

namespace fs = std::filesystem;
namespace rp = forcebot::reports;

std::size_t FrameCount(std::size_t rows, std::size_t every) {
  if (rows == 0) return 0;
  every = std::max<std::size_t>(1, every);
  const std::size_t n = (rows - 1) / every + 1;           // rows 0, every, 2 every, ...
  return (rows - 1) % every == 0 ? n : n + 1;              // and the last row
}

std::vector<rp::GantryScene> LogScenes(const runtime::RigLogTable& log, const rp::GantryGeometry& rig, std::size_t every,
                                       int width_px, int height_px, double trace_s) {
  every = std::max<std::size_t>(1, every);
  PlatformTrack right, left;
  right.t_s = left.t_s = log.Column("t_s");
  right.x_m = log.Column("r_x_m");
  right.z_m = log.Column("r_z_m");
  left.x_m = log.Column("l_x_m");
  left.z_m = log.Column("l_z_m");
  const auto& rp_ = log.Column("r_phase");
  const auto& lp = log.Column("l_phase");
  const std::vector<double>* fault = log.Has("fault") ? &log.Column("fault") : nullptr;
  const double dt = log.dt_s > 0 ? log.dt_s : 1e-3;
  const auto trace = static_cast<std::size_t>(std::lround(trace_s / dt));
  const std::size_t stride = std::max<std::size_t>(1, trace / 400);
  std::vector<rp::GantryScene> scenes;
  scenes.reserve(FrameCount(log.rows, every));
  const auto phase = [](double p) { return p > 0.5 ? "stance" : "swing"; };
  // Rows 0, every, 2 every, ... and the last one.
  for (std::size_t k = 0;;) {
    char label[160];
    const int code = fault ? static_cast<int>(std::lround((*fault)[k])) : 0;
    std::snprintf(label, sizeof label, "t = %.3f s    right: %s    left: %s%s%s", right.t_s[k], phase(rp_[k]), phase(lp[k]),
                  code != 0 ? "    fault: " : "", code != 0 ? control::FaultName(static_cast<control::FaultCode>(code)) : "");
    scenes.push_back(SceneAt(right, left, k, rig, trace, stride, width_px, height_px, label));
    if (k + 1 >= log.rows) break;
    k = std::min(k + every, log.rows - 1);
  }
  return scenes;
}

profile::RigProfile ProfileForLog(const std::string& log_path, const std::string& profile_path, std::string& source) {
  if (!profile_path.empty()) {
    source = profile_path;
    return profile::LoadProfileOrThrow(profile_path);
  }
  const std::string sidecar = (fs::path(log_path).parent_path() / "log.json").string();
  std::ifstream in(sidecar);
  if (!in)
    throw InputError("render: no --profile given and no " + sidecar + " beside the log to take the profile from");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(sidecar + ": not valid JSON (" + e.what() + ")");
  }
  const auto it = j.find("profile");
  if (it == j.end() || !it->is_string())
    throw InputError(sidecar + ": no \"profile\" (the rig profile YAML text); give --profile");
  const profile::LoadResult lr = profile::LoadProfileFromString(it->get<std::string>(), sidecar + " (profile)");
  if (!lr.ok()) throw InputError(profile::FormatProblems(lr.problems, sidecar + " (profile)"));
  source = sidecar + " (the run's own profile)";
  return lr.profile;
}

RenderJobResult RunRenderJob(const RenderJobOptions& o) {
  if (o.every < 1) throw InputError("render: --every must be >= 1");
  if (o.width_px < 64 || o.width_px > 4096 || o.height_px < 64 || o.height_px > 4096)
    throw InputError("render: --width and --height must be within 64..4096 px");
  if (!(o.trace_s >= 0) || !std::isfinite(o.trace_s)) throw InputError("render: the trace length must be >= 0 s");
  if (o.out_dir.empty()) throw InputError("render: --out is required");
  RenderJobResult res;
  runtime::RigLogReadOptions ro;
  ro.required = {"t_s", "r_phase", "r_x_m", "r_z_m", "l_phase", "l_x_m", "l_z_m"};
  const runtime::RigLogTable log = runtime::ReadRigLogCsv(o.log_path, ro);
  if (log.rows == 0) throw InputError(o.log_path + ": the log has no rows");
  res.cycles = log.rows;
  const profile::RigProfile rig = ProfileForLog(o.log_path, o.profile_path, res.profile_source);
  const auto scenes = LogScenes(log, GeometryFromProfile(rig), o.every, o.width_px, o.height_px, o.trace_s);
  if (o.on_start) o.on_start(scenes.size());
  auto renderer = rp::MakeOffscreenRenderer();
  res.frames = rp::WriteFrames(*renderer, scenes, o.out_dir, "frame", o.on_frame);
  res.renderer = renderer->Name();  // names the GL implementation once a context exists
  const double dt = log.dt_s > 0 ? log.dt_s : 1e-3;
  res.fps = std::clamp(1.0 / (static_cast<double>(o.every) * dt), 1.0, 60.0);
  if (o.mp4) {
    const std::string mp4 = (fs::path(o.out_dir) / "replay.mp4").string();
    std::string why;
    if (rp::EncodeMp4(o.out_dir, "frame", res.fps, mp4, why)) res.mp4_path = mp4;
    else res.mp4_note = why;
  } else {
    res.mp4_note = "MP4 not requested";
  }
  return res;
}

}  // namespace forcebot::report_jobs
