// Tests of the progress line: silent when the stream is not a terminal, drawn when forced, the line
// says how far and how long, and counting is safe from several threads.
#include "reports/draw/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace forcebot::reports {
namespace {

std::string Contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[256];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(Progress, QuietWhenTheStreamIsNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p("sweep", 10, f);
    EXPECT_FALSE(p.Enabled());
    for (int i = 0; i < 10; ++i) p.Advance();
    EXPECT_EQ(p.Done(), 10u);
  }
  EXPECT_EQ(Contents(f), "");
  std::fclose(f);
}

TEST(Progress, ForcedLineEndsAtOneHundredPercentWithANewline) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  Progress p("fit", 50, f, ProgressMode::kAlways);
  EXPECT_TRUE(p.Enabled());
  for (int i = 0; i < 50; ++i) p.Advance();
  p.Finish();
  p.Finish();  // idempotent
  const std::string out = Contents(f);
  EXPECT_EQ(out.front(), '\r');
  EXPECT_EQ(out.back(), '\n');
  EXPECT_NE(out.find("fit [########################] 100%  50/50"), std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1);  // one line, redrawn in place
  std::fclose(f);
}

TEST(Progress, LineShowsFractionCountAndTimeLeft) {
  const std::string l = Progress::Line("replay", 42, 100, 4.2);
  EXPECT_NE(l.find("[##########..............]"), std::string::npos) << l;  // floor(0.42 * 24) = 10
  EXPECT_NE(l.find(" 42%"), std::string::npos) << l;
  EXPECT_NE(l.find("42/100"), std::string::npos) << l;
  EXPECT_NE(l.find("4.2 s"), std::string::npos) << l;
  EXPECT_NE(l.find("~5.8 s left"), std::string::npos) << l;  // 4.2 s / 0.42 - 4.2 s
  EXPECT_NE(Progress::Line("x", 7, 0, 75.0).find("7 done  1 min 15 s"), std::string::npos);
  EXPECT_NE(Progress::Line("x", 200, 100, 1.0).find("100%  100/100"), std::string::npos);
}

TEST(Progress, CountsFromSeveralThreads) {
  std::FILE* f = std::tmpfile();
  Progress p("parallel", 4000, f, ProgressMode::kAlways);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&p] {
      for (int i = 0; i < 1000; ++i) p.Advance();
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(p.Done(), 4000u);
  p.Finish();
  EXPECT_NE(Contents(f).find("100%  4000/4000"), std::string::npos);
  std::fclose(f);
}

}  // namespace
}  // namespace forcebot::reports
