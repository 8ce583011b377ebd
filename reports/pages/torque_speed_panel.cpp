// The torque-speed envelope panel (see torque_speed_panel.hpp).
#include "reports/pages/torque_speed_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/common/input_error.hpp"

namespace forcebot::reports {

namespace {
void Check(bool ok, const std::string& what) {
  if (!ok) throw InputError("plot: " + what);
}

struct EnvelopeCorners {
  double rated_at_max, mom_corner, mom_at_max;
};
EnvelopeCorners Corners(const TorqueSpeedEnvelope& e) {
  return {std::isnan(e.rated_torque_at_max_speed_Nm) ? e.rated_torque_Nm : e.rated_torque_at_max_speed_Nm,
          std::isnan(e.momentary_corner_speed_rpm) ? e.rated_speed_rpm : e.momentary_corner_speed_rpm,
          std::isnan(e.momentary_torque_at_max_speed_Nm) ? e.momentary_torque_Nm : e.momentary_torque_at_max_speed_Nm};
}
double Knee(double w, double w_corner, double t_corner, double w_max, double t_max) {
  if (w <= w_corner || w_max <= w_corner) return t_corner;
  return t_corner + (t_max - t_corner) * (w - w_corner) / (w_max - w_corner);
}
void CheckEnvelope(const TorqueSpeedEnvelope& e) {
  Check(e.rated_torque_Nm > 0 && e.momentary_torque_Nm >= e.rated_torque_Nm,
        "envelope \"" + e.name + "\": need 0 < rated torque <= momentary torque");
  Check(e.rated_speed_rpm > 0 && e.max_speed_rpm >= e.rated_speed_rpm,
        "envelope \"" + e.name + "\": need 0 < rated speed <= max speed");
}
}  // namespace

bool InsideContinuous(const TorqueSpeedEnvelope& e, double speed_rpm, double torque_Nm) {
  const EnvelopeCorners c = Corners(e);
  const double w = std::fabs(speed_rpm), t = std::fabs(torque_Nm);
  return w <= e.max_speed_rpm && t <= Knee(w, e.rated_speed_rpm, e.rated_torque_Nm, e.max_speed_rpm, c.rated_at_max);
}

bool InsideMomentary(const TorqueSpeedEnvelope& e, double speed_rpm, double torque_Nm) {
  const EnvelopeCorners c = Corners(e);
  const double w = std::fabs(speed_rpm), t = std::fabs(torque_Nm);
  return w <= e.max_speed_rpm && t <= Knee(w, c.mom_corner, e.momentary_torque_Nm, e.max_speed_rpm, c.mom_at_max);
}

Panel TorqueSpeedPanel(const TorqueSpeedEnvelope& e, const std::vector<OperatingPoints>& points,
                       const std::string& title) {
  CheckEnvelope(e);
  const EnvelopeCorners c = Corners(e);
  Panel p;
  p.title = title;
  p.x = AxisSpec{"speed |ω|", "rpm", 0.0, kAuto};
  p.y = AxisSpec{"torque |τ|", "N·m", 0.0, kAuto};
  Polygon mom;
  mom.x = {0, 0, c.mom_corner, e.max_speed_rpm, e.max_speed_rpm};
  mom.y = {0, e.momentary_torque_Nm, e.momentary_torque_Nm, c.mom_at_max, 0};
  mom.label = "momentary region";
  mom.fill = Tint(colours::kOrange, 0.28);
  mom.edge = colours::kOrange;
  Polygon cont;
  cont.x = {0, 0, e.rated_speed_rpm, e.max_speed_rpm, e.max_speed_rpm};
  cont.y = {0, e.rated_torque_Nm, e.rated_torque_Nm, c.rated_at_max, 0};
  cont.label = "continuous region";
  cont.fill = Tint(colours::kBlue, 0.30);
  cont.edge = colours::kBlue;
  p.polygons = {mom, cont};
  char buf[96];
  std::snprintf(buf, sizeof buf, "rated %.3g N·m", e.rated_torque_Nm);
  p.limits.push_back(LimitLine{e.rated_torque_Nm, buf, colours::kBlue, Dash::kDashed, 1.2});
  std::snprintf(buf, sizeof buf, "momentary %.3g N·m", e.momentary_torque_Nm);
  p.limits.push_back(LimitLine{e.momentary_torque_Nm, buf, colours::kVermillion, Dash::kDashed, 1.2});
  std::snprintf(buf, sizeof buf, "max %.4g rpm", e.max_speed_rpm);
  p.markers.push_back(MarkerLine{e.max_speed_rpm, buf, colours::kGrey, Dash::kDotted, 1.2});
  double t_max = e.momentary_torque_Nm, w_max = e.max_speed_rpm;
  for (const auto& op : points) {
    Check(op.speed_rpm.size() == op.torque_Nm.size(), "operating points \"" + op.label + "\": speed/torque lengths differ");
    PointSeries s;
    s.label = op.label;
    s.colour = op.colour;
    s.marker = op.marker;
    s.size_px = op.size_px;
    for (std::size_t k = 0; k < op.speed_rpm.size(); ++k) {
      s.x.push_back(std::fabs(op.speed_rpm[k]));
      s.y.push_back(std::fabs(op.torque_Nm[k]));
      if (std::isfinite(s.x.back())) w_max = std::max(w_max, s.x.back());
      if (std::isfinite(s.y.back())) t_max = std::max(t_max, s.y.back());
    }
    p.points.push_back(std::move(s));
  }
  p.x.max = 1.06 * w_max;
  p.y.max = 1.1 * t_max;
  return p;
}

}  // namespace forcebot::reports
