// JSON views of the sizing results (see sizing_json.hpp). Offline.
#include "design/sizing/sizing_json.hpp"

namespace forcebot::sizing {

nlohmann::json ToJson(const AxisFigures& f) {
  return {{"peak_force_N", f.peak_force_N},
          {"peak_speed_mps", f.peak_speed_mps},
          {"peak_accel_mps2", f.peak_accel_mps2},
          {"peak_out_torque_Nm", f.peak_out_torque_Nm},
          {"rms_out_torque_Nm", f.rms_out_torque_Nm},
          {"peak_out_speed_rpm", f.peak_out_speed_rpm},
          {"peak_motor_torque_Nm", f.peak_motor_torque_Nm},
          {"rms_motor_torque_Nm", f.rms_motor_torque_Nm},
          {"peak_motor_speed_rpm", f.peak_motor_speed_rpm},
          {"inertia_ratio", f.inertia_ratio},
          {"stage_force_N", f.stage_force_N},
          {"stage_force_limit_N", f.stage_force_limit_N},
          {"stage_torque_Nm", f.stage_torque_Nm},
          {"stage_torque_limit_Nm", f.stage_torque_limit_Nm},
          {"rms_basis", f.rms_basis}};
}

nlohmann::json ToJson(const RuleCheck& r) {
  return {{"rule", r.rule},     {"description", r.description}, {"demand", r.demand},
          {"limit", r.limit},   {"margin", r.margin},           {"utilisation", r.utilisation},
          {"passes", r.passes}, {"unit", r.unit},               {"foot", r.foot}};
}

nlohmann::json ToJson(const Candidate& c) {
  nlohmann::json j = {{"axis", c.axis},       {"motor", c.motor},           {"gearbox", c.gearbox},
                      {"gear_ratio", c.gear_ratio}, {"passes", c.passes},   {"reasons", c.reasons},
                      {"rank", c.rank},       {"min_margin", c.min_margin}};
  j.update(ToJson(c.figures));
  j["checks"] = nlohmann::json::array();
  for (const RuleCheck& r : c.checks) j["checks"].push_back(ToJson(r));
  j["per_foot"] = nlohmann::json::array();
  for (const AxisFigures& f : c.per_foot) j["per_foot"].push_back(ToJson(f));
  return j;
}

nlohmann::json ToJson(const Margins& m) {
  return {{"peak_torque", m.peak_torque},
          {"rms_torque", m.rms_torque},
          {"speed", m.speed},
          {"inertia_ratio", m.inertia_ratio},
          {"accel", m.accel},
          {"workspace_m", m.workspace_m},
          {"convention", "a rule passes iff demand * (1 + margin) <= limit; workspace: range + 2 workspace_m <= travel"}};
}

nlohmann::json ToJson(const Quantity& q) {
  return {{"name", q.file + ": " + q.key}, {"value", q.value}, {"unit", q.unit}, {"source", q.source}, {"verified", q.verified}};
}

}  // namespace forcebot::sizing
