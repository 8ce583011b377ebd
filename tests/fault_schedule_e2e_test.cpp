// Random fault schedules end to end: `forcebot faults` on the shipped trials (data/mocap/trials.yaml) and the
// shipped profile, a few hundred schedules on the ideal-gantry rig, a sample on the simulated rig and two on the CAN
// rehearsal. Every property must hold on every schedule, every fault kind must have been injected, and the reset
// properties must have been exercised; faults.json must carry what the README says.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

TEST(FaultScheduleEndToEnd, EveryPropertyHoldsOnTheShippedTrials) {
  const fs::path out = fs::temp_directory_path() / ("forcebot_faults_e2e_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string(FORCEBOT_CLI) + " faults --count 300 --seed 11 --sim-sample 20 --can-sample 2 --out " +
                          out.string() + " > " + (out.string() + ".txt") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(out.string() + ".txt");
  std::stringstream buffer;
  buffer << log.rdbuf();
  const std::string text = buffer.str();
  ASSERT_EQ(rc, 0) << text;
  std::ifstream in(out / "faults.json");
  ASSERT_TRUE(in) << text;
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["count"], 300);
  EXPECT_EQ(j["trials"].size(), 3u);
  EXPECT_TRUE(j["failures"].empty()) << j["failures"].dump(2);
  const auto& ideal = j["plants"]["ideal"];
  EXPECT_EQ(ideal["schedules"], 300);
  EXPECT_EQ(ideal["passed"], 300);
  for (const auto& [kind, n] : ideal["faults_by_kind"].items())
    if (kind != "bus_off") {
      EXPECT_GT(n.get<long>(), 5) << kind << " rarely injected";
    }
  for (const auto& [name, p] : ideal["properties"].items()) {
    EXPECT_EQ(p["pass"], p["checked"]) << name;
    EXPECT_GT(p["checked"].get<long>(), 50) << name << " rarely exercised";
  }
  EXPECT_EQ(j["plants"]["sim"]["passed"], 20);
  EXPECT_EQ(j["plants"]["can-sim"]["passed"], 2);
  EXPECT_EQ(j["plants"]["can-sim"]["faults_by_kind"]["bus_off"].get<long>(), 2) << "a bus-off in every CAN schedule";
  fs::remove_all(out);
  fs::remove(out.string() + ".txt");
}

}  // namespace
