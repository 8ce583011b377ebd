// Tests of the crash-safe rig log: streaming in blocks gives the same file as the one-shot writer, a SIGKILL loses
// at most 100 ms of cycles, a torn last line is dropped (and said), the run budget is checked before allocating.
#include "control/runtime/rig_log.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "control/common/input_error.hpp"

namespace forcebot::runtime {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("forcebot_rig_log_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RigLogRow Row(std::size_t i) {
  RigLogRow r;
  r.t_s = 0.001 * static_cast<double>(i);
  r.r.phase = static_cast<int>(i % 2);
  r.r.fx_N = 0.5 * static_cast<double>(i);
  r.l.vz_cmd_mps = -0.001 * static_cast<double>(i);
  r.fault = i % 7 == 0 ? 2 : 0;
  r.stop = i % 5 == 0 ? 4 : 0;
  return r;
}

TEST(RigLogStream, StreamedFileEqualsTheOneShotWriter) {
  const std::string streamed = TempPath("streamed.csv"), whole = TempPath("whole.csv");
  RigLog log(3000);
  log.StreamTo(streamed);
  for (std::size_t i = 0; i < 2500; ++i) {
    log.Append(Row(i));
    if (i % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  log.FinishStream();
  WriteRigLogCsv(log.rows(), whole);
  EXPECT_EQ(Slurp(streamed), Slurp(whole));
  EXPECT_EQ(ReadRigLogCsv(streamed).rows, 2500u);
  std::filesystem::remove(streamed);
  std::filesystem::remove(whole);
}

TEST(RigLogStream, RowsReachTheFileWithinTheStreamPeriod) {
  const std::string path = TempPath("period.csv");
  RigLog log(1000);
  log.StreamTo(path);
  for (std::size_t i = 0; i < 300; ++i) log.Append(Row(i));
  std::this_thread::sleep_for(std::chrono::duration<double>(3 * RigLog::kStreamPeriod_s));
  EXPECT_EQ(ReadRigLogCsv(path).rows, 300u);  // on file while the log is still open
  log.FinishStream();
  std::filesystem::remove(path);
}

// A child process logs at 1 kHz in real time and counts its appended rows in shared memory; the parent notes the
// count, waits 100 ms, kills the child with SIGKILL and checks the file holds every row appended up to then.
TEST(RigLogStream, SigkillLosesAtMost100msOfCycles) {
  const std::string path = TempPath("killed.csv");
  auto* appended = static_cast<std::atomic<long>*>(
      mmap(nullptr, sizeof(std::atomic<long>), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(appended, MAP_FAILED);
  new (appended) std::atomic<long>(0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RigLog log(60000);
    log.StreamTo(path);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < 60000; ++i) {
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(1000 * i));
      log.Append(Row(i));
      appended->store(static_cast<long>(i + 1));
    }
    _exit(0);
  }
  while (appended->load() < 700) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const long before_100ms = appended->load();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const long at_kill = appended->load();
  const RigLogTable t = ReadRigLogCsv(path);  // a torn last line, if any, is dropped
  EXPECT_GE(static_cast<long>(t.rows), before_100ms)
      << "appended " << before_100ms << " rows 100 ms before the kill, " << at_kill << " at it; on file " << t.rows;
  EXPECT_LE(static_cast<long>(t.rows), at_kill);
  EXPECT_NEAR(t.Column("t_s").back(), 0.001 * static_cast<double>(t.rows - 1), 1e-9);  // rows in order, none lost
  munmap(appended, sizeof(std::atomic<long>));
  std::filesystem::remove(path);
}

TEST(RigLogRead, ATornLastLineIsDroppedAndSaid) {
  const std::string path = TempPath("torn.csv");
  std::vector<RigLogRow> rows;
  for (std::size_t i = 0; i < 50; ++i) rows.push_back(Row(i));
  WriteRigLogCsv(rows, path);
  std::string text = Slurp(path);
  text.resize(text.size() - 12);  // cut inside the last row
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  const RigLogTable t = ReadRigLogCsv(path);
  EXPECT_EQ(t.rows, 49u);
  EXPECT_EQ(t.torn_line, 51);  // header + 49 rows before it
  // A whole file has no torn line.
  WriteRigLogCsv(rows, path);
  EXPECT_EQ(ReadRigLogCsv(path).torn_line, 0);
  std::filesystem::remove(path);
}

TEST(RigLogRead, BinaryBytesAreNotEchoedRaw) {
  const std::string path = TempPath("binary.csv");
  std::ofstream(path, std::ios::binary) << "t_s,a\n0,1\n0.001,\x1b[31m\x01\xff\n0.002,1\n";
  try {
    ReadRigLogCsv(path);
    FAIL() << "accepted a binary cell";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(":3: column a: '\\x1B[31m\\x01\\xFF' is not a number"), std::string::npos) << what;
    EXPECT_EQ(what.find('\x1b'), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(RigLogBudget, ALongRunIsRefusedBeforeAllocating) {
  EXPECT_EQ(CheckedLogRows(10.0, 0.001, "--duration"), 10001u);
  try {
    CheckedLogRows(1e5, 0.001, "--duration 1e+05 s");
    FAIL() << "1e5 s accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--duration 1e+05 s: 1e+05 s at a 0.001 s period is 1e+08 control cycles, over the run budget "
                        "of 4000000 cycles (4000 s at this period)"),
              std::string::npos)
        << what;
  }
  EXPECT_THROW(CheckedLogRows(1e300, 0.001, "x"), InputError);
  EXPECT_THROW(CheckedLogRows(std::nan(""), 0.001, "x"), InputError);
  EXPECT_THROW(CheckedLogRows(1.0, 0.0, "x"), InputError);
  EXPECT_THROW(RigLog(RigLog::kMaxRows + 1), InputError);
}

}  // namespace
}  // namespace forcebot::runtime
