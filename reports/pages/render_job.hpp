// The render job (`forcebot render`): a whole run drawn frame by frame from its rig log (log.csv: the
// platforms' positions and phases per control cycle) as a PNG sequence, and an MP4 when ffmpeg is on PATH.
// Offline, report time: reads the log once, renders every Nth cycle with the OSMesa renderer (reports/draw/).
// Lengths in metres in the rig frame; times in seconds of the log's own time base.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_log.hpp"
#include "reports/draw/render.hpp"

namespace forcebot::report_jobs {

struct RenderJobOptions {
  std::string log_path;              // log.csv
  std::string profile_path;          // rig profile (geometry); empty: the profile in log.json beside the log
  std::string out_dir;               // frames go here as frame_00000.png ...
  std::size_t every = 20;            // render every Nth cycle (20 at 1 kHz: 50 frames per second of log)
  int width_px = 640, height_px = 400;
  double trace_s = 1.5;              // each platform's trace: the last trace_s of its path
  bool mp4 = true;                   // try ffmpeg (frames are always written)
  std::function<void(std::size_t frames)> on_start;  // once the log is read, with the frame count (a progress line)
  std::function<void()> on_frame;    // after each frame
};

struct RenderJobResult {
  std::vector<std::string> frames;   // the PNG paths, in order
  std::size_t cycles = 0;            // rows in the log
  double fps = 0;                    // the MP4's frame rate: real time of the log, capped at 60
  std::string mp4_path;              // empty when no MP4 was made
  std::string mp4_note;              // why not (ffmpeg missing or failed), empty when made
  std::string renderer;              // "OSMesa ..."
  std::string profile_source;        // which profile gave the geometry
};

// The scenes of a log: one per every-th row (the first and the last row always), platforms at that row,
// traces of the last trace_s, captions with time, phases and fault.
std::vector<reports::GantryScene> LogScenes(const runtime::RigLogTable& log, const reports::GantryGeometry& rig,
                                            std::size_t every, int width_px, int height_px, double trace_s);

// How many frames LogScenes gives for `rows` log rows.
std::size_t FrameCount(std::size_t rows, std::size_t every);

// The rig profile of a log: profile_path if given, else log.json's "profile" beside log_path. Sets `source`.
// Throws forcebot::InputError naming the file when neither gives a valid profile.
profile::RigProfile ProfileForLog(const std::string& log_path, const std::string& profile_path, std::string& source);

// Reads the log (InputError naming file, line and column on bad input), checks the options
// (every >= 1, sizes 64..4096 px, trace_s >= 0), renders the frames into out_dir, then the MP4 (out_dir/replay.mp4).
RenderJobResult RunRenderJob(const RenderJobOptions& options);

}  // namespace forcebot::report_jobs
