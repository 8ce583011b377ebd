// Internal to reports/draw/: text as the figures measure it. UTF-8 decoded to code points (a malformed
// sequence becomes U+FFFD, one per bad lead byte or cut-short sequence), and the rough advance width of a text
// in a Helvetica-like font, in pixels, for layout only (errs wide).
#pragma once

#include <string>

namespace forcebot::reports::detail {

std::u32string DecodeUtf8(const std::string& s);
double TextWidthPx(const std::string& utf8, double em_px);

}  // namespace forcebot::reports::detail
