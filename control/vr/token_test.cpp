// The VR token's sources and the checks on them: the environment first, else the profile's owner-only file.
#include "control/vr/token.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "control/common/input_error.hpp"

namespace forcebot::vr {
namespace {

using ::testing::HasSubstr;

std::string TokenFile(const std::string& name, const std::string& text, mode_t mode) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("forcebot_token_" + name + "_" + std::to_string(::getpid()))).string();
  std::ofstream(path) << text;
  ::chmod(path.c_str(), mode);
  return path;
}

std::string ErrorOf(const char* env, const std::string& file) {
  try {
    ResolveVrToken(env, file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(VrToken, EnvironmentFirstThenTheOwnerOnlyFile) {
  const std::string file = TokenFile("ok", "0123456789abcdef-from-file\n", 0600);
  EXPECT_EQ(ResolveVrToken(nullptr, file).token, "0123456789abcdef-from-file");
  EXPECT_EQ(ResolveVrToken(nullptr, file).source, file);
  const VrToken env = ResolveVrToken("0123456789abcdef-from-env", file);
  EXPECT_EQ(env.token, "0123456789abcdef-from-env");
  EXPECT_EQ(env.source, "FORCEBOT_VR_TOKEN");
  EXPECT_TRUE(ResolveVrToken(nullptr, "").token.empty());
  EXPECT_EQ(ResolveVrToken(nullptr, TokenFile("crlf", "0123456789abcdefXY\r\nsecond line", 0400)).token,
            "0123456789abcdefXY");
}

TEST(VrToken, EachBadSourceIsAnErrorNamingIt) {
  EXPECT_THAT(ErrorOf(nullptr, TokenFile("open", "0123456789abcdef\n", 0644)),
              HasSubstr("readable or writable by group or others (mode 0644); chmod 600 it"));
  EXPECT_THAT(ErrorOf(nullptr, TokenFile("short", "abc\n", 0600)), HasSubstr("3 characters; at least 16"));
  EXPECT_THAT(ErrorOf(nullptr, TokenFile("empty", "", 0600)), HasSubstr("cannot read a first line"));
  EXPECT_THAT(ErrorOf(nullptr, TokenFile("space", "0123456789 abcdef\n", 0600)), HasSubstr("outside printable ASCII"));
  EXPECT_THAT(ErrorOf(nullptr, "/nonexistent/token"), HasSubstr("vr.token_file /nonexistent/token: No such file"));
  EXPECT_THAT(ErrorOf("short", ""), HasSubstr("FORCEBOT_VR_TOKEN: the VR token has 5 characters"));
}

}  // namespace
}  // namespace forcebot::vr
