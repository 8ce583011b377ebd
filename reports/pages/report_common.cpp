// Shared pieces of the run reports: geometry, gait moments, strip scenes, delay estimate, cells.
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

namespace {

// Sums over k = b .. e-1-L of c_k and m_{k+L}: what rho(L) needs.
struct LagSums {
  double cov = 0, var_c = 0, var_m = 0;
};
LagSums SumsAt(const std::vector<double>& c, const std::vector<double>& m, std::size_t b, std::size_t e, std::size_t L) {
  const std::size_t n = e - b - L;
  double sc = 0, sm = 0;
  for (std::size_t k = b; k + L < e; ++k) {
    sc += c[k];
    sm += m[k + L];
  }
  const double mc = sc / static_cast<double>(n), mm = sm / static_cast<double>(n);
  LagSums s;
  for (std::size_t k = b; k + L < e; ++k) {
    const double dc = c[k] - mc, dm = m[k + L] - mm;
    s.cov += dc * dm;
    s.var_c += dc * dc;
    s.var_m += dm * dm;
  }
  return s;
}

// The lag (in samples, fractional) of the largest rho, refined by a parabola through its neighbours.
double PeakLag(const std::vector<double>& rho, double& peak) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < rho.size(); ++i)
    if (rho[i] > rho[best]) best = i;
  peak = rho[best];
  double lag = static_cast<double>(best);
  if (best > 0 && best + 1 < rho.size()) {
    const double a = rho[best - 1], b = rho[best], c = rho[best + 1];
    const double den = a - 2 * b + c;
    if (den < 0) lag += 0.5 * (a - c) / den;
  }
  return lag;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

DelayEstimate EstimateDelay(const std::vector<double>& command, const std::vector<double>& measured,
                            const std::vector<std::pair<std::size_t, std::size_t>>& segments, double dt_s,
                            double max_lag_s, double min_std) {
  if (command.size() != measured.size())
    throw InputError("EstimateDelay: command and measured series differ in length");
  if (!(dt_s > 0) || !(max_lag_s > 0)) throw InputError("EstimateDelay: dt_s and max_lag_s must be positive");
  const auto max_lag = static_cast<std::size_t>(std::lround(max_lag_s / dt_s));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DelayEstimate d;
  d.pooled_ms = d.min_ms = d.median_ms = d.max_ms = nan;
  std::vector<LagSums> pooled(max_lag + 1);
  for (const auto& [b, e] : segments) {
    if (e > command.size() || b >= e || e - b < 4 * std::max<std::size_t>(1, max_lag)) continue;
    const LagSums s0 = SumsAt(command, measured, b, e, 0);
    if (std::sqrt(s0.var_c / static_cast<double>(e - b)) < min_std) continue;
    std::vector<double> rho(max_lag + 1, -2.0);
    for (std::size_t L = 0; L <= max_lag; ++L) {
      const LagSums s = L == 0 ? s0 : SumsAt(command, measured, b, e, L);
      if (s.var_c > 0 && s.var_m > 0) rho[L] = s.cov / std::sqrt(s.var_c * s.var_m);
      pooled[L].cov += s.cov;
      pooled[L].var_c += s.var_c;
      pooled[L].var_m += s.var_m;
    }
    double peak = 0;
    d.segment_ms.push_back(PeakLag(rho, peak) * dt_s * 1e3);
  }
  d.segments = d.segment_ms.size();
  if (d.segments == 0) return d;
  std::vector<double> rho(max_lag + 1, -2.0);
  for (std::size_t L = 0; L <= max_lag; ++L)
    if (pooled[L].var_c > 0 && pooled[L].var_m > 0)
      rho[L] = pooled[L].cov / std::sqrt(pooled[L].var_c * pooled[L].var_m);
  d.pooled_ms = PeakLag(rho, d.pooled_correlation) * dt_s * 1e3;
  d.min_ms = *std::min_element(d.segment_ms.begin(), d.segment_ms.end());
  d.max_ms = *std::max_element(d.segment_ms.begin(), d.segment_ms.end());
  d.median_ms = Median(d.segment_ms);
  return d;
}

std::vector<std::pair<std::size_t, std::size_t>> SegmentsAwayFromChanges(const std::vector<bool>& flag,
                                                                         std::size_t window) {
  const std::size_t n = flag.size();
  std::vector<bool> near(n, false);
  for (std::size_t i = 1; i < n; ++i) {
    if (flag[i] == flag[i - 1]) continue;
    const std::size_t a = i > window ? i - window : 0, b = std::min(n, i + window + 1);
    for (std::size_t k = a; k < b; ++k) near[k] = true;
  }
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t i = 0;
  while (i < n) {
    if (!flag[i] || near[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && flag[j] && !near[j]) ++j;
    out.emplace_back(i, j);
    i = j;
  }
  return out;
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
