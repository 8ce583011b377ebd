// The render job on a synthetic rig log (a parametric walk of two platforms, half a cycle apart) with the
// shipped rig profile in its log.json sidecar: the frame count, every frame a valid PNG of the set size and
// not blank, frames that differ as the platforms move, the MP4 made or its absence said, bad options refused.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "reports/draw/image.hpp"
#include "reports/pages/render_job.hpp"

namespace forcebot::report_jobs {
namespace {

namespace fs = std::filesystem;
namespace rp = forcebot::reports;

constexpr double kPi = 3.14159265358979323846;

// One foot's platform at phase ph (0..1 of a 1.2 s cycle): stance slides back on the ground, swing arcs forward.
void Foot(double ph, runtime::RigLogFoot& f) {
  const bool stance = ph < 0.6;
  f.phase = stance ? 1 : 0;
  const double s = stance ? ph / 0.6 : (ph - 0.6) / 0.4;
  f.x_m = stance ? 0.3 - 0.6 * s : -0.3 + 0.6 * s;
  f.z_m = 0.1 + (stance ? 0.0 : 0.12 * std::sin(kPi * s));
  f.fz_N = stance ? -800 : 10;
}

class RenderJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("forcebot_render_job_" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
    std::vector<runtime::RigLogRow> rows;
    for (int k = 0; k <= 300; ++k) {
      runtime::RigLogRow row;
      row.t_s = 0.004 * k;  // 250 Hz keeps the test quick; the job takes the period from the log
      Foot(std::fmod(row.t_s / 1.2, 1.0), row.r);
      Foot(std::fmod(row.t_s / 1.2 + 0.5, 1.0), row.l);
      rows.push_back(row);
    }
    runtime::WriteRigLogCsv(rows, dir_ + "/log.csv");
    const auto profile = profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
    std::ofstream(dir_ + "/log.json") << nlohmann::json{{"profile", profile::ToYaml(profile)}}.dump();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string dir_;
};

TEST(FrameCount, FirstEveryNthAndTheLast) {
  EXPECT_EQ(FrameCount(0, 5), 0u);
  EXPECT_EQ(FrameCount(1, 5), 1u);
  EXPECT_EQ(FrameCount(10, 3), 4u);   // 0 3 6 9
  EXPECT_EQ(FrameCount(11, 3), 5u);   // 0 3 6 9 10
  EXPECT_EQ(FrameCount(301, 50), 7u); // 0 50 ... 300
}

TEST_F(RenderJobTest, WritesOneValidFramePerNthCycle) {
  RenderJobOptions o;
  o.log_path = dir_ + "/log.csv";
  o.out_dir = dir_ + "/frames";
  o.every = 50;
  o.width_px = 240;
  o.height_px = 150;
  std::size_t called = 0, announced = 0;
  o.on_start = [&announced](std::size_t frames) { announced = frames; };
  o.on_frame = [&called] { ++called; };
  const RenderJobResult r = RunRenderJob(o);
  EXPECT_EQ(r.cycles, 301u);
  ASSERT_EQ(r.frames.size(), 7u);
  EXPECT_EQ(called, 7u);
  EXPECT_EQ(announced, 7u);
  EXPECT_NE(r.profile_source.find("log.json"), std::string::npos);
  rp::Image previous;
  for (const auto& path : r.frames) {
    SCOPED_TRACE(path);
    const rp::PngHeader h = rp::ReadPngHeader(path);
    ASSERT_TRUE(h.valid) << h.problem;
    EXPECT_EQ(h.width, 240);
    EXPECT_EQ(h.height, 150 + 30);  // the caption band
    const rp::Image img = rp::ReadPng(path);
    EXPECT_GT(rp::LumaVariance(img), 50.0);
    if (!previous.Empty()) {
      EXPECT_NE(img.rgba, previous.rgba);  // the platforms moved
    }
    previous = img;
  }
  EXPECT_EQ(fs::path(r.frames.front()).filename(), "frame_00000.png");
  // 50 rows of 4 ms per frame: 5 frames per second of log.
  EXPECT_NEAR(r.fps, 5.0, 1e-9);
  if (rp::FfmpegAvailable()) {
    EXPECT_TRUE(fs::exists(r.mp4_path)) << r.mp4_note;
  } else {
    EXPECT_TRUE(r.mp4_path.empty());
    EXPECT_NE(r.mp4_note.find("ffmpeg"), std::string::npos);
  }
}

TEST_F(RenderJobTest, ScenesFollowTheLog) {
  runtime::RigLogReadOptions ro;
  const runtime::RigLogTable log = runtime::ReadRigLogCsv(dir_ + "/log.csv", ro);
  const auto scenes = LogScenes(log, rp::GantryGeometry{}, 100, 200, 120, 0.4);
  ASSERT_EQ(scenes.size(), 4u);
  EXPECT_DOUBLE_EQ(scenes[1].right.x_m, log.Column("r_x_m")[100]);
  EXPECT_DOUBLE_EQ(scenes[3].left.z_m, log.Column("l_z_m")[300]);
  // 0.4 s of trace at 4 ms per row: 100 samples before the frame, plus the frame's own.
  EXPECT_EQ(scenes[1].right.trace_x_m.size(), 101u);
  EXPECT_NE(scenes[1].label.find("t = 0.400 s"), std::string::npos);
}

TEST_F(RenderJobTest, BadOptionsAndAMissingProfileAreInputErrors) {
  RenderJobOptions o;
  o.log_path = dir_ + "/log.csv";
  o.out_dir = dir_ + "/frames";
  o.every = 0;
  EXPECT_THROW(RunRenderJob(o), InputError);
  o.every = 10;
  o.width_px = 10;
  EXPECT_THROW(RunRenderJob(o), InputError);
  o.width_px = 200;
  fs::remove(dir_ + "/log.json");
  try {
    RunRenderJob(o);
    FAIL() << "no profile: expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("log.json"), std::string::npos) << e.what();
  }
  o.log_path = dir_ + "/missing.csv";
  o.profile_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";
  EXPECT_THROW(RunRenderJob(o), InputError);
}

}  // namespace
}  // namespace forcebot::report_jobs
