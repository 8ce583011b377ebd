// End-to-end: population sizing over the shipped trials at the shipped manifest's design users (60, 90,
// 120 kg), in one process (--manifest --jobs 2) and as independent runs fanned out by GNU parallel and
// aggregated (--aggregate). The envelope is checked against the cases' own sizing.json files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_population_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

int Shell(const std::string& cmd) {
  const int status = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json Load(const std::string& path) {
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << path;
  return nlohmann::json::parse(f);
}

const nlohmann::json& FigureNamed(const nlohmann::json& axis, const std::string& name) {
  for (const auto& f : axis["figures"])
    if (f["name"] == name) return f;
  throw std::runtime_error("no figure " + name);
}

class Population : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(TempDir("manifest"));
    status_ = Shell(std::string(FORCEBOT_CLI) + " size --manifest " + kRoot + "/data/mocap/trials.yaml --jobs 2 --out " +
                  *dir_ + " --no-report");
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string* dir_;
  static int status_;
};
std::string* Population::dir_ = nullptr;
int Population::status_ = -1;

TEST_F(Population, EnvelopeIsTheWorstAndThePercentileOfTheCases) {
  ASSERT_TRUE(status_ == 0 || status_ == 3) << status_;  // 3: no candidate covers the worst case
  const nlohmann::json env = Load(*dir_ + "/population.json");
  ASSERT_EQ(env["cases"].size(), 9u);  // 3 trials x 3 design users
  for (const std::string axis : {"x", "z"}) {
    const nlohmann::json& a = env["axes"][axis];
    // Independent reference: each case's sizing.json, read here.
    double worst = 0;
    std::string worst_case;
    for (const auto& c : env["cases"]) {
      const nlohmann::json s = Load(c["dir"].get<std::string>() + "/sizing.json");
      for (const auto& cand : s["candidates"])
        if (cand["axis"] == axis) {
          if (cand["peak_out_torque_Nm"].get<double>() > worst) {
            worst = cand["peak_out_torque_Nm"];
            worst_case = c["name"];
          }
          break;
        }
      // The worst-case selection passes every rule in every case.
      const nlohmann::json& sel = a["selection_worst_case"];
      if (status_ == 0) {
        EXPECT_TRUE(sel["found"].get<bool>()) << axis;
      }
      if (!sel["found"].get<bool>()) continue;
      bool found = false;
      for (const auto& cand : s["candidates"])
        if (cand["axis"] == axis && cand["motor"] == sel["motor"] && cand["gearbox"] == sel["gearbox"] &&
            cand["gear_ratio"] == sel["gear_ratio"]) {
          EXPECT_TRUE(cand["passes"].get<bool>()) << c["name"] << " " << axis;
          found = true;
        }
      EXPECT_TRUE(found);
    }
    const nlohmann::json& pk = FigureNamed(a, "peak torque (gearbox output)");
    EXPECT_DOUBLE_EQ(pk["worst"].get<double>(), worst) << axis;
    EXPECT_LE(pk["at_percentile"].get<double>(), worst) << axis;
    EXPECT_EQ(pk["values"].size(), 9u);
  }
  // The heavier the design user, the more the Z axis must hold up: RMS torque grows with the mass.
  const nlohmann::json& rms = FigureNamed(env["axes"]["z"], "RMS torque (gearbox output)");
  for (std::size_t trial = 0; trial < 3; ++trial) {
    EXPECT_LT(rms["values"][3 * trial].get<double>(), rms["values"][3 * trial + 1].get<double>());
    EXPECT_LT(rms["values"][3 * trial + 1].get<double>(), rms["values"][3 * trial + 2].get<double>());
  }
}

// One output transaction for the whole population: the folder is complete (manifest.json says so and lists the
// manifest and every trial as inputs), each case has its sizing.md beside its sizing.json, and population.json
// names the cases where they now are (not the work folder they were written in).
TEST_F(Population, OneTransactionWithEveryCaseInPlace) {
  ASSERT_TRUE(status_ == 0 || status_ == 3) << status_;
  const nlohmann::json m = Load(*dir_ + "/manifest.json");
  EXPECT_EQ(m["status"], "complete");
  bool manifest_input = false;
  for (const auto& in : m["inputs"])
    if (in["path"].get<std::string>().find("trials.yaml") != std::string::npos) manifest_input = true;
  EXPECT_TRUE(manifest_input);
  const nlohmann::json env = Load(*dir_ + "/population.json");
  for (const auto& c : env["cases"]) {
    const std::string d = c["dir"];
    EXPECT_EQ(d.rfind(*dir_ + "/cases/", 0), 0u) << d;
    EXPECT_TRUE(fs::exists(d + "/sizing.json")) << d;
    EXPECT_TRUE(fs::exists(d + "/sizing.md")) << d;
  }
  for (const auto& e : fs::directory_iterator(fs::path(*dir_).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(fs::path(*dir_).filename().string() + ".work"), std::string::npos)
        << "work folder left behind: " << e.path();
}

// The cluster recipe, here on one host: each case an independent `size` run by GNU parallel, then the
// envelope from their folders. Same figures and selections as the in-process run.
TEST_F(Population, GnuParallelRunsAggregateToTheSameEnvelope) {
  ASSERT_TRUE(status_ == 0 || status_ == 3) << status_;
  ASSERT_EQ(Shell("parallel --version"), 0) << "GNU parallel is missing (tools/setup installs it)";
  const std::string dir = TempDir("parallel");
  {
    std::ofstream t(dir + "/trials.txt");
    t << kRoot << "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc " << kRoot
      << "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot\n"
      << kRoot << "/data/mocap/opensim_rajagopal2016_walk/motion_capture_walk.trc " << kRoot
      << "/data/mocap/opensim_rajagopal2016_walk/grf_walk.mot\n"
      << kRoot << "/data/mocap/addbiomech_subject4/walking1.trc " << kRoot
      << "/data/mocap/addbiomech_subject4/walking1_grf.mot\n";
  }
  ASSERT_EQ(Shell("parallel -j2 --colsep ' ' " + std::string(FORCEBOT_CLI) +
                " size --trial {1} --grf {2} --design-mass {3} --no-report --out " + dir +
                "/cases/{1/.}_{3}kg :::: " + dir + "/trials.txt ::: 60 90 120 || true"),
            0);  // a case may exit 3 (no candidate passes it); its sizing.json is still written
  EXPECT_EQ(Shell(std::string(FORCEBOT_CLI) + " size --aggregate " + dir + "/cases/* --out " + dir + "/env --no-report"),
            status_);
  const nlohmann::json a = Load(*dir_ + "/population.json");
  const nlohmann::json b = Load(dir + "/env/population.json");
  ASSERT_EQ(b["cases"].size(), 9u);
  for (const std::string axis : {"x", "z"}) {
    for (const auto& f : a["axes"][axis]["figures"]) {
      const nlohmann::json& g = FigureNamed(b["axes"][axis], f["name"]);
      EXPECT_NEAR(f["worst"].get<double>(), g["worst"].get<double>(), 1e-9) << axis << " " << f["name"];
      EXPECT_NEAR(f["at_percentile"].get<double>(), g["at_percentile"].get<double>(), 1e-9) << axis << " " << f["name"];
    }
    for (const char* sel : {"selection_worst_case", "selection_at_percentile"})
      for (const char* k : {"found", "motor", "gearbox", "gear_ratio", "cases_passing"})
        if (a["axes"][axis][sel].contains(k)) {
          EXPECT_EQ(a["axes"][axis][sel][k], b["axes"][axis][sel][k]) << axis << " " << sel << " " << k;
        }
  }
}

TEST(PopulationCli, BadInputExitsTwo) {
  const std::string dir = TempDir("bad");
  const std::string cli = FORCEBOT_CLI;
  EXPECT_EQ(Shell(cli + " size --aggregate " + dir + " --out " + dir + "/o"), 2);  // no sizing.json there
  std::ofstream(dir + "/m.yaml") << "population:\n  design_masses_kg: [60, 72600]\ntrials: []\n";
  EXPECT_EQ(Shell(cli + " size --manifest " + dir + "/m.yaml --out " + dir + "/o"), 2);  // grams, not kg
  EXPECT_EQ(Shell(cli + " size --manifest " + kRoot + "/data/mocap/trials.yaml --jobs 0 --out " + dir + "/o"), 2);
}

}  // namespace
