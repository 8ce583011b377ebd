// The rig's one vocabulary for feet and axes, shared by every layer (laws, backends, simulation, logs).
// Rig frame: x forward, z up. Two feet, each on a planar gantry with two actuated axes (x, z): four axes in all.
// Use the enums and the small containers below instead of index arithmetic (no `2 * f + a`, no int foot ids):
//   PerFoot<double> force_z_N;  force_z_N[Foot::kLeft] = ...;
//   PerAxis<double> v_mps;      v_mps[Axis::kZ] = ...;
//   PerRigAxis<int> counts;     counts[{Foot::kRight, Axis::kX}] = ...;   for (Foot f : kFeet) ...
// The numeric values are fixed: Foot::kRight = 0 (log columns r_*), Foot::kLeft = 1 (l_*); Axis::kX = 0, kZ = 1;
// a RigAxis's Ordinal() = 2 * foot + axis is the order in which the four axes are listed (right_x, right_z,
// left_x, left_z) in logs, reports and the fault mask. Everything here is constexpr and allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace forcebot {

enum class Foot : std::uint8_t { kRight = 0, kLeft = 1 };
enum class Axis : std::uint8_t { kX = 0, kZ = 1 };

inline constexpr std::array<Foot, 2> kFeet{Foot::kRight, Foot::kLeft};
inline constexpr std::array<Axis, 2> kAxes{Axis::kX, Axis::kZ};

constexpr std::size_t Index(Foot f) noexcept { return static_cast<std::size_t>(f); }
constexpr std::size_t Index(Axis a) noexcept { return static_cast<std::size_t>(a); }
constexpr Foot OtherFoot(Foot f) noexcept { return f == Foot::kRight ? Foot::kLeft : Foot::kRight; }

constexpr const char* FootName(Foot f) noexcept { return f == Foot::kRight ? "right" : "left"; }
constexpr const char* FootPrefix(Foot f) noexcept { return f == Foot::kRight ? "r" : "l"; }  // log columns
constexpr const char* AxisName(Axis a) noexcept { return a == Axis::kX ? "x" : "z"; }

// One of the four actuated axes.
struct RigAxis {
  Foot foot = Foot::kRight;
  Axis axis = Axis::kX;
  constexpr std::size_t Ordinal() const noexcept { return 2 * Index(foot) + Index(axis); }
  friend constexpr bool operator==(RigAxis a, RigAxis b) noexcept { return a.foot == b.foot && a.axis == b.axis; }
  friend constexpr bool operator!=(RigAxis a, RigAxis b) noexcept { return !(a == b); }
};
inline constexpr std::array<RigAxis, 4> kRigAxes{RigAxis{Foot::kRight, Axis::kX}, RigAxis{Foot::kRight, Axis::kZ},
                                                  RigAxis{Foot::kLeft, Axis::kX}, RigAxis{Foot::kLeft, Axis::kZ}};
// The axis with this ordinal (0..3); ordinals outside are the caller's bug (checked where they come from input).
constexpr RigAxis RigAxisFromOrdinal(std::size_t ordinal) noexcept { return kRigAxes[ordinal & 3u]; }
constexpr const char* RigAxisName(RigAxis a) noexcept {
  constexpr const char* kNames[4] = {"right_x", "right_z", "left_x", "left_z"};
  return kNames[a.Ordinal()];
}

// A value per foot, indexed by Foot. An aggregate: PerFoot<double> v{{1.0, 2.0}} is {right, left}.
template <class T>
struct PerFoot {
  std::array<T, 2> by_foot{};
  constexpr T& operator[](Foot f) noexcept { return by_foot[Index(f)]; }
  constexpr const T& operator[](Foot f) const noexcept { return by_foot[Index(f)]; }
  constexpr T* begin() noexcept { return by_foot.data(); }
  constexpr T* end() noexcept { return by_foot.data() + 2; }
  constexpr const T* begin() const noexcept { return by_foot.data(); }
  constexpr const T* end() const noexcept { return by_foot.data() + 2; }
};

// A value per axis of one foot, indexed by Axis. PerAxis<double> v{{vx, vz}}.
template <class T>
struct PerAxis {
  std::array<T, 2> by_axis{};
  constexpr T& operator[](Axis a) noexcept { return by_axis[Index(a)]; }
  constexpr const T& operator[](Axis a) const noexcept { return by_axis[Index(a)]; }
  constexpr T* begin() noexcept { return by_axis.data(); }
  constexpr T* end() noexcept { return by_axis.data() + 2; }
  constexpr const T* begin() const noexcept { return by_axis.data(); }
  constexpr const T* end() const noexcept { return by_axis.data() + 2; }
};

// A value per actuated axis (four), indexed by RigAxis or by foot then axis: v[{Foot::kLeft, Axis::kZ}] or
// v[Foot::kLeft][Axis::kZ].
template <class T>
struct PerRigAxis {
  PerFoot<PerAxis<T>> by_foot{};
  constexpr T& operator[](RigAxis a) noexcept { return by_foot[a.foot][a.axis]; }
  constexpr const T& operator[](RigAxis a) const noexcept { return by_foot[a.foot][a.axis]; }
  constexpr PerAxis<T>& operator[](Foot f) noexcept { return by_foot[f]; }
  constexpr const PerAxis<T>& operator[](Foot f) const noexcept { return by_foot[f]; }
};

}  // namespace forcebot
