// Tests of the fitting entry points and their outputs (fit_io.hpp): fit.json keys and merging, the updated
// profile (values, provenance, loads unchanged), the base profile from the log's sidecar, and bad input.
#include "design/fit/fit_io.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "design/fit/synthetic_log.hpp"

namespace forcebot::fit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kProfile = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";

std::string FreshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("fit_io_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

json ReadJson(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

// A replay-like folder: log.csv and log.json with the profile as YAML text.
std::string WriteLogWithSidecar(const std::string& dir, const testing::SyntheticLogOptions& o) {
  const std::string log = dir + "/log.csv";
  runtime::WriteRigLogCsv(testing::MakeSyntheticLog(o), log);
  const json side = {{"format", "forcebot rig log 1"},
                     {"profile", profile::ToYaml(profile::LoadProfileOrThrow(kProfile))}};
  std::ofstream(dir + "/log.json") << side.dump(2);
  return log;
}

std::string NoteOf(const profile::RigProfile& p, const std::string& key) {
  for (const auto& s : p.sources)
    if (s.key == key) return s.source;
  return "";
}

TEST(FitIo, PlantFitWritesFitJsonAndAProfileThatLoadsUnchanged) {
  const std::string in = FreshDir("plant_in"), out = FreshDir("plant_out");
  testing::SyntheticLogOptions o;
  o.plant[0] = o.plant[2] = {0.98, 0.008, 0.0042};  // x on both feet
  o.plant[1] = {1.0, 0.012, 0.0031};                // r_z
  o.excite[3] = false;                              // l_z does not move
  const std::string log = WriteLogWithSidecar(in, o);
  const PlantFitReport r = FitPlantFromLog(log, {}, out);
  ASSERT_EQ(r.axes.size(), 4u);
  EXPECT_TRUE(r.output.profile_written) << r.output.profile_note;
  EXPECT_NE(r.output.profile_note.find("log.json"), std::string::npos) << r.output.profile_note;

  const json j = ReadJson(out + "/fit.json");
  EXPECT_EQ(j["format"], "forcebot fit 1");
  for (const char* axis : {"r_x", "r_z", "l_x", "l_z"})
    for (const char* key : {"gain", "tau_s", "delay_s", "tau_s_std", "delay_s_std", "nrmse", "identifiable", "message"})
      EXPECT_TRUE(j["plant"][axis].contains(key)) << axis << "." << key;
  EXPECT_TRUE(j["plant"]["r_x"]["identifiable"].get<bool>());
  EXPECT_FALSE(j["plant"]["l_z"]["identifiable"].get<bool>());
  EXPECT_NE(j["plant"]["l_z"]["message"].get<std::string>().find("does not excite"), std::string::npos);
  EXPECT_EQ(j["plant_source"]["log"], log);

  const profile::LoadResult back = profile::LoadProfile(out + "/profile.yaml");
  ASSERT_TRUE(back.ok()) << profile::FormatProblems(back.problems, "profile.yaml");
  const profile::RigProfile& p = back.profile;
  EXPECT_NEAR(p.x.velocity_loop.gain, 0.98, 0.03 * 0.98);
  EXPECT_NEAR(p.x.velocity_loop.tau_s, 0.008, 0.1 * 0.008);
  EXPECT_NEAR(p.x.velocity_loop.delay_s, 0.0042, 0.001);
  EXPECT_NEAR(p.z.velocity_loop.tau_s, 0.012, 0.1 * 0.012);  // from r_z alone (l_z not identifiable)
  // Provenance: the log, the date, the quality, in the provenance string and the notes beside the values.
  const std::string date = TodayUtc();
  for (const std::string& prov : {p.x.velocity_loop.provenance, p.z.velocity_loop.provenance}) {
    EXPECT_NE(prov.find("fit plant"), std::string::npos) << prov;
    EXPECT_NE(prov.find(log), std::string::npos) << prov;
    EXPECT_NE(prov.find(date), std::string::npos) << prov;
    EXPECT_NE(prov.find("nrmse"), std::string::npos) << prov;
  }
  EXPECT_NE(p.x.velocity_loop.provenance.find("r_x"), std::string::npos);
  EXPECT_NE(p.x.velocity_loop.provenance.find("l_x"), std::string::npos);
  EXPECT_EQ(p.z.velocity_loop.provenance.find("l_z"), std::string::npos);
  EXPECT_NE(NoteOf(p, "axes.x.velocity_loop.tau_s").find("fit plant"), std::string::npos);
  // Everything else is the base profile's.
  profile::RigProfile base = profile::LoadProfileOrThrow(kProfile);
  for (const std::string& d : profile::ProfileDifferences(base, p))
    EXPECT_TRUE(d.find("velocity_loop") != std::string::npos) << d;
}

TEST(FitIo, CommandsMergeIntoOneFitJson) {
  const std::string in = FreshDir("merge_in"), out = FreshDir("merge_out");
  testing::SyntheticLogOptions o;
  o.duration_s = 12;
  o.stand_from_s = 6.0;
  o.stand_to_s = 11.5;
  o.user_mass_kg = 77;
  const std::string log = WriteLogWithSidecar(in, o);
  FitPlantFromLog(log, ParseAxes("r_x"), out);
  const UserMassReport um = FitUserMassToDir(log, out, {}, out + "/profile.yaml");
  EXPECT_NEAR(um.fit.mass_kg, 77.0, 0.77);
  const json j = ReadJson(out + "/fit.json");
  EXPECT_TRUE(j.contains("plant"));
  EXPECT_TRUE(j["plant"].contains("r_x"));
  EXPECT_FALSE(j["plant"].contains("l_x"));
  EXPECT_NEAR(j["user_mass_kg"].get<double>(), 77.0, 0.77);
  EXPECT_TRUE(j["user_mass"].contains("mass_ci95_kg"));
  // The user-mass profile started from the plant fit's: both fits are in it.
  const profile::RigProfile p = profile::LoadProfileOrThrow(out + "/profile.yaml");
  EXPECT_NEAR(p.walking.user_mass_kg, 77.0, 0.77);
  EXPECT_NE(p.x.velocity_loop.provenance.find("fit plant"), std::string::npos);
  EXPECT_NE(NoteOf(p, "walking.user_mass_kg").find("fit user-mass"), std::string::npos);
}

TEST(FitIo, AdmittanceFitWritesItsKeysGridAndProfile) {
  const std::string out = FreshDir("adm_out");
  const profile::RigProfile base = profile::LoadProfileOrThrow(kProfile);
  AdmittanceFitOptions o;
  o.mass_points = o.damping_points = 11;
  const AdmittanceFitReport r = FitAdmittance(base, o, out, kProfile);
  const json j = ReadJson(out + "/fit.json");
  for (const char* axis : {"x", "z"}) {
    const json& a = j["admittance"][axis];
    for (const char* key : {"mass_kg", "damping_Ns_per_m", "swing_force_rms_N", "stability_margin",
                            "paper_swing_force_rms_N", "paper_stability_margin", "min_damping_ratio",
                            "gain_margin_dB", "explanation", "transition", "grid", "required", "toe_off"})
      EXPECT_TRUE(a.contains(key)) << axis << "." << key;
    EXPECT_EQ(a["grid"]["mass_kg"].size(), 11u);
    EXPECT_EQ(a["grid"]["swing_force_rms_N"].size(), 121u);
    EXPECT_EQ(a["grid"]["stability_margin"].size(), 121u);
    EXPECT_EQ(a["grid"]["feasible"].size(), 121u);
  }
  EXPECT_DOUBLE_EQ(j["admittance"]["x"]["mass_kg"].get<double>(), r.fit.x.fitted.mass_kg);
  EXPECT_DOUBLE_EQ(j["admittance"]["x"]["paper_swing_force_rms_N"].get<double>(),
                   r.fit.x.paper_effort.swing_force_rms_N);
  const profile::LoadResult back = profile::LoadProfile(out + "/profile.yaml");
  ASSERT_TRUE(back.ok()) << profile::FormatProblems(back.problems, "profile.yaml");
  EXPECT_DOUBLE_EQ(back.profile.x.admittance.mass_kg, r.fit.x.fitted.mass_kg);
  EXPECT_DOUBLE_EQ(back.profile.z.admittance.damping_Ns_per_m, r.fit.z.fitted.damping_Ns_per_m);
  EXPECT_DOUBLE_EQ(back.profile.x.admittance.transition_window_s, r.fit.x.fitted.transition_window_s);
  for (const std::string& prov : {back.profile.x.admittance.provenance, back.profile.z.admittance.provenance}) {
    EXPECT_NE(prov.find("fit admittance"), std::string::npos) << prov;
    EXPECT_NE(prov.find(TodayUtc()), std::string::npos) << prov;
    EXPECT_NE(prov.find("swing force rms"), std::string::npos) << prov;
  }
  EXPECT_NE(NoteOf(back.profile, "axes.x.admittance.mass_kg").find("fit admittance"), std::string::npos);
}

TEST(FitIo, WithoutABaseProfileFitJsonSaysWhyThereIsNoProfile) {
  const std::string in = FreshDir("noprof_in"), out = FreshDir("noprof_out");
  testing::SyntheticLogOptions o;
  o.duration_s = 4;
  runtime::WriteRigLogCsv(testing::MakeSyntheticLog(o), in + "/run.csv");
  const PlantFitReport r = FitPlantFromLog(in + "/run.csv", ParseAxes("r_x"), out);
  EXPECT_FALSE(r.output.profile_written);
  EXPECT_FALSE(fs::exists(out + "/profile.yaml"));
  const json j = ReadJson(out + "/fit.json");
  EXPECT_NE(j["plant_source"]["profile"].get<std::string>().find("not written"), std::string::npos);
  EXPECT_TRUE(j["plant"]["r_x"]["identifiable"].get<bool>());
}

// Expect InputError whose message contains every needle.
template <typename F>
void ExpectInputError(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    for (const std::string& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string c;
  for (char ch : line + ",") {
    if (ch == ',') {
      cells.push_back(c);
      c.clear();
    } else {
      c += ch;
    }
  }
  return cells;
}

std::string JoinCsv(const std::vector<std::string>& cells) {
  std::string joined;
  for (std::size_t k = 0; k < cells.size(); ++k) joined += (k ? "," : "") + cells[k];
  return joined;
}

TEST(FitIo, BadInputIsAClearError) {
  const std::string in = FreshDir("bad_in"), out = FreshDir("bad_out");
  testing::SyntheticLogOptions o;
  o.duration_s = 2;
  const auto rows = testing::MakeSyntheticLog(o);
  const std::string good = in + "/good.csv";
  runtime::WriteRigLogCsv(rows, good);
  std::vector<std::string> lines;
  {
    std::ifstream f(good);
    for (std::string l; std::getline(f, l);) lines.push_back(l);
  }
  auto write = [&](const std::string& name, const std::vector<std::string>& ls) {
    std::ofstream f(in + "/" + name);
    for (const auto& l : ls) f << l << "\n";
    return in + "/" + name;
  };
  // Missing column: drop r_vx_cmd_mps from the header and every row.
  {
    std::vector<std::string> ls;
    for (const std::string& l : lines) {
      std::vector<std::string> cells = SplitCsv(l);
      cells.erase(cells.begin() + 8);  // column 8 = r_vx_cmd_mps
      ls.push_back(JoinCsv(cells));
    }
    const std::string path = write("missing.csv", ls);
    ExpectInputError([&] { FitPlantFromLog(path, ParseAxes("r_x"), out); }, {path, "r_vx_cmd_mps"});
    // Another axis's fit does not need that column.
    EXPECT_NO_THROW(FitPlantFromLog(path, ParseAxes("l_x"), out));
  }
  // Non-uniform time: one row's time jumps.
  {
    std::vector<std::string> ls = lines;
    const std::size_t comma = ls[500].find(',');
    ls[500] = "0.4993" + ls[500].substr(comma);  // row of t = 0.499 s: steps 1.3 ms then 0.7 ms
    const std::string path = write("jitter.csv", ls);
    ExpectInputError([&] { FitPlantFromLog(path, ParseAxes("r_x"), out); }, {path, "non-uniform time"});
  }
  // A NaN run in a required column.
  {
    std::vector<std::string> ls = lines;
    for (std::size_t i = 300; i < 320; ++i) {
      std::vector<std::string> cells = SplitCsv(ls[i]);
      cells[6] = "nan";  // r_vx_mps
      ls[i] = JoinCsv(cells);
    }
    const std::string path = write("nanrun.csv", ls);
    ExpectInputError([&] { FitPlantFromLog(path, ParseAxes("r_x"), out); }, {path, "r_vx_mps", "NaN"});
  }
  // A profile out of bounds.
  {
    profile::RigProfile p = profile::LoadProfileOrThrow(kProfile);
    p.user.leg_damping_min_Ns_per_m = 500;  // above the max
    ExpectInputError([&] { FitAdmittance(p, AdmittanceFitOptions{}, out); }, {"user.leg_damping"});
    ExpectInputError([&] { FitPlantFromLog(good, ParseAxes("r_x"), out, {}, in + "/no_such_profile.yaml"); },
                     {"no_such_profile.yaml"});
  }
  // A bad sidecar profile.
  {
    const std::string dir = FreshDir("bad_side");
    runtime::WriteRigLogCsv(rows, dir + "/log.csv");
    std::ofstream(dir + "/log.json") << json({{"profile", "control: {period_s: -1}\n"}}).dump();
    ExpectInputError([&] { FitPlantFromLog(dir + "/log.csv", ParseAxes("r_x"), out); }, {"log.json"});
  }
  // An output folder that cannot be made.
  ExpectInputError([&] { FitPlantFromLog(good, ParseAxes("r_x"), good + "/sub"); }, {"--out"});
  // A log with no quiet stretch for the user mass.
  ExpectInputError([&] { FitUserMassToDir(good, out); }, {good, "quiet-standing"});
}

}  // namespace
}  // namespace forcebot::fit
