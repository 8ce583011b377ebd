// The sizing page's torque-speed panel: a motor's envelope (continuous and momentary regions with their limit
// lines) with the operating points over it, built from plain numbers as a reports::Panel (reports/draw/plot.hpp)
// to draw like any other. It lives with the sizing page (its only user) and keeps the drawing kit's namespace.
#pragma once

#include <string>
#include <vector>

#include "reports/draw/plot.hpp"

namespace forcebot::reports {

// A motor's torque-speed envelope, in whatever frame the operating points are (motor shaft or gearbox
// output). Continuous region: rated torque up to rated speed, then a straight line to
// rated_torque_at_max_speed at max speed. Momentary region: momentary torque up to momentary_corner_speed,
// then a straight line to momentary_torque_at_max_speed at max speed. NaN corners: flat (a rectangle).
struct TorqueSpeedEnvelope {
  std::string name;                         // "R88M-1L2K030T x 3:1"
  double rated_torque_Nm = 0;
  double rated_speed_rpm = 0;
  double max_speed_rpm = 0;
  double momentary_torque_Nm = 0;
  double rated_torque_at_max_speed_Nm = kAuto;
  double momentary_corner_speed_rpm = kAuto;   // NaN: rated_speed_rpm
  double momentary_torque_at_max_speed_Nm = kAuto;
};
struct OperatingPoints {
  std::vector<double> speed_rpm, torque_Nm;   // signed; plotted as |speed|, |torque|
  std::string label;
  Colour colour = colours::kBlack;
  Marker marker = Marker::kCircle;
  double size_px = 4.0;
};
// The envelope as two filled regions (momentary light, continuous darker) with their labelled limit
// lines, and the operating points folded into the first quadrant. Axes: speed [rpm], torque [N·m].
Panel TorqueSpeedPanel(const TorqueSpeedEnvelope& envelope, const std::vector<OperatingPoints>& points,
                       const std::string& title);
// Whether (|speed|, |torque|) lies inside the continuous / momentary region.
bool InsideContinuous(const TorqueSpeedEnvelope& envelope, double speed_rpm, double torque_Nm);
bool InsideMomentary(const TorqueSpeedEnvelope& envelope, double speed_rpm, double torque_Nm);

}  // namespace forcebot::reports
