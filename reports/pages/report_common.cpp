// Shared pieces of the run reports: geometry, gait moments, strip scenes, cells.
#include "reports/pages/report_common.hpp"

#include <string>

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "control/common/input_error.hpp"

namespace forcebot::report_jobs {

namespace rp = forcebot::reports;

rp::GantryGeometry GeometryFromProfile(const profile::RigProfile& rig) {
  rp::GantryGeometry g;
  g.x_min_m = rig.x.limits.min_m;
  g.x_max_m = rig.x.limits.max_m;
  g.z_min_m = rig.z.limits.min_m;
  g.z_max_m = rig.z.limits.max_m;
  return g;
}

GaitMoments FindGaitMoments(const std::vector<bool>& stance) {
  GaitMoments m;
  std::vector<std::size_t> strikes, offs;
  for (std::size_t i = 1; i < stance.size(); ++i) {
    if (stance[i] && !stance[i - 1]) strikes.push_back(i);
    if (!stance[i] && stance[i - 1]) offs.push_back(i);
  }
  const auto after = [](const std::vector<std::size_t>& v, std::size_t i) {
    return std::find_if(v.begin(), v.end(), [&](std::size_t x) { return x > i; });
  };
  // The last heel strike that has a toe-off and a further heel strike after it.
  for (std::size_t s = strikes.size(); s-- > 1;) {
    const std::size_t hs = strikes[s - 1], next = strikes[s];
    const auto to = after(offs, hs);
    if (to == offs.end() || *to >= next) continue;
    m.found = m.whole = true;
    m.heel_strike = hs;
    m.toe_off = *to;
    m.mid_stance = (hs + *to) / 2;
    m.mid_swing = (*to + next) / 2;
    m.first = hs;
    m.last = next;
    return m;
  }
  if (stance.empty()) return m;
  const std::size_t end = stance.size() - 1;
  // Part of a cycle: a heel strike with a toe-off after it ...
  for (std::size_t hs : strikes) {
    const auto to = after(offs, hs);
    if (to == offs.end()) continue;
    const auto next = after(strikes, *to);
    m.found = true;
    m.heel_strike = hs;
    m.toe_off = *to;
    m.first = hs;
    m.last = next != strikes.end() ? *next : end;
    m.mid_stance = (hs + *to) / 2;
    m.mid_swing = (*to + m.last) / 2;
    return m;
  }
  // ... or a toe-off with a heel strike after it.
  for (std::size_t to : offs) {
    const auto hs = after(strikes, to);
    if (hs == strikes.end()) continue;
    const auto next_off = after(offs, *hs);
    m.found = true;
    m.toe_off = to;
    m.heel_strike = *hs;
    m.first = to;
    m.last = next_off != offs.end() ? *next_off : end;
    m.mid_swing = (to + *hs) / 2;
    m.mid_stance = (*hs + m.last) / 2;
    return m;
  }
  return m;
}

rp::GantryScene SceneAt(const PlatformTrack& right, const PlatformTrack& left, std::size_t k,
                        const rp::GantryGeometry& rig, std::size_t trace_samples, std::size_t trace_stride,
                        int width_px, int height_px, const std::string& label) {
  if (right.size() == 0 || right.size() != left.size())
    throw InputError("render scene: the right and left tracks must be non-empty and of one length (" +
                     std::to_string(right.size()) + " and " + std::to_string(left.size()) + " samples)");
  k = std::min(k, right.size() - 1);
  rp::GantryScene s;
  s.width_px = width_px;
  s.height_px = height_px;
  s.rig = rig;
  s.label = label;
  const std::size_t stride = std::max<std::size_t>(1, trace_stride);
  const std::size_t first = k > trace_samples ? k - trace_samples : 0;
  for (auto [track, pose] : {std::pair<const PlatformTrack*, rp::FootPose*>{&right, &s.right}, {&left, &s.left}}) {
    pose->x_m = track->x_m[k];
    pose->z_m = track->z_m[k];
    for (std::size_t j = first; j < k; j += stride) {
      pose->trace_x_m.push_back(track->x_m[j]);
      pose->trace_z_m.push_back(track->z_m[j]);
    }
    pose->trace_x_m.push_back(track->x_m[k]);
    pose->trace_z_m.push_back(track->z_m[k]);
  }
  return s;
}

std::vector<rp::GantryScene> StripScenes(const PlatformTrack& right, const PlatformTrack& left, const GaitMoments& m,
                                         const rp::GantryGeometry& rig, int width_px, int height_px,
                                         const std::string& foot) {
  if (!m.found) return {};
  // Each trace covers the span of the moments before its moment (one whole cycle: the loop just drawn).
  const std::size_t cycle = std::max<std::size_t>(1, m.last - m.first);
  const std::size_t stride = std::max<std::size_t>(1, cycle / 300);
  const auto at = [&](std::size_t k, const char* what) {
    char label[96];
    std::snprintf(label, sizeof label, "%s (%s foot), t = %.2f s", what, foot.c_str(), right.t_s[k]);
    return SceneAt(right, left, k, rig, cycle, stride, width_px, height_px, label);
  };
  return {at(m.heel_strike, "heel strike"), at(m.mid_stance, "mid-stance"), at(m.toe_off, "toe-off"),
          at(m.mid_swing, "mid-swing")};
}

void RunReport::Plot(const rp::Figure& figure, const std::string& file, const std::string& caption) {
  Picture(rp::Render(figure), file, caption);
}

void RunReport::Picture(const rp::Image& image, const std::string& file, const std::string& caption) {
  page.Picture(image, file, caption);
  images.push_back({file, image.width, image.height});
}

namespace {
std::string Seconds(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", t_s);
  return buf;
}
}  // namespace

void AddRenderStrip(RunReport& out, const PlatformTrack& right, const PlatformTrack& left,
                    const rp::GantryGeometry& rig, const std::string& file, const std::string& what,
                    const ReportOptions& options) {
  const auto step = [&] {
    if (options.on_step) options.on_step();
  };
  if (!options.render) {
    out.page.Note("The render strip was left out (rendering switched off for this run).");
    step();
    return;
  }
  // The right foot's moments, else (a short record) the left foot's.
  GaitMoments m = FindGaitMoments(right.stance);
  std::string foot = "right";
  if (!m.whole) {
    const GaitMoments ml = FindGaitMoments(left.stance);
    if (ml.whole || (!m.found && ml.found)) {
      m = ml;
      foot = "left";
    }
  }
  if (!m.found) {
    out.page.Warning("Neither foot changes phase twice in " + what + ": no render strip.");
    step();
    return;
  }
  try {
    auto renderer = rp::MakeOffscreenRenderer();
    const auto scenes = StripScenes(right, left, m, rig, options.strip_width_px, options.strip_height_px, foot);
    const rp::Image strip = rp::RenderStrip(*renderer, scenes, 30, 8, 2);
    out.Picture(strip, file,
                   "The two gantries at heel strike, mid-stance, toe-off and mid-swing of the " + foot + " foot's " +
                       std::string(m.whole ? "last whole gait cycle" : "first stance and swing (no whole cycle in the record)") +
                       " in " + what + " (" + Seconds(right.t_s[m.first]) + "–" + Seconds(right.t_s[m.last]) +
                       " s). Lines: each platform's path over the gait cycle before the moment (right foot "
                       "vermillion, left foot blue); boxes: the workspace. Renderer: " + renderer->Name() + ".");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    out.page.Warning(std::string("The render strip could not be drawn (offscreen GL failed: ") + e.what() + ").");
  }
  step();
}

void ThinLimitLabels(rp::Figure& figure, double min_gap_em) {
  const std::vector<rp::PanelLayout> layout = rp::Layout(figure);
  const double gap_px = min_gap_em * 0.9 * figure.font_px;  // tick-label text height
  for (std::size_t i = 0; i < figure.panels.size() && i < layout.size(); ++i) {
    std::vector<double> kept;
    for (rp::LimitLine& l : figure.panels[i].limits) {
      if (l.label.empty()) continue;
      const double y = layout[i].PixelY(l.y);
      const bool clash = std::any_of(kept.begin(), kept.end(), [&](double k) { return std::abs(k - y) < gap_px; });
      if (clash) l.label.clear();
      else kept.push_back(y);
    }
  }
}

std::string ShortModel(const std::string& model, const std::string& fallback) {
  std::string word;
  for (std::size_t i = 0; i <= model.size(); ++i) {
    const char c = i < model.size() ? model[i] : ' ';
    if (c == ' ' || c == ',' || c == '(' || c == ')') {
      if (std::any_of(word.begin(), word.end(), [](char d) { return d >= '0' && d <= '9'; })) return word;
      word.clear();
    } else {
      word += c;
    }
  }
  return fallback;
}

std::vector<double> Every(const std::vector<double>& v, std::size_t stride) {
  stride = std::max<std::size_t>(1, stride);
  std::vector<double> out;
  out.reserve(v.size() / stride + 2);
  for (std::size_t i = 0; i < v.size(); i += stride) out.push_back(v[i]);
  if (!v.empty() && (v.size() - 1) % stride != 0) out.push_back(v.back());
  return out;
}

std::vector<bool> Every(const std::vector<bool>& v, std::size_t stride) {
  stride = std::max<std::size_t>(1, stride);
  std::vector<bool> out;
  out.reserve(v.size() / stride + 2);
  for (std::size_t i = 0; i < v.size(); i += stride) out.push_back(v[i]);
  if (!v.empty() && (v.size() - 1) % stride != 0) out.push_back(v.back());
  return out;
}

std::vector<std::string> WriteReportFiles(const RunReport& report, const std::string& dir) {
  report.page.WriteHtml(dir);
  report.page.WriteMarkdown(dir + "/report.md");
  std::vector<std::string> paths = {dir + "/report.html", dir + "/report.md"};
  for (const auto& f : report.page.Files()) paths.push_back(dir + "/" + f);
  return paths;
}

rp::Cell Judged(const std::string& text, bool good) { return rp::Cell(text, good ? rp::Mark::kGood : rp::Mark::kBad); }

std::string ShortNumber(double v) {
  if (!std::isfinite(v)) return rp::FormatValue(v);
  const double a = std::abs(v);
  char buf[64];
  if (v == std::round(v) && a < 1e9) std::snprintf(buf, sizeof buf, "%.0f", a);
  else if (a >= 1e-3 && a < 1e7) std::snprintf(buf, sizeof buf, "%.4g", a);
  else return rp::FormatValue(v, 4);
  return (v < 0 ? "\u2212" : "") + std::string(buf);
}

std::string Count(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

std::string WithUnit(double v, const std::string& unit, int significant) {
  const std::string s = rp::FormatValue(v, significant);
  return unit.empty() || unit == "-" || unit == "1" ? s : s + " " + unit;
}
std::string AtLeast(double v, const std::string& unit, int significant) { return "≥ " + WithUnit(v, unit, significant); }
std::string AtMost(double v, const std::string& unit, int significant) { return "≤ " + WithUnit(v, unit, significant); }

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  std::string s = buf;
  if (std::strtod(buf, nullptr) == 0.0) {
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) s = s.substr(1);  // no signed zero
  } else if (!s.empty() && s[0] == '-') {
    s = "\u2212" + s.substr(1);  // a real minus sign
  }
  return s;
}
#pragma GCC diagnostic pop

}  // namespace forcebot::report_jobs
