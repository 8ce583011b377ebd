// Replay frames as a PNG sequence, and the optional MP4 made from them by ffmpeg (run without a shell,
// arguments passed as a vector). Report time only.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "control/common/input_error.hpp"
#include "reports/draw/render.hpp"

extern char** environ;

namespace forcebot::reports {

namespace fs = std::filesystem;

std::vector<std::string> WriteFrames(Renderer& renderer, const std::vector<GantryScene>& scenes, const std::string& dir,
                                     const std::string& stem, const std::function<void()>& on_frame) {
  if (stem.empty() || stem.find('/') != std::string::npos) throw InputError("WriteFrames: bad file stem \"" + stem + "\"");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("WriteFrames: cannot create " + dir + ": " + ec.message());
  std::vector<std::string> paths;
  paths.reserve(scenes.size());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "_%05zu.png", i);
    const std::string path = (fs::path(dir) / (stem + name)).string();
    WritePng(RenderCaptioned(renderer, scenes[i]), path);
    paths.push_back(path);
    if (on_frame) on_frame();
  }
  return paths;
}

bool FfmpegAvailable() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream ss(path);
  std::string d;
  while (std::getline(ss, d, ':')) {
    if (d.empty()) continue;
    const fs::path exe = fs::path(d) / "ffmpeg";
    if (access(exe.c_str(), X_OK) == 0) return true;
  }
  return false;
}

bool EncodeMp4(const std::string& dir, const std::string& stem, double fps, const std::string& mp4_path, std::string& why) {
  if (!(fps > 0 && fps <= 1000)) {
    why = "fps must be within (0, 1000]";
    return false;
  }
  if (!FfmpegAvailable()) {
    why = "ffmpeg is not on PATH (Debian package ffmpeg); the PNG sequence in " + dir + " is complete";
    return false;
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  const std::string pattern = (fs::path(dir) / (stem + "_%05d.png")).string();
  std::vector<std::string> args = {"ffmpeg",  "-y",       "-loglevel", "error", "-framerate", rate,
                                   "-i",      pattern,    "-vf",       "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",    "libx264",  "-pix_fmt",  "yuv420p", mp4_path};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, "ffmpeg", nullptr, nullptr, argv.data(), environ) != 0) {
    why = "could not start ffmpeg";
    return false;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    why = "ffmpeg failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return false;
  }
  why.clear();
  return true;
}

}  // namespace forcebot::reports
