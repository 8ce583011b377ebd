// `forcebot rig --backend sim` against signals, as a process (issue 11): SIGTERM runs the safe stop and writes
// complete outputs; SIGKILL leaves a log streamed up to the last ~20 ms that the readers and `fit plant` accept.
// Real time: each run lasts about 2 s before its signal.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "control/core/supervisor.hpp"
#include "control/runtime/rig_log.hpp"

namespace fs = std::filesystem;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Newlines in the file (the header + the rows on file so far).
long Lines(const std::string& path) {
  const std::string t = Slurp(path);
  return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
}

// Starts `forcebot rig --backend sim` (100 s of a slowed subject01) into `out`; returns its pid.
pid_t StartRig(const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(FORCEBOT_SOURCE_DIR) != 0) _exit(126);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(FORCEBOT_CLI, FORCEBOT_CLI, "rig", "--backend", "sim", "--bed", "stretch", "--time-scale", "40", "--duration",
          "100", "--no-report", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits until the log on file has `rows` rows (or 60 s).
void WaitForRows(const std::string& log, long rows) {
  const auto t0 = std::chrono::steady_clock::now();
  while (Lines(log) < rows + 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_rig_signal_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(RigSignals, SigtermRunsTheSafeStopAndWritesCompleteOutputs) {
  const fs::path s = Scratch("term");
  const std::string out = (s / "rig").string();
  const pid_t pid = StartRig(out);
  WaitForRows(out + "/log.csv", 1500);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3) << WEXITSTATUS(status);
  const auto manifest = nlohmann::json::parse(Slurp(out + "/manifest.json"));
  EXPECT_EQ(manifest["status"], "complete");
  const auto replay = nlohmann::json::parse(Slurp(out + "/replay.json"));
  EXPECT_EQ(replay["limit_violations"], 0);
  EXPECT_TRUE(fs::exists(out + "/log.json"));
  const forcebot::runtime::RigLogTable log = forcebot::runtime::ReadRigLogCsv(out + "/log.csv");
  EXPECT_EQ(log.torn_line, 0);       // a whole file
  EXPECT_LT(log.rows, 100000u);       // ended by the signal, not the 100 s
  // Ended by the safe stop the signal asked for (no fault), every axis commanded to rest (held, not dropped).
  EXPECT_EQ(log.Column("stop").back(), static_cast<double>(forcebot::control::StopCause::kSignal));
  EXPECT_EQ(log.Column("fault").back(), 0.0);
  for (const char* c : {"r_vx_cmd_mps", "r_vz_cmd_mps", "l_vx_cmd_mps", "l_vz_cmd_mps"})
    EXPECT_NEAR(log.Column(c).back(), 0.0, 1e-6) << c;
  fs::remove_all(s);
}

TEST(RigSignals, SigkillLeavesALogThatReadsAndFits) {
  const fs::path s = Scratch("kill");
  const std::string out = (s / "rig").string();
  const pid_t pid = StartRig(out);
  WaitForRows(out + "/log.csv", 2000);
  const long before_100ms = Lines(out + "/log.csv") - 1;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const forcebot::runtime::RigLogTable log = forcebot::runtime::ReadRigLogCsv(out + "/log.csv");
  EXPECT_GE(static_cast<long>(log.rows), before_100ms);
  EXPECT_EQ(nlohmann::json::parse(Slurp(out + "/manifest.json"))["status"], "running");  // says it did not finish
  // `fit plant` runs on it (exit 0, or 3 if a short log does not excite an axis; never a parse error).
  const std::string fit = (s / "fit").string();
  const std::string cmd = "cd '" + std::string(FORCEBOT_SOURCE_DIR) + "' && '" + FORCEBOT_CLI + "' fit plant --log '" +
                          out + "/log.csv' --profile data/rig/forcebot.yaml --no-report --out '" + fit +
                          "' > /dev/null 2>&1";
  const int fit_status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(fit_status));
  EXPECT_TRUE(WEXITSTATUS(fit_status) == 0 || WEXITSTATUS(fit_status) == 3) << WEXITSTATUS(fit_status);
  EXPECT_TRUE(fs::exists(fit + "/fit.json"));
  fs::remove_all(s);
}

}  // namespace
