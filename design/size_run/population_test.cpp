// Tests of population sizing: the plan from a manifest (and its errors), and the envelope from
// hand-written sizing.json files whose worst case, percentile and selections are worked out by hand.
#include "design/size_run/population.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/common/input_error.hpp"

namespace forcebot::sizing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kRoot = FORCEBOT_SOURCE_DIR;

std::string Dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_population_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

nlohmann::json Candidate(const std::string& axis, const std::string& motor, bool passes, double peak_out,
                         double rms_out, double speed, double inertia, double margin) {
  return {{"axis", axis},         {"motor", motor},          {"gearbox", "g"},          {"gear_ratio", 3.0},
          {"passes", passes},     {"min_margin", margin},     {"peak_out_torque_Nm", peak_out},
          {"rms_out_torque_Nm", rms_out}, {"peak_out_speed_rpm", speed}, {"peak_force_N", 10 * peak_out},
          {"peak_speed_mps", speed / 500}, {"peak_motor_torque_Nm", peak_out / 3},
          {"rms_motor_torque_Nm", rms_out / 3}, {"peak_motor_speed_rpm", 3 * speed}, {"inertia_ratio", inertia}};
}

// Case i: peak torque (5, 9, 7)[i] on both axes; the 1 kW motor passes in cases 0 and 2, the 1.5 kW in all.
std::string WriteCase(const std::string& root, int i) {
  const double peak[3] = {5, 9, 7}, rms[3] = {2, 3, 4}, speed[3] = {1000, 1200, 1100};
  const std::string dir = root + "/case" + std::to_string(i);
  fs::create_directories(dir);
  nlohmann::json j;
  j["trial"] = {{"markers_file", "t" + std::to_string(i) + ".trc"}, {"subject_mass_kg", 70.0}, {"walking_speed_mps", 1.2}};
  j["design_mass_kg"] = 60.0 + 30 * i;
  j["candidates"] = nlohmann::json::array();
  for (const char* axis : {"x", "z"}) {
    j["candidates"].push_back(Candidate(axis, "omron_r88m_1l1k030t", i != 1, peak[i], rms[i], speed[i], 2.0 + i, 0.1 * (i + 1)));
    j["candidates"].push_back(Candidate(axis, "omron_r88m_1l1k530t", true, peak[i], rms[i], speed[i], 1.0 + i, 0.5));
  }
  std::ofstream(dir + "/sizing.json") << j.dump(1);
  return dir;
}

TEST(Population, EnvelopeAndSelectionsByHand) {
  const std::string root = Dir("env");
  const std::vector<std::string> dirs = {WriteCase(root, 0), WriteCase(root, 1), WriteCase(root, 2)};
  const Catalog catalog = LoadCatalogDir(kRoot + "/data/catalog");
  const Envelope e = AggregateSizings(dirs, 50, catalog);
  ASSERT_EQ(e.cases.size(), 3u);
  const EnvelopeFigure& peak = e.x.figures[0];
  EXPECT_DOUBLE_EQ(peak.worst, 9);
  EXPECT_EQ(peak.worst_case, "case1");
  EXPECT_DOUBLE_EQ(peak.at_percentile, 7);  // median of 5, 7, 9
  EXPECT_DOUBLE_EQ(e.z.figures[1].worst, 4);
  EXPECT_EQ(e.z.figures[1].worst_case, "case2");
  // The worst case needs the 1.5 kW motor; half of the cases are covered by the smaller 1 kW one.
  EXPECT_EQ(e.x.worst_case.motor, "omron_r88m_1l1k530t");
  EXPECT_EQ(e.x.worst_case.cases_passing, 3u);
  EXPECT_DOUBLE_EQ(e.x.worst_case.inertia_ratio, 3.0);
  EXPECT_EQ(e.x.at_percentile.motor, "omron_r88m_1l1k030t");
  EXPECT_EQ(e.x.at_percentile.cases_passing, 2u);
  EXPECT_DOUBLE_EQ(e.x.at_percentile.min_margin, 0.1);
  EXPECT_EQ(e.x.at_percentile.uncovered, std::vector<std::string>{"case1"});
  // p95 of three cases needs all three.
  EXPECT_EQ(AggregateSizings(dirs, 95, catalog).x.at_percentile.motor, "omron_r88m_1l1k530t");
  EXPECT_EQ(PercentileName(95), "p95");
}

TEST(Population, BadFoldersAndManifests) {
  const std::string root = Dir("bad");
  const Catalog catalog = LoadCatalogDir(kRoot + "/data/catalog");
  try {
    AggregateSizings({root}, 95, catalog);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("sizing.json: cannot read"));
  }
  std::ofstream(root + "/sizing.json") << "{\"trial\": {}}";
  EXPECT_THROW(AggregateSizings({root}, 95, catalog), InputError);
  std::ofstream(root + "/m.yaml") << "population:\n  design_masses_kg: [60, 72600]\ntrials: []\n";
  try {
    PlanPopulation(root + "/m.yaml", SizeOptions{}, {}, -1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("design user mass 72600 kg is outside 20.00-300.0 kg"));
  }
  std::ofstream(root + "/p.yaml") << "population:\n  percentile: 0\ntrials: []\n";
  EXPECT_THROW(PlanPopulation(root + "/p.yaml", SizeOptions{}, {}, -1), InputError);
}

TEST(Population, ShippedManifestPlansEveryTrialAtEveryMass) {
  SizeOptions base;
  base.out_dir = "/tmp/pop";
  const PopulationPlan plan = PlanPopulation(kRoot + "/data/mocap/trials.yaml", base, {}, -1);
  EXPECT_EQ(plan.design_masses_kg, (std::vector<double>{60, 90, 120}));
  EXPECT_DOUBLE_EQ(plan.percentile, 95);
  ASSERT_EQ(plan.cases.size(), 9u);
  EXPECT_EQ(plan.cases[0].name, "subject01_walk1_60kg");
  EXPECT_DOUBLE_EQ(plan.cases[2].options.load.design_mass_kg, 120);
  EXPECT_EQ(plan.cases[0].options.out_dir, "/tmp/pop/cases/subject01_walk1_60kg");
  EXPECT_EQ(PlanPopulation(kRoot + "/data/mocap/trials.yaml", base, {75}, 50).cases.size(), 3u);
}

// population.walking_speeds_mps multiplies the cases; each case names its speed and carries it to the sizing run.
TEST(Population, WalkingSpeedsFromTheManifestOrTheCommandLine) {
  const std::string root = Dir("speeds");
  const std::string trials = kRoot + "/data/mocap/trials.yaml";
  std::ifstream in(trials);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // The shipped manifest with its paths made absolute and a speeds list added under population:.
  const std::string dir = kRoot + "/data/mocap/";
  for (const char* key : {"\n    markers: ", "\n    grf: "})
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1))
      text.insert(at + std::string(key).size(), dir);
  text.replace(text.find("  percentile: 95"), 16, "  percentile: 95\n  walking_speeds_mps: [0.6, 1.0]");
  std::ofstream(root + "/m.yaml") << text;
  SizeOptions base;
  base.out_dir = "/tmp/pop";
  const PopulationPlan plan = PlanPopulation(root + "/m.yaml", base, {}, -1);
  EXPECT_EQ(plan.walking_speeds_mps, (std::vector<double>{0.6, 1.0}));
  ASSERT_EQ(plan.cases.size(), 18u);
  EXPECT_EQ(plan.cases[1].name, "subject01_walk1_60kg_1mps");
  EXPECT_DOUBLE_EQ(plan.cases[1].options.walking_speed_mps, 1.0);
  EXPECT_EQ(plan.cases[1].options.out_dir, "/tmp/pop/cases/subject01_walk1_60kg_1mps");
  PopulationOverrides o;
  o.speeds_mps = {0.8};
  o.masses_kg = {90};
  const PopulationPlan one = PlanPopulation(root + "/m.yaml", base, o);
  ASSERT_EQ(one.cases.size(), 3u);
  EXPECT_DOUBLE_EQ(one.cases[2].options.walking_speed_mps, 0.8);

  std::ofstream(root + "/bad.yaml") << "population:\n  walking_speeds_mps: [0.6, -1]\ntrials: []\n";
  try {
    PlanPopulation(root + "/bad.yaml", base, {}, -1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("bad.yaml: walking speed -1.00 m/s is outside (0, 5] m/s"));
  }
  std::ofstream(root + "/seg.yaml") << "population:\n  segments: some\ntrials: []\n";
  try {
    PlanPopulation(root + "/seg.yaml", base, {}, -1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("seg.yaml:2: segments: 'some' must be all or longest"));
  }
}

}  // namespace
}  // namespace forcebot::sizing
