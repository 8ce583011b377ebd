// End-to-end fitting: a closed-loop replay of the shipped treadmill trial writes a rig log; `fit plant`
// must identify the simulated rig's velocity loops from that ordinary walking log (the profile's
// velocity_loop is what the simulated drives are tuned to: first-order lag tau_s after delay_s), and
// `fit admittance` must give gains that a closed-loop replay run by this test, with the stiffest and least
// damped user of the box, shows free of ringing and safe stops (judged here from the log, not by the
// program's own verification flags), with a profile the controller loads unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/profile_io.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

int RunCli(const std::string& args) {
  const std::string cmd = std::string(FORCEBOT_CLI) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Temp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_fit_e2e_" + name);
  fs::remove_all(p);
  return p.string();
}

// A rig log's columns by name.
std::map<std::string, std::vector<double>> ReadLog(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string c;
    for (std::size_t k = 0; k < names.size() && std::getline(ss, c, ','); ++k) cols[names[k]].push_back(std::stod(c));
  }
  return cols;
}

// The swing force's part above `f_hz`, RMS over every swing of both feet and both axes, measured in the
// test: per swing, the Hann-windowed force's discrete Fourier transform, the power of its bins at or above
// f_hz (Parseval, corrected for the window's mean square 3/8). The gait's own swing force is below ~3 Hz at
// the slowed 0.4 m/s; a loop that rings does so at the closed loop's resonance, 5 Hz and up.
double SwingForceRmsAbove(const std::map<std::string, std::vector<double>>& log, double f_hz, double dt_s) {
  double power = 0;
  std::size_t samples = 0;
  for (const char* foot : {"r", "l"}) {
    const std::vector<double>& phase = log.at(std::string(foot) + "_phase");
    for (const char* axis : {"_fx_N", "_fz_N"}) {
      const std::vector<double>& force = log.at(std::string(foot) + axis);
      for (std::size_t i = 0; i < phase.size();) {
        if (phase[i] != 0) { ++i; continue; }
        std::size_t e = i;
        while (e < phase.size() && phase[e] == 0) ++e;
        const std::size_t n = e - i;
        if (n >= 200) {  // whole swings only (0.2 s and more)
          std::vector<double> x(n);
          double mean = 0;
          for (std::size_t k = 0; k < n; ++k) mean += force[i + k] / static_cast<double>(n);
          for (std::size_t k = 0; k < n; ++k)
            x[k] = (force[i + k] - mean) * (0.5 - 0.5 * std::cos(2 * M_PI * static_cast<double>(k) / static_cast<double>(n - 1)));
          const std::size_t first_bin = static_cast<std::size_t>(std::ceil(f_hz * static_cast<double>(n) * dt_s));
          for (std::size_t b = first_bin; b <= n / 2; ++b) {
            double re = 0, im = 0;
            for (std::size_t k = 0; k < n; ++k) {
              const double w = 2 * M_PI * static_cast<double>(b * k % n) / static_cast<double>(n);
              re += x[k] * std::cos(w);
              im -= x[k] * std::sin(w);
            }
            // One-sided: bins 1..n/2-1 count twice. Sum |X|^2 / n^2 = mean square of that band.
            power += (b == n / 2 ? 1.0 : 2.0) * (re * re + im * im) / static_cast<double>(n) / (3.0 / 8.0);
          }
          samples += n;
        }
        i = e;
      }
    }
  }
  return samples ? std::sqrt(power / static_cast<double>(samples)) : 0.0;
}

TEST(FitEndToEnd, PlantIdentifiedFromAWalkingReplayLog) {
  const std::string replay = Temp("replay"), out = Temp("plant");
  ASSERT_EQ(RunCli("replay --time-scale 2.8 --out " + replay), 0);
  ASSERT_EQ(RunCli("fit plant --log " + replay + "/log.csv --out " + out), 0);
  const auto profile = forcebot::profile::LoadProfileOrThrow(kRoot + "/data/rig/forcebot.yaml");
  const nlohmann::json fit = nlohmann::json::parse(std::ifstream(out + "/fit.json"));
  for (const char* axis : {"r_x", "r_z", "l_x", "l_z"}) {
    const auto& a = fit["plant"][axis];
    const auto& loop = axis[2] == 'x' ? profile.x.velocity_loop : profile.z.velocity_loop;
    ASSERT_TRUE(a["identifiable"].get<bool>()) << axis << ": " << a["message"];
    EXPECT_NEAR(a["gain"].get<double>(), loop.gain, 0.03 * loop.gain) << axis;
    EXPECT_NEAR(a["tau_s"].get<double>(), loop.tau_s, 0.10 * loop.tau_s) << axis;
    EXPECT_NEAR(a["delay_s"].get<double>(), loop.delay_s, profile.control.period_s) << axis;
    for (const char* k : {"tau_s_std", "delay_s_std", "nrmse"}) EXPECT_TRUE(a.contains(k)) << k;
  }
  // The updated profile loads unchanged, with the fit's provenance.
  const auto loaded = forcebot::profile::LoadProfile(out + "/profile.yaml");
  ASSERT_TRUE(loaded.ok()) << forcebot::profile::FormatProblems(loaded.problems, loaded.path);
  EXPECT_NE(loaded.profile.x.velocity_loop.provenance.find("log.csv"), std::string::npos);
}

TEST(FitEndToEnd, AdmittanceFitVerifiedInClosedLoop) {
  const std::string out = Temp("admittance");
  const int rc = RunCli("fit admittance --profile " + kRoot + "/data/rig/forcebot.yaml --out " + out);
  EXPECT_EQ(rc, 0);
  const nlohmann::json fit = nlohmann::json::parse(std::ifstream(out + "/fit.json"));
  for (const char* axis : {"x", "z"}) {
    const auto& a = fit["admittance"][axis];
    for (const char* k : {"mass_kg", "damping_Ns_per_m", "swing_force_rms_N", "stability_margin",
                          "paper_swing_force_rms_N", "paper_stability_margin"})
      EXPECT_TRUE(a.contains(k)) << axis << "." << k;
    EXPECT_GE(a["stability_margin"].get<double>(), a["paper_stability_margin"].get<double>()) << axis;
  }
  ASSERT_TRUE(fit.contains("closed_loop_check"));
  const auto loaded = forcebot::profile::LoadProfile(out + "/profile.yaml");
  ASSERT_TRUE(loaded.ok()) << forcebot::profile::FormatProblems(loaded.problems, loaded.path);

  // The verdict recomputed here, not read from the program's flags: replays of our own, with the written
  // profile and the stiffest, least damped user of its box, fitted gains against the paper's controller
  // (replay --controller paper: 8 kg / 4 N·s/m, forward Euler),
  // judged from the logs by the spectral measure above.
  const auto replay = [&](const forcebot::profile::RigProfile& base, bool paper, const std::string& name) {
    forcebot::profile::RigProfile p = base;
    p.user.leg_stiffness_N_per_m = p.user.leg_stiffness_max_N_per_m;
    p.user.leg_damping_Ns_per_m = p.user.leg_damping_min_Ns_per_m;
    const std::string dir = Temp("verify_" + name), profile_path = Temp("verify_" + name + ".yaml");
    forcebot::profile::WriteProfile(p, profile_path);
    const int replay_rc = RunCli("replay --profile " + profile_path + (paper ? " --controller paper" : "") +
                                 " --bed stretch --time-scale 2.8 --no-report --out " + dir);  // the fit's bed
    EXPECT_TRUE(replay_rc == 0 || replay_rc == 3) << name << ": replay exit " << replay_rc;
    return ReadLog(dir + "/log.csv");
  };
  const auto fitted_log = replay(loaded.profile, false, "fitted");
  const auto paper_log = replay(loaded.profile, true, "paper");
  const double dt_s = loaded.profile.control.period_s;
  double fitted_faults = 0, paper_faults = 0;
  for (double f : fitted_log.at("fault")) fitted_faults += f != 0;
  for (double f : paper_log.at("fault")) paper_faults += f != 0;
  const double fitted_hf = SwingForceRmsAbove(fitted_log, 5.0, dt_s);
  const double paper_hf = SwingForceRmsAbove(paper_log, 5.0, dt_s);
  RecordProperty("fitted_swing_force_above_5Hz_rms_N", std::to_string(fitted_hf));
  RecordProperty("paper_swing_force_above_5Hz_rms_N", std::to_string(paper_hf));
  // Fitted: no safe stop, and the swing force's part above 5 Hz stays at the level the sensor noise and the
  // gait's own transients give (the sensor model's noise is 0.5 N; 5 N leaves room for the swing onsets).
  EXPECT_EQ(fitted_faults, 0) << "the fitted gains made the stiff user's replay stop";
  EXPECT_LT(fitted_hf, 5.0);
  // The paper's gains ring with this user (a safe stop, or a fast part well above the fitted one): the
  // measure can tell the two apart, so the pass above means something.
  EXPECT_TRUE(paper_faults > 0 || paper_hf > 3.0 * fitted_hf) << "paper " << paper_hf << " N, fitted " << fitted_hf;
}

TEST(FitEndToEnd, BadInputIsAClearError) {
  const std::string out = Temp("bad");
  fs::create_directories(out);
  std::ofstream(out + "/log.csv") << "t_s,r_vx_mps\n0,0\n0.001,0\n";
  EXPECT_EQ(RunCli("fit plant --log " + out + "/log.csv --out " + out), 2);
  EXPECT_EQ(RunCli("fit plant --log /nonexistent.csv --out " + out), 2);
  EXPECT_EQ(RunCli("fit admittance --profile /nonexistent.yaml --out " + out), 2);
}

}  // namespace
