// Tests of the bus layout parser and the bus-load plan, with the hand count of the default layout.
#include "control/can/bus_plan.hpp"
#include "control/can/can_json.hpp"

#include <gtest/gtest.h>

#include <string>

#include "control/common/input_error.hpp"

namespace forcebot::can {
namespace {

const std::string kDefault = std::string(FORCEBOT_SOURCE_DIR) + "/control/can/default_bus.yaml";

TEST(WorstCaseFrameBits, Formula) {
  // 8n + 47 + floor((34 + 8n - 1) / 4)
  EXPECT_EQ(WorstCaseFrameBits(0), 47 + 8);        // 33/4 = 8
  EXPECT_EQ(WorstCaseFrameBits(1), 8 + 47 + 10);   // 41/4 = 10
  EXPECT_EQ(WorstCaseFrameBits(2), 16 + 47 + 12);  // 49/4 = 12
  EXPECT_EQ(WorstCaseFrameBits(6), 48 + 47 + 20);  // 81/4 = 20
  EXPECT_EQ(WorstCaseFrameBits(8), 64 + 47 + 24);  // 97/4 = 24
}

// The hand count of default_bus.yaml (1 Mbit/s, 1 ms cycle => 1000 bits of capacity per cycle).
// Frame lengths: dlc0 = 55, dlc1 = 65, dlc6 = 115, dlc8 = 135 bits.
//   right (can0):
//     sync                      dlc0 x 1      = 55
//     host heartbeat (50 ms)    dlc1 x 0.02   = 1.3
//     estop heartbeat (100 ms)  dlc1 x 0.01   = 0.65
//     per drive (right_x, right_z):
//       rpdo1 cw+target vel     dlc6 x 1      = 115
//       tpdo1 sw+position       dlc6 x 1      = 115
//       tpdo2 vel+inputs /10    dlc8 x 0.1    = 13.5
//       heartbeat (100 ms)      dlc1 x 0.01   = 0.65
//       emcy budget 10 Hz       dlc8 x 0.01   = 1.35
//       drive total                           = 245.5   x 2 = 491
//     ATI right_ft every 2nd cycle:
//       request                 dlc0 x 0.5    = 27.5
//       reply A                 dlc8 x 0.5    = 67.5
//       reply B                 dlc6 x 0.5    = 57.5    => 152.5
//     total = 55 + 1.3 + 0.65 + 491 + 152.5 = 700.45 bits per cycle -> 70.045 %
//   left (can1): the same without the E-stop: 700.45 - 0.65 = 699.8 -> 69.98 %
TEST(BusPlan, DefaultLayoutMatchesHandCount) {
  const BusLayout L = LoadBusLayout(kDefault);
  const BusPlan plan = PlanBuses(L);
  ASSERT_EQ(plan.buses.size(), 2u);
  EXPECT_EQ(plan.buses[0].interface, "can0");
  EXPECT_NEAR(plan.buses[0].worst_bits_per_cycle, 700.45, 1e-9);
  EXPECT_NEAR(plan.buses[0].load, 0.70045, 1e-12);
  EXPECT_NEAR(plan.buses[1].worst_bits_per_cycle, 699.8, 1e-9);
  EXPECT_NEAR(plan.buses[1].load, 0.6998, 1e-12);
  // frame count: sync, host hb, estop, 2 x (rpdo1, tpdo1, tpdo2, hb, emcy), 3 ATI frames
  EXPECT_EQ(plan.buses[0].frames.size(), 3u + 10u + 3u);
  const PlanCheck check = CheckPlan(L);
  EXPECT_TRUE(check.ok);
  EXPECT_TRUE(check.problems.empty());
}

TEST(BusPlan, JsonHasTheContractFields) {
  const BusPlan plan = PlanBuses(LoadBusLayout(kDefault));
  const auto j = PlanToJson(plan);
  ASSERT_TRUE(j.contains("buses"));
  const auto& b = j["buses"][0];
  for (const char* k : {"name", "bitrate_bps", "cycle_s", "frames", "worst_bits_per_cycle", "load"}) {
    EXPECT_TRUE(b.contains(k)) << k;
  }
  const auto& f = b["frames"][0];
  for (const char* k : {"name", "id", "dlc", "per_cycle"}) EXPECT_TRUE(f.contains(k)) << k;
  EXPECT_EQ(f["name"], "sync");
  EXPECT_EQ(f["id"], 0x80);
  double sum = 0;
  for (const auto& fr : b["frames"]) sum += fr["per_cycle"].get<double>() * fr["worst_bits"].get<double>();
  EXPECT_NEAR(sum, b["worst_bits_per_cycle"].get<double>(), 1e-9);
  EXPECT_NE(PlanToText(plan).find("70.0 % load"), std::string::npos);
}

TEST(BusPlan, SensorEveryCycleIsRefusedWithSuggestions) {
  BusLayout L = LoadBusLayout(kDefault);
  L.buses[0].ati[0].poll_every_cycles = 1;  // +152.5 bits -> 852.95 bits -> 85.3 %
  const BusPlan plan = PlanBuses(L);
  EXPECT_NEAR(plan.buses[0].worst_bits_per_cycle, 700.45 + 152.5, 1e-9);
  const PlanCheck check = CheckPlan(L);
  EXPECT_FALSE(check.ok);
  ASSERT_EQ(check.problems.size(), 1u);
  EXPECT_NE(check.problems[0].find("bus right (can0)"), std::string::npos) << check.problems[0];
  EXPECT_NE(check.problems[0].find("85.3 %"), std::string::npos) << check.problems[0];
  bool poll = false, move = false;
  for (const auto& s : check.suggestions) {
    if (s.find("poll ATI right_ft every 2 cycles") != std::string::npos) poll = true;
    if (s.find("move ATI right_ft to can1") != std::string::npos) move = true;
  }
  EXPECT_TRUE(poll);
  // can1 with both sensors at 2 cycles + this one at 1: 699.8 + 305 = 1004.8 bits > 80 %: no move offered.
  EXPECT_FALSE(move);
  // Full maps as well (TPDO2 velocity + inputs every cycle too): + 2 x 135 x 0.9 = 243 -> 1095.95 bits.
  for (auto& d : L.buses[0].drives) d.tpdo[1].every_cycles = 1;
  EXPECT_NEAR(PlanBuses(L).buses[0].worst_bits_per_cycle, 852.95 + 243.0, 1e-9);
}

TEST(BusPlan, EverythingOnOneBusIsAboutTwoMegabits) {
  // The DESIGN fact: 4 axes with full maps, 2 sensors every cycle and SYNC need ~1.6-2.0 Mbit/s.
  BusLayout L = LoadBusLayout(kDefault);
  for (auto& d : L.buses[1].drives) L.buses[0].drives.push_back(d);
  for (auto& a : L.buses[1].ati) L.buses[0].ati.push_back(a);
  L.buses.pop_back();
  for (auto& a : L.buses[0].ati) a.poll_every_cycles = 1;
  for (auto& d : L.buses[0].drives) {
    d.tpdo[1].every_cycles = 1;  // statusword+position and velocity+inputs every cycle
    d.emcy_budget_hz = 0;
  }
  const BusPlan plan = PlanBuses(L);
  // 55 sync + 1.3 host hb + 0.65 estop + 4 x (115 + 115 + 135 + 0.65) + 2 x 305 = 2129.55
  EXPECT_NEAR(plan.buses[0].worst_bits_per_cycle, 2129.55, 1e-9);
  EXPECT_GT(plan.buses[0].load, 2.0);
  const PlanCheck check = CheckPlan(L);
  EXPECT_FALSE(check.ok);
  ASSERT_FALSE(check.suggestions.empty());
  EXPECT_NE(check.suggestions[0].find("no single change"), std::string::npos);
}

TEST(BusLayoutParse, ErrorsNameFileLineAndKey) {
  const std::string bad_key = R"(bus:
  buses:
    - name: right
      interface: can0
      bitrate_bps: 1000000
      cycle_s: 0.001
      drives:
        - name: right_x
          node_id: 1
          foot: right
          axis: x
          heartbeat_perod_s: 0.1
          rpdo: [{number: 1, objects: [controlword, target_velocity]}]
          tpdo: [{number: 1, objects: [statusword, position_actual]}]
)";
  try {
    ParseBusLayoutText(bad_key, "p.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("p.yaml:12:"), std::string::npos) << m;
    EXPECT_NE(m.find("bus.buses[0].drives[0].heartbeat_perod_s: unknown key"), std::string::npos) << m;
  }
  std::string bad_obj = bad_key;
  bad_obj.replace(bad_obj.find("heartbeat_perod_s"), 17, "heartbeat_period_s");
  bad_obj.replace(bad_obj.find("position_actual"), 15, "position_actuel");
  try {
    ParseBusLayoutText(bad_obj, "p.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'position_actuel'"), std::string::npos) << e.what();
  }
  std::string big_pdo = bad_key;
  big_pdo.replace(big_pdo.find("heartbeat_perod_s"), 17, "heartbeat_period_s");
  big_pdo.replace(big_pdo.find("[statusword, position_actual]"), 29,
                  "[statusword, position_actual, velocity_actual]");
  try {
    ParseBusLayoutText(big_pdo, "p.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("maps 10 bytes"), std::string::npos) << e.what();
  }
}

TEST(BusLayoutParse, CollidingIdsAndDuplicateAxesAreRefused) {
  BusLayout L = LoadBusLayout(kDefault);
  L.buses[0].ati[0].base_id = 0x01;  // 0x010..0x01F: collides with the E-stop frame 0x010
  auto problems = ValidateBusLayout(L);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("0x10 used by both estop and right_ft"), std::string::npos) << problems[0];

  L = LoadBusLayout(kDefault);
  L.buses[1].drives[0].axis = Axis::kZ;
  L.buses[1].drives[0].foot = Foot::kLeft;  // left_x now claims left z too
  problems = ValidateBusLayout(L);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("foot left axis z driven by both"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace forcebot::can
