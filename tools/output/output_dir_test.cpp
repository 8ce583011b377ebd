// Tests of the output transactions: swap into place, nothing left of an earlier run, untouched on failure, the
// lock, refusing a folder that is not a forcebot output, the manifest, checked writes on a full device.
#include "tools/output/output_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"

namespace fs = std::filesystem;
using forcebot::InputError;
using forcebot::WriteError;
using forcebot::output::OutputDir;

namespace {

class OutputDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("forcebot_output_dir_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = (root_ / "run").string();
  }
  void TearDown() override { fs::remove_all(root_); }
  static void Put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
  static std::string Get(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::vector<std::string> Names(const fs::path& dir) const {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
    std::sort(n.begin(), n.end());
    return n;
  }
  fs::path root_;
  std::string out_;
};

TEST_F(OutputDirTest, Sha256MatchesTheFipsExample) {
  // FIPS 180-2, appendix B.1: SHA-256("abc").
  Put((root_ / "abc").string(), "abc");
  EXPECT_EQ(forcebot::output::Sha256OfFile((root_ / "abc").string()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_F(OutputDirTest, CommitPutsOnlyThisRunsFilesInPlaceWithAManifest) {
  const std::string input = (root_ / "input.txt").string();
  Put(input, "abc");
  {
    OutputDir first(out_);
    Put(first.Path() + "/a.txt", "first");
    Put(first.Path() + "/stale.txt", "only the first run writes this");
    first.Commit();
  }
  {
    OutputDir second(out_);
    EXPECT_NE(second.Path(), out_);  // a work folder
    EXPECT_EQ(Get(out_ + "/a.txt"), "first");  // the final folder is untouched while the run works
    Put(second.Path() + "/a.txt", "second");
    second.AddInput(input);
    EXPECT_EQ(second.Final(second.Path() + "/a.txt"), out_ + "/a.txt");
    const auto written = second.Commit();
    EXPECT_EQ(written, (std::vector<std::string>{out_ + "/a.txt", out_ + "/manifest.json"}));
  }
  EXPECT_EQ(Names(out_), (std::vector<std::string>{"a.txt", "manifest.json"}));
  EXPECT_EQ(Get(out_ + "/a.txt"), "second");
  // Nothing left beside it but the lock.
  EXPECT_EQ(Names(root_), (std::vector<std::string>{".run.lock", "input.txt", "run"}));
  const auto m = nlohmann::json::parse(Get(out_ + "/manifest.json"));
  EXPECT_EQ(m["status"], "complete");
  EXPECT_FALSE(m["forcebot"]["git_describe"].get<std::string>().empty());
  ASSERT_EQ(m["inputs"].size(), 1u);
  EXPECT_EQ(m["inputs"][0]["sha256"], "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  ASSERT_EQ(m["files"].size(), 1u);
  EXPECT_EQ(m["files"][0]["path"], "a.txt");
  EXPECT_EQ(m["files"][0]["bytes"], 6);
}

TEST_F(OutputDirTest, AFailedRunLeavesTheEarlierOutputsUntouched) {
  {
    OutputDir first(out_);
    Put(first.Path() + "/a.txt", "first");
    first.Commit();
  }
  std::string work;
  try {
    OutputDir second(out_);
    work = second.Path();
    Put(second.Path() + "/a.txt", "half");
    throw InputError("the job failed");
  } catch (const InputError&) {
  }
  EXPECT_FALSE(fs::exists(work));
  EXPECT_EQ(Get(out_ + "/a.txt"), "first");
}

TEST_F(OutputDirTest, ASecondRunIntoTheSameFolderIsRefusedNamingTheHolder) {
  {
    OutputDir first(out_);
    try {
      OutputDir second(out_);
      FAIL() << "the second run was not refused";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("in use by another forcebot run"), std::string::npos) << what;
      EXPECT_NE(what.find("pid " + std::to_string(::getpid())), std::string::npos) << what;
    }
    first.Commit();  // the holder is not disturbed
    EXPECT_TRUE(fs::exists(out_ + "/manifest.json"));
  }
  OutputDir third(out_);  // released with the first
}

TEST_F(OutputDirTest, AFolderThatIsNotAForcebotOutputIsNotReplaced) {
  fs::create_directories(out_);
  Put(out_ + "/thesis.tex", "precious");
  EXPECT_THROW(OutputDir d(out_), InputError);
  EXPECT_EQ(Get(out_ + "/thesis.tex"), "precious");
  EXPECT_THROW(OutputDir d("."), InputError);
  EXPECT_THROW(OutputDir d("/"), InputError);
}

TEST_F(OutputDirTest, AWorkFolderLeftByAKilledRunIsRemoved) {
  const fs::path stale = root_ / ".run.work-999999";
  fs::create_directories(stale);
  Put((stale / "half.csv").string(), "1,2");
  OutputDir d(out_);
  EXPECT_FALSE(fs::exists(stale));
}

TEST_F(OutputDirTest, LiveModeWritesInPlaceAndSaysWhetherItCompleted) {
  {
    OutputDir first(out_);
    Put(first.Path() + "/old.txt", "x");
    first.Commit();
  }
  {
    OutputDir live(out_, OutputDir::Mode::kLive);
    EXPECT_EQ(live.Path(), out_);
    EXPECT_FALSE(fs::exists(out_ + "/old.txt"));
    EXPECT_EQ(nlohmann::json::parse(Get(out_ + "/manifest.json"))["status"], "running");
    Put(out_ + "/log.csv", "t_s\n0\n");
  }  // no Commit: as after an exception
  EXPECT_EQ(nlohmann::json::parse(Get(out_ + "/manifest.json"))["status"], "incomplete");
  {
    OutputDir live(out_, OutputDir::Mode::kLive);
    Put(out_ + "/log.csv", "t_s\n0\n");
    live.Commit();
  }
  const auto m = nlohmann::json::parse(Get(out_ + "/manifest.json"));
  EXPECT_EQ(m["status"], "complete");
  ASSERT_EQ(m["files"].size(), 1u);
  EXPECT_EQ(m["files"][0]["path"], "log.csv");
}

TEST_F(OutputDirTest, CarryOverCopiesAnEarlierFileForMerging) {
  {
    OutputDir first(out_);
    Put(first.Path() + "/fit.json", "{\"plant\": 1}");
    first.Commit();
  }
  OutputDir second(out_);
  second.CarryOver("fit.json");
  second.CarryOver("absent.json");
  EXPECT_EQ(Get(second.Path() + "/fit.json"), "{\"plant\": 1}");
  EXPECT_FALSE(fs::exists(second.Path() + "/absent.json"));
}

TEST(CheckedWrites, AFullDeviceIsAnErrorNamingTheFileAndErrno) {
  try {
    forcebot::WriteFileChecked("/dev/full", std::string(100000, 'x'));
    FAIL() << "no error on /dev/full";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error, ENOSPC);
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed: No space left on device"), std::string::npos)
        << e.what();
  }
  std::ofstream f("/dev/full");
  f << std::string(100000, 'x');
  try {
    forcebot::CloseChecked(f, "/dev/full");
    FAIL() << "no error from the stream on /dev/full";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error, ENOSPC) << e.what();
  }
}

}  // namespace
