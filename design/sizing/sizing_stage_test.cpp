// Tests of the linear stage's own rules (stage_force, stage_drive_torque, stage_speed, stage_accel) on
// synthetic demands whose outcome is computed by hand, the row tables they read, the stage file's
// validation, and the shipped OSP-E32BHD figures against the catalogue page they cite.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "control/common/input_error.hpp"
#include "design/sizing/catalog.hpp"
#include "design/sizing/sizing.hpp"

namespace forcebot::sizing {
namespace {

// A stage with round numbers: force 2000 N up to 1 m/s, 1500 N up to 3 m/s; torque 80 N·m up to 1 m/s,
// 60 N·m up to 3 m/s, and 50 N·m for strokes from 1 to 2 m; 4 m/s, 30 m/s^2; 0.25 m/rev.
const char* kStages = R"(linear_stages:
  - id: s
    maker: m
    model: m
    guide: g
    travel_per_rev_m:  {value: 0.25, verified: true, source: s}
    no_load_torque_Nm: {value: 2, verified: true, source: s}
    max_speed_mps:     {value: 4, verified: true, source: s}
    max_accel_mps2:    {value: 30, verified: true, source: s}
    max_action_force_N:
      - {up_to_speed_mps: 1, value: 2000, verified: true, source: s}
      - {up_to_speed_mps: 3, value: 1500, verified: true, source: s}
    max_drive_torque_Nm:
      by_speed:
        - {up_to_speed_mps: 1, value: 80, verified: true, source: s}
        - {up_to_speed_mps: 3, value: 60, verified: true, source: s}
      by_stroke:
        - {up_to_stroke_m: 1, value: 90, verified: true, source: s}
        - {up_to_stroke_m: 2, value: 50, verified: true, source: s}
)";

const char* kMotors = R"(motors:
  - {id: m, maker: m, model: m, family: m,
     rated_power_W: {value: 2000, verified: true, source: s}, rated_torque_Nm: {value: 100, verified: true, source: s},
     peak_torque_Nm: {value: 300, verified: true, source: s}, rated_speed_rpm: {value: 3000, verified: true, source: s},
     max_speed_rpm: {value: 100000, verified: true, source: s}, rotor_inertia_kgm2: {value: 1e-3, verified: true, source: s},
     torque_constant_Nm_per_A: {value: 0.6, verified: true, source: s}, max_inertia_ratio: {value: 1000, verified: true, source: s}}
)";
const char* kGears = R"(gearboxes:
  - id: g
    maker: g
    model: g
    kind: test
    ratios:
      - {ratio: {value: 1, verified: true, source: s}, efficiency: {value: 1, verified: true, source: s},
         input_inertia_kgm2: {value: 0, verified: true, source: s}, rated_output_torque_Nm: {value: .inf, verified: true, source: s},
         peak_output_torque_Nm: {value: .inf, verified: true, source: s}, max_input_speed_rpm: {value: .inf, verified: true, source: s}}
)";

struct Fixture {
  Catalog cat = ParseCatalog(kMotors, "m.yaml", kGears, "g.yaml");
  std::vector<LinearStage> stages = ParseLinearStages(kStages, "s.yaml");
  AxisMechanics Mech(double stroke_m) const {
    AxisMechanics m;
    m.travel_per_rev_m = 0.25;
    m.moving_mass_kg = 1.0;
    m.stage = &stages.front();
    m.stroke_m = stroke_m;
    return m;
  }
  Candidate Eval(const std::vector<AxisDemand>& feet, double stroke_m = 0.5) const {
    return EvaluateCandidate("z", feet, cat.motors.front(), cat.gearboxes.front(), cat.gearboxes.front().ratios.front(),
                             Mech(stroke_m), Margins{});
  }
};

// One sample pair: force F at speed v (and a = acc), 1 kHz.
AxisDemand Samples(const std::vector<std::array<double, 3>>& fva, const std::string& label = "right") {
  AxisDemand d;
  d.label = label;
  for (std::size_t k = 0; k < fva.size(); ++k) {
    d.t_s.push_back(1e-3 * static_cast<double>(k));
    d.force_N.push_back(fva[k][0]);
    d.v_mps.push_back(fva[k][1]);
    d.a_mps2.push_back(fva[k][2]);
  }
  return d;
}

const RuleCheck* Find(const Candidate& c, const std::string& rule) {
  for (const RuleCheck& r : c.checks) {
    if (r.rule == rule) return &r;
  }
  return nullptr;
}

// The check of `rule` (a failed expectation and a blank check when the candidate has none).
const RuleCheck& Get(const Candidate& c, const std::string& rule) {
  if (const RuleCheck* r = Find(c, rule)) return *r;
  ADD_FAILURE() << "no check " << rule;
  static const RuleCheck kNone;
  return kNone;
}

TEST(StageRows, StepTableReadOnTheSafeSide) {
  Fixture f;
  const LinearStage& s = f.stages.front();
  EXPECT_DOUBLE_EQ(RowLimit(s.max_force_by_speed, 0.0), 2000);
  EXPECT_DOUBLE_EQ(RowLimit(s.max_force_by_speed, 1.0), 2000);        // a row applies up to and including its speed
  EXPECT_DOUBLE_EQ(RowLimit(s.max_force_by_speed, 1.0001), 1500);     // between rows: the next (lower) one
  EXPECT_DOUBLE_EQ(RowLimit(s.max_force_by_speed, 9.0), 1500);        // past the last row: the last
  // The lower of the speed and the stroke row.
  EXPECT_DOUBLE_EQ(StageTorqueLimit_Nm(s, 0.5, 0.5), 80);             // speed 80, stroke 90
  EXPECT_DOUBLE_EQ(StageTorqueLimit_Nm(s, -0.5, 1.5), 50);            // |v|; stroke 1.5 m reads the 2 m row: 50
  EXPECT_DOUBLE_EQ(StageTorqueLimit_Nm(s, 2.0, 0.5), 60);
}

TEST(StageRules, EveryCandidateOfAStagedAxisHasTheFourRules) {
  Fixture f;
  const Candidate c = f.Eval({Samples({{100, 0.1, 1}, {100, 0.1, 1}})});
  for (const char* rule : {"stage_force", "stage_drive_torque", "stage_speed", "stage_accel"}) {
    EXPECT_NE(Find(c, rule), nullptr) << rule;
  }
  EXPECT_TRUE(c.passes);
  // No stage named: no stage rules (the sizing job refuses such a profile; the maths does not invent limits).
  AxisMechanics bare = f.Mech(0.5);
  bare.stage = nullptr;
  const Candidate b = EvaluateCandidate("z", {Samples({{100, 0.1, 1}})}, f.cat.motors.front(), f.cat.gearboxes.front(),
                                        f.cat.gearboxes.front().ratios.front(), bare, Margins{});
  EXPECT_EQ(Find(b, "stage_force"), nullptr);
}

TEST(StageRules, ForceIsJudgedAgainstTheRowOfItsOwnSpeed) {
  Fixture f;
  // 1600 N at 0.5 m/s: 1600 x 1.2 = 1920 <= 2000 passes; 1300 N at 2 m/s: 1560 > 1500 fails. The worst
  // sample is the smaller force at the higher speed, not the largest force.
  const Candidate c = f.Eval({Samples({{1600, 0.5, 0}, {1300, 2.0, 0}})});
  const RuleCheck& r = Get(c, "stage_force");
  EXPECT_DOUBLE_EQ(r.demand, 1300);
  EXPECT_DOUBLE_EQ(r.limit, 1500);
  EXPECT_FALSE(r.passes);
  EXPECT_FALSE(c.passes);
  // Exactly on the threshold passes: 2000 / 1.2 N at 1 m/s.
  const Candidate edge = f.Eval({Samples({{2000.0 / 1.2, 1.0, 0}})});
  EXPECT_TRUE(Get(edge, "stage_force").passes);
}

TEST(StageRules, DriveTorqueIsTheGearboxOutputTorqueAgainstTheLowerRow) {
  Fixture f;
  // tau_o = F p / 2pi = 1000 x 0.25 / 2pi = 39.79 N·m. Stroke 0.5 m, 0.5 m/s: limit 80 -> passes.
  const double tau = 1000.0 * 0.25 / (2.0 * M_PI);
  const Candidate ok = f.Eval({Samples({{1000, 0.5, 0}})});
  const RuleCheck& r = Get(ok, "stage_drive_torque");
  EXPECT_NEAR(r.demand, tau, 1e-9);
  EXPECT_DOUBLE_EQ(r.limit, 80);
  EXPECT_TRUE(r.passes);
  // Same demand on a 1.5 m stroke: the stroke row (50) decides: 39.79 x 1.2 = 47.7 <= 50 passes; 1100 N fails.
  EXPECT_DOUBLE_EQ(Get(f.Eval({Samples({{1000, 0.5, 0}})}, 1.5), "stage_drive_torque").limit, 50);
  EXPECT_FALSE(Get(f.Eval({Samples({{1100, 0.5, 0}})}, 1.5), "stage_drive_torque").passes);
}

TEST(StageRules, SpeedAndAccelerationAgainstTheStageMaxima) {
  Fixture f;
  // 4 / 1.1 m/s passes the 4 m/s limit exactly; 3.7 m/s fails (3.7 x 1.1 = 4.07). 30 / 1.1 m/s^2 likewise.
  EXPECT_TRUE(Get(f.Eval({Samples({{0, 4.0 / 1.1, 30.0 / 1.1}})}), "stage_speed").passes);
  EXPECT_TRUE(Get(f.Eval({Samples({{0, 4.0 / 1.1, 30.0 / 1.1}})}), "stage_accel").passes);
  const Candidate c = f.Eval({Samples({{0, 3.7, -28.0}})});
  EXPECT_FALSE(Get(c, "stage_speed").passes);
  EXPECT_FALSE(Get(c, "stage_accel").passes);
  EXPECT_DOUBLE_EQ(Get(c, "stage_accel").demand, 28.0);
  EXPECT_EQ(c.reasons.size(), 2u);
}

TEST(StageRules, TheWorseFootIsTheOneNearerItsLimit) {
  Fixture f;
  // right 1600 N at 0.5 m/s (80 % of 2000), left 1250 N at 2 m/s (83 % of 1500): left decides.
  const Candidate c = f.Eval({Samples({{1600, 0.5, 0}}, "right"), Samples({{1250, 2.0, 0}}, "left")});
  const RuleCheck& r = Get(c, "stage_force");
  EXPECT_EQ(r.foot, 1);
  EXPECT_DOUBLE_EQ(r.demand, 1250);
}

TEST(StageFile, RejectsUnsortedRowsAndMissingTables) {
  std::string bad = kStages;
  bad.replace(bad.find("up_to_speed_mps: 3, value: 1500"), 18, "up_to_speed_mps: 1");
  try {
    ParseLinearStages(bad, "bad.yaml");
    FAIL() << "unsorted rows accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("linear_stages[s].max_action_force_N[1].up_to_speed_mps"), std::string::npos)
        << e.what();
  }
  std::string missing = kStages;
  missing.erase(missing.find("    max_drive_torque_Nm:"));
  EXPECT_THROW(ParseLinearStages(missing, "missing.yaml"), InputError);
}

TEST(StageFile, ShippedOspe32BhdHasTheCataloguePageFigures) {
  const Catalog c = LoadCatalogDir(std::string(FORCEBOT_SOURCE_DIR) + "/data/catalog");
  const LinearStage* z = c.FindLinearStage("parker_ospe32_bhd");
  ASSERT_NE(z, nullptr);
  // Parker PDE2600PNUK p. 310, tables T1 and T2 (OSP-E32BHD column).
  EXPECT_DOUBLE_EQ(z->travel_per_rev_m.value, 0.240);
  EXPECT_DOUBLE_EQ(z->no_load_torque_Nm.value, 2.2);
  EXPECT_DOUBLE_EQ(RowLimit(z->max_force_by_speed, 0.9), 1870);
  EXPECT_DOUBLE_EQ(RowLimit(z->max_force_by_speed, 2.0), 1560);
  EXPECT_DOUBLE_EQ(StageTorqueLimit_Nm(*z, 1.0, 0.5), 71);
  EXPECT_DOUBLE_EQ(z->max_accel_mps2.value, 40);
  EXPECT_TRUE(z->travel_per_rev_m.verified);
  EXPECT_NE(z->travel_per_rev_m.source.find("p. 310"), std::string::npos);
  // Max drive-shaft speed 2500 min^-1 (T1) is 10 m/s at 240 mm/rev: the page agrees with itself.
  EXPECT_NEAR(z->max_speed_mps.value / z->travel_per_rev_m.value * 60.0, 2500.0, 1e-9);
  // The X stage's catalogue was not found: none of its numbers may claim to be read.
  const LinearStage* x = c.FindLinearStage("parker_hmrb18");
  ASSERT_NE(x, nullptr);
  for (const Quantity* q : QuantitiesOf(*x)) EXPECT_FALSE(q->verified) << q->key;
}

}  // namespace
}  // namespace forcebot::sizing
