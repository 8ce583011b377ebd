// JSON views of the sizing results, in the key names of sizing.json (README.md, `forcebot size` outputs). Offline.
// Infinite values (no limit, zero demand headroom) are written as null by nlohmann::json.
#pragma once

#include <nlohmann/json.hpp>

#include "design/sizing/catalog.hpp"
#include "design/sizing/sizing.hpp"

namespace forcebot::sizing {

// {peak_force_N, peak_speed_mps, ..., inertia_ratio, rms_basis}
nlohmann::json ToJson(const AxisFigures& f);
// {rule, description, demand, limit, margin, utilisation, passes, unit, foot}
nlohmann::json ToJson(const RuleCheck& r);
// {axis, motor, gearbox, gear_ratio, passes, reasons, rank, min_margin, <AxisFigures keys>, checks, per_foot}
nlohmann::json ToJson(const Candidate& c);
// {peak_torque, rms_torque, speed, inertia_ratio, workspace_m, convention}
nlohmann::json ToJson(const Margins& m);
// An assumption entry: {name, value, unit, source, verified} (name = file + ": " + key).
nlohmann::json ToJson(const Quantity& q);

}  // namespace forcebot::sizing
