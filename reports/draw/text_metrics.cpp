// Text decoding and width estimates for the figure layout (see text_metrics.hpp).
#include "reports/draw/text_metrics.hpp"

namespace forcebot::reports::detail {

std::u32string DecodeUtf8(const std::string& s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int n = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      cp = c;
    } else if ((c >> 5) == 0x6) {
      cp = c & 0x1f;
      n = 1;
    } else if ((c >> 4) == 0xe) {
      cp = c & 0x0f;
      n = 2;
    } else if ((c >> 3) == 0x1e) {
      cp = c & 0x07;
      n = 3;
    } else {
      cp = 0xfffd;  // stray continuation byte
    }
    ++i;
    for (int k = 0; k < n; ++k, ++i) {
      if (i >= s.size() || (static_cast<unsigned char>(s[i]) >> 6) != 0x2) {
        cp = 0xfffd;
        break;
      }
      cp = (cp << 6) | (static_cast<unsigned char>(s[i]) & 0x3f);
    }
    out.push_back(cp);
  }
  return out;
}

double TextWidthPx(const std::string& utf8, double em_px) {
  double w = 0.0;
  for (char32_t c : DecodeUtf8(utf8)) {
    if (c == U'{' || c == U'}') continue;
    if (c == U' ' || c == U'.' || c == U',' || c == U':' || c == U';' || c == U'|' || c == U'!' ||
        c == U'\'' || c == U'i' || c == U'l' || c == U'j' || c == U'(' || c == U')' || c == U'[' ||
        c == U']' || c == U'/' || c == U'·' || c == U'f' || c == U't' || c == U'r') {
      w += 0.32;
    } else if (c >= U'A' && c <= U'Z') {
      w += (c == U'M' || c == U'W') ? 0.86 : 0.70;
    } else if (c == U'm' || c == U'w' || c == U'%') {
      w += 0.86;
    } else {
      w += 0.57;
    }
  }
  return w * em_px;
}

}  // namespace forcebot::reports::detail
