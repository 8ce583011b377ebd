// Small shared types of the 1 kHz control core (control/core): the gait phase. Feet and axes are the common
// vocabulary of control/common/rig_axes.hpp (Foot, Axis, RigAxis, PerFoot / PerAxis / PerRigAxis).
#pragma once

#include <cstdint>

#include "control/common/rig_axes.hpp"

namespace forcebot::control {

// Gait phase of one foot. The numeric values are the log's r_phase / l_phase column (1 = stance, 0 = swing).
enum class Phase : std::uint8_t { kSwing = 0, kStance = 1 };

inline const char* PhaseName(Phase p) noexcept { return p == Phase::kStance ? "stance" : "swing"; }

}  // namespace forcebot::control
