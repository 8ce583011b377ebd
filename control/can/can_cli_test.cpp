// End-to-end tests of the CAN commands of the forcebot program (tools/cli/cmd_can.cpp, rig_can.cpp), run as a
// separate process: `can plan` on the shipped profile (JSON contract, loads recomputed by hand from the frame
// list) and on an over-budget one (exit 3 with the suggestion); `can decode` of a capture written by the
// simulated rig (sim_rig.hpp's candump writer) round-trips the wrench within quantisation, tared and untared;
// a malformed capture exits 2 naming its line; `rig --backend can` exits non-zero with the AF_CAN reason here
// and refuses an over-budget layout before touching a bus.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <linux/can.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "control/can/bus_layout.hpp"
#include "control/can/rig_io.hpp"
#include "control/can/sim_can_devices.hpp"

namespace forcebot::can {
namespace {

namespace fs = std::filesystem;
const std::string kCli = FORCEBOT_CLI;
const std::string kProfile = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";

struct Result {
  int code = -1;
  std::string out;
};

Result RunCli(const std::string& args) {
  Result r;
  const std::string cmd = "'" + kCli + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("forcebot_can_cli_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped profile with its right sensor polled every cycle: 85.3 % on the right bus.
std::string OverBudgetProfile() {
  std::string s = ReadFile(kProfile);
  const std::string from = "name: right_ft, base_id: 0x11, foot: right, poll_every_cycles: 2";
  const size_t at = s.find(from);
  if (at == std::string::npos) return "";
  s.replace(at, from.size(), "name: right_ft, base_id: 0x11, foot: right, poll_every_cycles: 1");
  const fs::path p = TempDir("over") / "over_budget.yaml";
  std::ofstream(p) << s;
  return p.string();
}

// Worst-case bits of an 11-bit classic frame with n data bytes (stuff bits counted
// over the 34 stuffable header bits and the data, one per 4 bits worst case): 8n + 47 + floor((34 + 8n - 1) / 4).
int HandBits(int n) { return 8 * n + 47 + (34 + 8 * n - 1) / 4; }

TEST(CanCli, PlanOfTheShippedProfileFitsAndKeepsTheJsonContract) {
  const Result r = RunCli("can plan --profile '" + kProfile + "' --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("buses"));
  ASSERT_EQ(j["buses"].size(), 2u);
  for (const auto& b : j["buses"]) {
    for (const char* k : {"name", "bitrate_bps", "cycle_s", "frames", "worst_bits_per_cycle", "load"}) {
      EXPECT_TRUE(b.contains(k)) << k;
    }
    double bits = 0;
    for (const auto& f : b["frames"]) {
      for (const char* k : {"name", "id", "dlc", "per_cycle"}) EXPECT_TRUE(f.contains(k)) << k;
      bits += HandBits(f["dlc"].get<int>()) * f["per_cycle"].get<double>();
    }
    EXPECT_NEAR(b["worst_bits_per_cycle"].get<double>(), bits, 1e-9);
    EXPECT_NEAR(b["load"].get<double>(), bits / (b["bitrate_bps"].get<double>() * b["cycle_s"].get<double>()), 1e-12);
    EXPECT_LE(b["load"].get<double>(), 0.8) << b["name"];
  }
  EXPECT_EQ(j["ok"], true);
  const Result text = RunCli("can plan --profile '" + kProfile + "'");
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("70.0 % load"), std::string::npos) << text.out;
}

TEST(CanCli, PlanOverBudgetExitsThreeWithTheSuggestion) {
  const std::string p = OverBudgetProfile();
  ASSERT_FALSE(p.empty());
  const Result r = RunCli("can plan --profile '" + p + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("OVER BUDGET: bus right (can0): worst-case load 85.3 %"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("poll ATI right_ft every 2 cycles"), std::string::npos) << r.out;
  const Result js = RunCli("can plan --profile '" + p + "' --json");
  EXPECT_EQ(js.code, 3);
  const nlohmann::json j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["ok"], false);
  EXPECT_GT(j["buses"][0]["load"].get<double>(), 0.8);
  EXPECT_FALSE(j["suggestions"].empty());
}

TEST(CanCli, PlanOfAProfileWithoutBusSectionIsABadInput) {
  std::string s = ReadFile(kProfile);
  s = s.substr(0, s.find("\nbus:\n") + 1);
  const fs::path p = TempDir("nobus") / "no_bus.yaml";
  std::ofstream(p) << s;
  const Result r = RunCli("can plan --profile '" + p.string() + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no `bus:` section"), std::string::npos) << r.out;
}

// A capture of the whole simulated rig: start-up, 0.3 s unloaded, then a wrench per foot for 0.5 s.
struct Capture {
  std::string path;
  ati::Wrench w[2];
  double t_load_s = 0;            // bus time the wrenches were applied
  ati::Wrench tare[2];            // what the rig's own tare removed (the gauges' zero offset as a wrench)
  ati::Calibration cal[2];
};

Capture MakeCapture(const fs::path& dir) {
  Capture c;
  const BusLayout layout = LoadBusLayout(kProfile);
  SimCanDevices sim(layout);
  sim.EnableTrace(true);
  RigIoOptions o;
  RigIo rig(layout, sim.Buses(), o);
  rig.BeginStartup(0.0);
  double t = 0;
  auto step = [&] {
    t += 0.001;
    sim.SetTime(t);
    rig.Process(t);
  };
  while (rig.Phase() != RigIoPhase::kRunning && rig.Phase() != RigIoPhase::kFailed && t < 3.0) step();
  const double t_run = t;
  while (t < t_run + 0.3) step();
  c.w[0] = ati::Wrench{25.0, -14.0, -430.5, 3.25, -1.75, 0.6};
  c.w[1] = ati::Wrench{-8.0, 11.5, -389.25, -2.5, 4.0, -0.3};
  sim.Ati(Foot::kRight).SetWrench(c.w[0]);
  sim.Ati(Foot::kLeft).SetWrench(c.w[1]);
  c.t_load_s = t;
  while (t < c.t_load_s + 0.5) step();
  for (int f = 0; f < 2; ++f) {
    rig.TareWrench(Foot(f), &c.tare[f]);
    c.cal[f] = sim.Ati(Foot(f)).Config().cal;
  }
  c.path = (dir / "capture.log").string();
  std::ofstream(c.path) << sim.CandumpCapture();
  return c;
}

double QuantBound(const ati::Calibration& c, int i) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += std::fabs(double(c.matrix[i][j]));
  const double u = i < 3 ? ati::ForceUnitToN(c.force_unit) : ati::TorqueUnitToNm(c.torque_unit);
  return 0.5 * u / (i < 3 ? c.counts_per_force : c.counts_per_torque) * s;
}

struct ForceCsv {
  std::string header;
  std::vector<double> t;
  std::vector<std::string> foot;
  std::vector<std::array<double, 6>> w;
  std::vector<std::string> status;
};

ForceCsv ReadForces(const std::string& path) {
  ForceCsv r;
  std::ifstream in(path);
  std::getline(in, r.header);
  for (std::string line; std::getline(in, line);) {
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    r.t.push_back(std::stod(cell));
    std::getline(ss, cell, ',');
    r.foot.push_back(cell);
    std::array<double, 6> w{};
    for (double& x : w) {
      std::getline(ss, cell, ',');
      x = std::stod(cell);
    }
    r.w.push_back(w);
    std::getline(ss, cell, ',');
    r.status.push_back(cell);
  }
  return r;
}

// CSV rounding: forces 4 decimals, torques 5.
double CsvRound(int i) { return i < 3 ? 0.5e-4 : 0.5e-5; }

TEST(CanCli, DecodeRoundTripsTheWrenchTaredAndUntared) {
  const fs::path dir = TempDir("decode");
  const Capture c = MakeCapture(dir);
  // Tared over the first 0.2 s of readings (all before the load): the decoded wrench is the applied one.
  const Result r = RunCli("can decode --log '" + c.path + "' --profile '" + kProfile + "' --tare-seconds 0.2 --out '" +
                       (dir / "tared").string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const ForceCsv f = ReadForces((dir / "tared" / "forces.csv").string());
  EXPECT_EQ(f.header, "t_s,foot,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,status");
  int loaded[2] = {0, 0}, unloaded = 0;
  for (size_t k = 0; k < f.t.size(); ++k) {
    const int foot = f.foot[k] == "right" ? 0 : f.foot[k] == "left" ? 1 : -1;
    ASSERT_GE(foot, 0) << f.foot[k];
    EXPECT_EQ(f.status[k], "0x0000");
    if (f.t[k] > c.t_load_s + 0.002) {  // answers to polls sent after the load was applied
      ++loaded[foot];
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(f.w[k][size_t(i)], c.w[foot][i], QuantBound(c.cal[foot], i) + CsvRound(i)) << "row " << k << " axis " << i;
      }
    } else if (f.t[k] < c.t_load_s) {
      ++unloaded;
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(f.w[k][size_t(i)], 0.0, QuantBound(c.cal[foot], i) + CsvRound(i));
    }
  }
  EXPECT_GE(loaded[0], 240);  // 0.5 s at 500 Hz
  EXPECT_GE(loaded[1], 240);
  EXPECT_GT(unloaded, 200);
  // Untared: the applied wrench plus the gauges' zero offset, which is what the rig's own tare removed.
  const Result u = RunCli("can decode --log '" + c.path + "' --profile '" + kProfile + "' --out '" +
                       (dir / "untared").string() + "'");
  ASSERT_EQ(u.code, 0) << u.out;
  const ForceCsv fu = ReadForces((dir / "untared" / "forces.csv").string());
  ASSERT_EQ(fu.t.size(), f.t.size());
  for (size_t k = 0; k < fu.t.size(); ++k) {
    if (fu.t[k] <= c.t_load_s + 0.002) continue;
    const int foot = fu.foot[k] == "right" ? 0 : 1;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(fu.w[k][size_t(i)] - c.tare[foot][i], c.w[foot][i], 2 * QuantBound(c.cal[foot], i) + CsvRound(i));
    }
  }
  // The drive rows: every drive, operation enabled while running.
  const std::string drives = ReadFile((dir / "tared" / "drives.csv").string());
  EXPECT_EQ(drives.substr(0, drives.find('\n')),
            "t_s,drive,foot,axis,statusword,state,position_m,velocity_mps,digital_inputs,event");
  for (const char* d : {",right_x,", ",right_z,", ",left_x,", ",left_z,"}) EXPECT_NE(drives.find(d), std::string::npos) << d;
  EXPECT_NE(drives.find("operation_enabled"), std::string::npos);
  // One bus only: the left sensor's rows are gone.
  const Result one = RunCli("can decode --log '" + c.path + "' --profile '" + kProfile + "' --bus right --out '" +
                         (dir / "right").string() + "'");
  ASSERT_EQ(one.code, 0) << one.out;
  const ForceCsv fr = ReadForces((dir / "right" / "forces.csv").string());
  EXPECT_EQ(fr.t.size(), size_t(std::count(f.foot.begin(), f.foot.end(), "right")));
}

TEST(CanCli, DecodeOfAMalformedCaptureExitsTwoNamingTheLine) {
  const fs::path dir = TempDir("bad");
  const std::string path = (dir / "bad.log").string();
  std::ofstream(path) << "(1.000000) can0 080#\n(1.000100) can0 181#0700000000\n(1.000200) can0 18Z#00\n";
  const Result r = RunCli("can decode --log '" + path + "' --profile '" + kProfile + "' --out '" + (dir / "o").string() + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(path + ":3:"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "o" / "forces.csv"));
}

TEST(CanCli, DecodeRefusesABadAtiBase) {
  const fs::path dir = TempDir("atibase");
  const std::string path = (dir / "c.log").string();
  std::ofstream(path) << "(1.000000) can0 080#\n";
  for (const char* bad : {"right=0x80", "middle=0x11", "right=abc", "right=0x11,right=0x12"}) {
    const Result r = RunCli("can decode --log '" + path + "' --profile '" + kProfile + "' --ati-base " + bad +
                         " --out '" + (dir / "o").string() + "'");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--ati-base"), std::string::npos) << r.out;
  }
}

TEST(CanCli, RigOnCanFailsCleanlyWithoutAfCan) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  const int err = errno;
  if (fd >= 0) close(fd);
  for (const char* extra : {"", " --dry-run"}) {
    const Result r = RunCli("rig --backend can --profile '" + kProfile + "' --duration 1" + extra + " --out '" +
                         TempDir("rig").string() + "'");
    EXPECT_NE(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("cannot open bus right (can0)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("the drives were not touched"), std::string::npos) << r.out;
    if (fd < 0 && err == EAFNOSUPPORT) {
      EXPECT_EQ(r.code, 2);
      EXPECT_NE(r.out.find("EAFNOSUPPORT"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("AF_CAN"), std::string::npos) << r.out;
    }
  }
}

TEST(CanCli, RigOnCanRefusesAnOverBudgetLayoutBeforeOpeningABus) {
  const std::string p = OverBudgetProfile();
  const Result r = RunCli("rig --backend can --profile '" + p + "' --duration 1 --out '" + TempDir("rig2").string() + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("over its load budget"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("poll ATI right_ft every 2 cycles"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("cannot open bus"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace forcebot::can
