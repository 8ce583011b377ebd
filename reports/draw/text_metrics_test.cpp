// UTF-8 decoding against code points written out by hand (RFC 3629's examples and the figures' own symbols),
// malformed input as U+FFFD, and the width estimate's ordering (narrow < average < wide, braces free).
#include <gtest/gtest.h>

#include "reports/draw/text_metrics.hpp"

namespace forcebot::reports::detail {
namespace {

TEST(DecodeUtf8, OneToFourByteSequences) {
  EXPECT_EQ(DecodeUtf8("A"), U"A");
  EXPECT_EQ(DecodeUtf8("\xC2\xB7"), std::u32string(1, 0x00B7));              // middle dot (N·m)
  EXPECT_EQ(DecodeUtf8("\xE2\x88\x92"), std::u32string(1, 0x2212));          // minus sign
  EXPECT_EQ(DecodeUtf8("\xCF\x89"), std::u32string(1, 0x03C9));              // omega
  EXPECT_EQ(DecodeUtf8("\xF0\x9F\x98\x80"), std::u32string(1, 0x1F600));     // 4 bytes
  EXPECT_EQ(DecodeUtf8("\xED\x95\x9C\xEA\xB5\xAD"), (std::u32string{0xD55C, 0xAD6D}));  // RFC 3629's example
  EXPECT_EQ(DecodeUtf8(""), U"");
}

TEST(DecodeUtf8, MalformedBytesBecomeReplacementCharacters) {
  EXPECT_EQ(DecodeUtf8("\x80" "a"), (std::u32string{0xFFFD, U'a'}));        // stray continuation byte
  EXPECT_EQ(DecodeUtf8("\xE2\x88"), (std::u32string{0xFFFD}));              // cut short at the end
  EXPECT_EQ(DecodeUtf8("\xC2" "a"), (std::u32string{0xFFFD, U'a'}));       // continuation missing: a kept
}

TEST(TextWidthPx, NarrowAverageAndWideLettersAndFreeBraces) {
  const double em = 10;
  EXPECT_DOUBLE_EQ(TextWidthPx("", em), 0.0);
  EXPECT_DOUBLE_EQ(TextWidthPx("i", em), 0.32 * em);
  EXPECT_DOUBLE_EQ(TextWidthPx("a", em), 0.57 * em);
  EXPECT_DOUBLE_EQ(TextWidthPx("W", em), 0.86 * em);
  EXPECT_DOUBLE_EQ(TextWidthPx("v_{x}", em), TextWidthPx("v_x", em));
  EXPECT_DOUBLE_EQ(TextWidthPx("N\xC2\xB7m", em), (0.70 + 0.32 + 0.86) * em);  // one code point for the dot
}

}  // namespace
}  // namespace forcebot::reports::detail
