// Tests of the catalog loader: the shipped catalog loads clean with provenance on every number, and each
// kind of bad entry is an InputError naming the file, line and key.
#include "design/sizing/catalog.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "control/common/input_error.hpp"

namespace forcebot::sizing {
namespace {

const std::string kDir = std::string(FORCEBOT_SOURCE_DIR) + "/data/catalog";

// One valid motor and one valid gearbox, to be broken one key at a time.
const char* kMotor = R"(motors:
  - id: m1
    maker: Acme
    model: M-1
    family: test
    rated_power_W:            {value: 1000, verified: true, source: "s"}
    rated_torque_Nm:          {value: 3.2,  verified: true, source: "s"}
    peak_torque_Nm:           {value: 9.5,  verified: true, source: "s"}
    rated_speed_rpm:          {value: 3000, verified: true, source: "s"}
    max_speed_rpm:            {value: 5000, verified: true, source: "s"}
    rotor_inertia_kgm2:       {value: 2e-4, verified: false, source: "estimate"}
    torque_constant_Nm_per_A: {value: 0.6,  verified: true, source: "s"}
    max_inertia_ratio:        {value: 10,   verified: false, source: "estimate"}
)";

const char* kGear = R"(gearboxes:
  - id: g1
    maker: Acme
    model: G-1
    kind: inline planetary
    ratios:
      - ratio:                  {value: 3,      verified: true, source: "s"}
        efficiency:             {value: 0.97,   verified: true, source: "s"}
        input_inertia_kgm2:     {value: 4e-4,   verified: true, source: "s"}
        rated_output_torque_Nm: {value: 100,    verified: true, source: "s"}
        peak_output_torque_Nm:  {value: 200,    verified: true, source: "s"}
        max_input_speed_rpm:    {value: .inf,   verified: true, source: "s"}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the InputError that parsing throws ("" if it does not throw).
std::string ErrorOf(const std::string& motors, const std::string& gears) {
  try {
    ParseCatalog(motors, "bad_motors.yaml", gears, "bad_gearboxes.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Catalog, ShippedCatalogLoadsWithProvenanceOnEveryNumber) {
  const Catalog c = LoadCatalogDir(kDir);
  EXPECT_GE(c.motors.size(), 12u);
  EXPECT_GE(c.gearboxes.size(), 5u);
  std::size_t numbers = 0, verified = 0;
  auto check = [&](const Quantity& q) {
    ++numbers;
    verified += q.verified;
    EXPECT_FALSE(q.source.empty()) << q.key;
    EXPECT_FALSE(std::isnan(q.value)) << q.key;
    // Policy of the catalog: an unverified number says how it was come by (README.md beside the files).
    if (!q.verified) {
      bool says = false;
      for (const char* how : {"estimate", "inferred", "derived", "chosen", "uncertain reading"})
        says |= q.source.rfind(how, 0) == 0;
      EXPECT_TRUE(says) << q.key << ": " << q.source;
    }
  };
  for (const Motor& m : c.motors) {
    for (const Quantity* q : QuantitiesOf(m)) check(*q);
    EXPECT_GE(m.peak_torque_Nm.value, m.rated_torque_Nm.value) << m.id;
  }
  for (const Gearbox& g : c.gearboxes) {
    EXPECT_FALSE(g.ratios.empty()) << g.id;
    for (const GearStage& s : g.ratios) {
      for (const Quantity* q : QuantitiesOf(s)) check(*q);
    }
  }
  EXPECT_GE(c.linear_stages.size(), 2u);
  std::size_t stage_numbers = 0;
  for (const LinearStage& s : c.linear_stages) {
    for (const Quantity* q : QuantitiesOf(s)) check(*q);
    stage_numbers += 4 + s.max_force_by_speed.size() + s.max_torque_by_speed.size() + s.max_torque_by_stroke.size();
  }
  EXPECT_EQ(numbers - stage_numbers, 8 * c.motors.size() + 6 * [&] {
    std::size_t n = 0;
    for (const Gearbox& g : c.gearboxes) n += g.ratios.size();
    return n;
  }());
  // Both kinds are there: numbers read from a source and estimates.
  EXPECT_GT(verified, 0u);
  EXPECT_LT(verified, numbers);
}

TEST(Catalog, PaperMotorCarriesThePapersValues) {
  const Catalog c = LoadCatalogDir(kDir);
  const Motor* m = c.FindMotor("omron_r88m_1l2k030t");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->rated_power_W.value, 2000);
  EXPECT_EQ(m->rated_torque_Nm.value, 6.37);
  EXPECT_EQ(m->peak_torque_Nm.value, 19.1);
  EXPECT_EQ(m->torque_constant_Nm_per_A.value, 0.56);
  EXPECT_EQ(m->rated_speed_rpm.value, 3000);
  EXPECT_EQ(m->max_speed_rpm.value, 5000);
  for (const Quantity* q : {&m->rated_power_W, &m->rated_torque_Nm, &m->peak_torque_Nm, &m->torque_constant_Nm_per_A,
                            &m->rated_speed_rpm}) {
    EXPECT_TRUE(q->verified) << q->key;
  }
  EXPECT_FALSE(m->rotor_inertia_kgm2.verified);  // the paper gives no rotor inertia
  EXPECT_FALSE(m->max_speed_rpm.verified);       // inferred from Table 1's after-gear speeds; never stated
  EXPECT_EQ(m->peak_torque_Nm.unit, "N·m");
  EXPECT_EQ(m->rotor_inertia_kgm2.unit, "kg·m^2");
  EXPECT_EQ(m->peak_torque_Nm.key, "motors[omron_r88m_1l2k030t].peak_torque_Nm");
  // The family around it: 400 W to 3 kW.
  for (const char* id : {"omron_r88m_1m40030t", "omron_r88m_1m75030t", "omron_r88m_1l1k030t", "omron_r88m_1l1k530t",
                         "omron_r88m_1l3k030t"}) {
    EXPECT_NE(c.FindMotor(id), nullptr) << id;
  }
  // The paper's gears: PV90 3:1 on X, RX90 10:1 on Z, both read from the paper.
  const GearStage* pv = c.FindStage("parker_pv90", 3);
  const GearStage* rx = c.FindStage("parker_rx90", 10);
  ASSERT_NE(pv, nullptr);
  ASSERT_NE(rx, nullptr);
  EXPECT_TRUE(pv->ratio.verified);
  EXPECT_TRUE(rx->ratio.verified);
  EXPECT_EQ(c.FindStage("parker_pv90", 6), nullptr);
  EXPECT_TRUE(std::isinf(c.FindStage("direct", 1)->peak_output_torque_Nm.value));
}

TEST(Catalog, TheTestFixturesAreValid) {
  const Catalog c = ParseCatalog(kMotor, "m.yaml", kGear, "g.yaml");
  ASSERT_EQ(c.motors.size(), 1u);
  EXPECT_EQ(c.motors[0].rotor_inertia_kgm2.value, 2e-4);
  EXPECT_EQ(c.motors[0].rotor_inertia_kgm2.file, "m.yaml");
  EXPECT_TRUE(std::isinf(c.gearboxes[0].ratios[0].max_input_speed_rpm.value));
}

TEST(Catalog, MissingKeyNamesFileLineAndKey) {
  const std::string bad = Replace(kMotor, "    peak_torque_Nm:           {value: 9.5,  verified: true, source: \"s\"}\n", "");
  const std::string e = ErrorOf(bad, kGear);
  EXPECT_NE(e.find("bad_motors.yaml:2:"), std::string::npos) << e;  // the entry's line
  EXPECT_NE(e.find("motors[m1].peak_torque_Nm: missing key"), std::string::npos) << e;
}

TEST(Catalog, NegativeTorqueIsRejected) {
  const std::string bad = Replace(kMotor, "{value: 3.2,", "{value: -3.2,");
  const std::string e = ErrorOf(bad, kGear);
  EXPECT_NE(e.find("bad_motors.yaml:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("motors[m1].rated_torque_Nm.value: must be > 0 and finite, got -3.2"), std::string::npos) << e;
}

TEST(Catalog, EachKindOfBadEntryIsNamed) {
  struct Case {
    std::string motors, gears, expect;
  };
  const Case cases[] = {
      {Replace(kMotor, "{value: 9.5,", "{value: lots,"), kGear, "motors[m1].peak_torque_Nm.value: must be a number, got 'lots'"},
      {Replace(kMotor, "verified: true, source: \"s\"}\n    peak", "source: \"s\"}\n    peak"), kGear,
       "motors[m1].rated_torque_Nm.verified: missing key"},
      {Replace(kMotor, "{value: 3.2,  verified: true, source: \"s\"}", "{value: 3.2,  verified: true}"), kGear,
       "motors[m1].rated_torque_Nm.source: missing key"},
      {Replace(kMotor, "{value: 3.2,  verified: true,", "{value: 3.2,  verified: maybe,"), kGear,
       "motors[m1].rated_torque_Nm.verified: must be true or false"},
      {Replace(kMotor, "rated_torque_Nm:          {value: 3.2,  verified: true, source: \"s\"}", "rated_torque_Nm: 3.2"), kGear,
       "motors[m1].rated_torque_Nm: must be a map {value, source, verified}"},
      {Replace(kMotor, "    family: test\n", "    family: test\n    colour: red\n"), kGear, "motors[m1].colour: unknown key"},
      {Replace(kMotor, "id: m1", "id: M 1"), kGear, "motors[0].id: must match [a-z0-9_]+"},
      {Replace(kMotor, "{value: 9.5,", "{value: 2.0,"), kGear, "motors[m1].peak_torque_Nm: momentary maximum below the rated torque"},
      {Replace(kMotor, "{value: 5000,", "{value: 2000,"), kGear, "motors[m1].max_speed_rpm: maximum speed below the rated speed"},
      {std::string(kMotor) + std::string(kMotor).substr(std::string("motors:\n").size()), kGear, "motors[1].id: duplicate id 'm1'"},
      {kMotor, Replace(kGear, "{value: 0.97,", "{value: 1.2,"), "gearboxes[g1].ratios[0].efficiency.value: must be in (0, 1], got 1.2"},
      {kMotor, Replace(kGear, "{value: 3,  ", "{value: 0.5,"), "gearboxes[g1].ratios[0].ratio.value: must be >= 1 and finite"},
      {kMotor, Replace(kGear, "{value: 4e-4,", "{value: -4e-4,"), "gearboxes[g1].ratios[0].input_inertia_kgm2.value: must be >= 0"},
      {kMotor, Replace(kGear, "    ratios:\n", "    stages:\n"), "gearboxes[g1].stages: unknown key"},
      {kMotor, "gearboxes: []\n", "gearboxes: must be a non-empty list"},
      {"motors: [\n", kGear, "bad_motors.yaml:"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf(c.motors, c.gears);
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in:\n" << e;
    const bool gear_case = c.expect.rfind("gearboxes", 0) == 0;
    EXPECT_NE(e.find(gear_case ? "bad_gearboxes.yaml" : "bad_motors.yaml"), std::string::npos) << e;
  }
}

TEST(Catalog, AllProblemsAreListedTogether) {
  std::string bad = Replace(kMotor, "{value: 3.2,", "{value: -3.2,");
  bad = Replace(bad, "{value: 0.6,", "{value: zero,");
  const std::string e = ErrorOf(bad, Replace(kGear, "{value: 0.97,", "{value: 0,"));
  EXPECT_NE(e.find("3 catalog problems in all"), std::string::npos) << e;
  EXPECT_NE(e.find("rated_torque_Nm"), std::string::npos) << e;
  EXPECT_NE(e.find("torque_constant_Nm_per_A"), std::string::npos) << e;
  EXPECT_NE(e.find("efficiency"), std::string::npos) << e;
}

TEST(Catalog, MissingFileIsAnInputError) {
  try {
    LoadCatalog(kDir + "/no_such_motors.yaml", kDir + "/gearboxes.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_motors.yaml: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forcebot::sizing
