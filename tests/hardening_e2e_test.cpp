// End-to-end hardening of the forcebot program (issue 11), run as a process: concurrent runs into one folder,
// write failures, stale outputs, the manifest, --version, and flags outside their plausible range. Checks against
// independent references where there is one (sha256sum for the manifest's hashes, the shell's view of files).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_hardening_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Runs a shell command line (the program is $FB) and collects its exit code, stdout and stderr.
Result Sh(const std::string& script, const fs::path& scratch) {
  const std::string out = (scratch / "stdout").string(), err = (scratch / "stderr").string();
  const std::string cmd = "FB='" + std::string(FORCEBOT_CLI) + "'; cd '" + FORCEBOT_SOURCE_DIR + "' && " + script +
                          " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}
Result Cli(const std::string& args, const fs::path& scratch) { return Sh("\"$FB\" " + args, scratch); }

std::string Sha256sum(const std::string& path) {
  FILE* p = popen(("sha256sum '" + path + "'").c_str(), "r");
  char buf[128] = {};
  const size_t n = p ? std::fread(buf, 1, 64, p) : 0;
  if (p) pclose(p);
  return std::string(buf, n);
}

const std::string kCapture = std::string(FORCEBOT_SOURCE_DIR) + "/tests/fuzz/corpus/candump/right_bus.log";

TEST(OutputTransactions, TwoConcurrentRunsIntoOneFolder) {
  const fs::path s = Scratch("concurrent");
  const std::string out = (s / "sizing").string();
  // The first run in the background; the second starts once the first holds the lock.
  const std::string first_log = (s / "first.txt").string();
  const std::string cmd = "'" + std::string(FORCEBOT_CLI) + "' size --no-report --out '" + out + "' >'" + first_log +
                          "' 2>&1 & echo $! > '" + (s / "first.pid").string() + "'; wait $!; echo $? > '" +
                          (s / "first.rc").string() + "'";
  std::thread first([&] { (void)std::system(("cd '" + std::string(FORCEBOT_SOURCE_DIR) + "' && " + cmd).c_str()); });
  const auto t0 = std::chrono::steady_clock::now();
  while (Slurp((s / ".sizing.lock").string()).find("pid ") == std::string::npos &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const Result second = Cli("size --no-report --out '" + out + "'", s);
  first.join();
  std::string pid = Slurp((s / "first.pid").string());
  pid.erase(pid.find_last_not_of(" \n") + 1);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_NE(second.err.find("in use by another forcebot run (pid " + pid), std::string::npos) << second.err;
  const int first_rc = std::stoi(Slurp((s / "first.rc").string()));
  EXPECT_TRUE(first_rc == 0 || first_rc == 3) << Slurp(first_log);
  // The first run's outputs are complete and valid.
  const auto sizing = nlohmann::json::parse(Slurp(out + "/sizing.json"));
  EXPECT_TRUE(sizing.contains("trial") && sizing.contains("workspace"));
  const auto manifest = nlohmann::json::parse(Slurp(out + "/manifest.json"));
  EXPECT_EQ(manifest["status"], "complete");
  int listed = 0;
  for (const auto& f : manifest["files"]) {
    const std::string path = out + "/" + f["path"].get<std::string>();
    EXPECT_EQ(f["sha256"].get<std::string>(), Sha256sum(path)) << path;
    EXPECT_EQ(f["bytes"].get<std::uintmax_t>(), fs::file_size(path)) << path;
    ++listed;
  }
  EXPECT_GE(listed, 5);  // sizing.json, sizing.md, two CSVs, profile.yaml
  bool trial_listed = false;
  for (const auto& in : manifest["inputs"]) {
    if (in["path"].get<std::string>().find("subject01_walk1.trc") == std::string::npos) continue;
    trial_listed = true;
    EXPECT_EQ(in["sha256"].get<std::string>(), Sha256sum(in["path"].get<std::string>()));
  }
  EXPECT_TRUE(trial_listed);
  // Nothing half-written or left beside it.
  for (const auto& e : fs::directory_iterator(s))
    EXPECT_EQ(e.path().filename().string().find(".sizing.work-"), std::string::npos) << e.path();
  fs::remove_all(s);
}

TEST(OutputTransactions, ARerunRemovesWhatItDidNotWriteAndAFailedWriteLeavesTheEarlierRun) {
  const fs::path s = Scratch("rerun");
  const std::string out = (s / "decode").string();
  ASSERT_EQ(Cli("can decode --log '" + kCapture + "' --out '" + out + "'", s).code, 0);
  const std::string forces_before = Slurp(out + "/forces.csv");
  ASSERT_FALSE(forces_before.empty());
  std::ofstream(out + "/report.html") << "an earlier run's page";
  ASSERT_EQ(Cli("can decode --log '" + kCapture + "' --out '" + out + "'", s).code, 0);
  EXPECT_FALSE(fs::exists(out + "/report.html"));
  EXPECT_TRUE(fs::exists(out + "/drives.csv"));
  // A full disk, as the kernel reports it to a process over its file-size limit (EFBIG): exit 1 naming the file
  // and the error; the earlier outputs stay whole under their names.
  const Result full =
      Sh("bash -c 'trap \"\" XFSZ; ulimit -f 1; exec \"$0\" can decode --log \"$1\" --out \"$2\"' \"$FB\" '" + kCapture +
             "' '" + out + "'",
         s);
  EXPECT_EQ(full.code, 1) << full.out << full.err;
  EXPECT_NE(full.err.find("write failed: File too large"), std::string::npos) << full.err;
  EXPECT_EQ(Slurp(out + "/forces.csv"), forces_before);
  EXPECT_EQ(nlohmann::json::parse(Slurp(out + "/manifest.json"))["status"], "complete");
  for (const auto& e : fs::directory_iterator(s))
    EXPECT_EQ(e.path().filename().string().find(".decode.work-"), std::string::npos) << e.path();
  // A folder that is not a forcebot output is not replaced.
  const std::string mine = (s / "mine").string();
  fs::create_directories(mine);
  std::ofstream(mine + "/notes.txt") << "keep";
  const Result refused = Cli("can decode --log '" + kCapture + "' --out '" + mine + "'", s);
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("is not a forcebot output folder"), std::string::npos) << refused.err;
  EXPECT_EQ(Slurp(mine + "/notes.txt"), "keep");
  fs::remove_all(s);
}

TEST(Cli, VersionNamesTheBuild) {
  const fs::path s = Scratch("version");
  const Result r = Cli("--version", s);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("forcebot 0.1.0 (git ", 0), 0u) << r.out;
  fs::remove_all(s);
}

struct FlagCase {
  std::string args, why;
};

TEST(Cli, FlagsOutsideTheirPlausibleRangeExitTwoWithTheUnit) {
  const fs::path s = Scratch("flags");
  const std::string out = " --out '" + (s / "o").string() + "'";
  const FlagCase cases[] = {
      {"size --subject-mass 72600", "72600 kg is outside 20..300 kg"},
      {"size --subject-mass nan", "'nan' is not a finite number"},
      {"size --subject-mass 1e400", "is not a finite number"},
      {"size --cutoff-hz 1e-6", "1e-06 Hz is outside 0.5..100 Hz"},
      {"size --design-mass 0", "0 kg is outside 20..300 kg"},
      {"replay --walk-speed 0", "0 m/s is outside > 0 and <= 3 m/s"},
      {"replay --walk-speed -0.4", "-0.4 m/s is outside > 0 and <= 3 m/s"},
      {"replay --walk-speed nan", "'nan' is not a finite number"},
      {"replay --duration 0", "0 s is outside > 0 and <= 1e+06 s"},
      {"replay --time-scale 1e6", "1e+06  is outside 0.1..100"},
      {"replay --seed -1", "'-1' is not a whole number in 0..18446744073709551615"},
      {"replay --seed 18446744073709551616", "is not a whole number in 0..18446744073709551615"},
      {"can decode --log x --tare-seconds -1", "-1 s is outside 0..60 s"},
      // Checked once the trial and the profile are known, still before anything is allocated or run:
      {"replay --time-scale 2.8 --duration 1e5", "over the run budget of 4000000 cycles (4000 s at this period)"},
      {"replay --bed stretch --walk-speed 0.45", "--walk-speed 0.45 m/s: the virtual user walks the trial at 1.13 m/s"},
      {"replay --walk-speed 0.05", "gait-scaled walker: speed 0.05 m/s: must be within 0.1 .. 1.7 m/s"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const Result r = Cli(c.args + out, s);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(c.why), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("179769313486231570814527423731704356798070567525844996598917476803157260780028538"),
              std::string::npos);  // no 309-digit maximum
  }
  fs::remove_all(s);
}

TEST(Cli, UnsafeProfilesAreRefusedBeforeTheRun) {
  const fs::path s = Scratch("profiles");
  const std::string shipped = Slurp(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
  const auto with = [&](const std::string& key_line, const std::string& replacement) {
    std::string t = shipped;
    const size_t at = t.find(key_line);
    EXPECT_NE(at, std::string::npos) << key_line;
    t.replace(at, key_line.size(), replacement);
    const std::string path = (s / "p.yaml").string();
    std::ofstream(path) << t;
    return Cli("replay --profile '" + path + "' --out '" + (s / "o").string() + "'", s);
  };
  Result r = with("stop_decel_mps2: 5.0", "stop_decel_mps2: 1e-9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("safety.stop_decel_mps2: must be in [0.5, 50]"), std::string::npos) << r.err;
  r = with("mass_kg: 2.18", "mass_kg: 1e308");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("axes.x.admittance.mass_kg: must be in (0, 1000]"), std::string::npos) << r.err;
  r = with("tau_s: 0.005", "tau_s: 1e-300");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("axes.x.velocity_loop.tau_s: must be in [1e-04, 1]"), std::string::npos) << r.err;
  // In range per key, yet unstable in closed loop for some user of the box: the admittance fit's own check.
  r = with("mass_kg: 2.18", "mass_kg: 0.05");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("axes.x.admittance: m_v 0.05 kg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the closed loop is unstable for the user with leg stiffness"), std::string::npos) << r.err;
  fs::remove_all(s);
}

}  // namespace
