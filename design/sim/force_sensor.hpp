// The force/torque sensor under one simulated platform, sampled once per control cycle: the true force the
// rubber layer puts on the sensor (from the plant, rig axes, N) -> + Gaussian noise (seeded) -> quantisation
// -> a delay line of latency_cycles readings -> the ForceReading the runtime sees (stamp = when the sample
// was taken, seq + 1 per sample). Fault injection: frozen (no new readings: seq and stamp stop), NaN.
// Rate: one Sample per control cycle. No allocation after construction, no exceptions.
//
//   y(k) = q round((f(k) + sigma n(k)) / q)   (q = 0: no quantisation; n ~ N(0, 1), independent per channel)
//   reading(k) = y(k - L),  stamp(k) = t(k - L),  L = latency_cycles
// Only the sagittal forces fx, fz carry the plant's force; fy gets noise only; torques are 0 (not modelled).
// The rubber layer's stiffness and damping are in the plant (sim_rig.hpp), not here: this is the electronics.
#pragma once

#include <cstdint>
#include <vector>

#include "control/runtime/rig_backend.hpp"

namespace forcebot::sim {

// Small reproducible Gaussian source: xoshiro256** seeded by splitmix64, Box-Muller (both values used).
// Same seed -> same sequence on every platform and standard library (std::normal_distribution is not).
class GaussianRng {
 public:
  explicit GaussianRng(std::uint64_t seed = 1) { Seed(seed); }
  void Seed(std::uint64_t seed);
  double Uniform01();   // (0, 1)
  double Normal();      // N(0, 1)

 private:
  std::uint64_t s_[4] = {0, 0, 0, 0};
  double spare_ = 0;
  bool has_spare_ = false;
};

enum class SensorFault { kNone, kFrozen, kNaN };

struct SensorParams {
  double noise_N = 0;        // standard deviation per channel
  double quantisation_N = 0; // 0: none
  int latency_cycles = 0;    // >= 0
};

class ForceSensorSim {
 public:
  ForceSensorSim(const SensorParams& params, std::uint64_t seed);

  // Fills the delay line with readings of a constant force taken before t_s (as if the sensor had been
  // streaming before the loop started): seq 1 .. L+1; the first Sample(t_s) returns seq 2 (stamp t_s - L T).
  void Prime(double t_s, double period_s, double fx_N, double fz_N) noexcept;
  // Restarts the noise sequence (a new run with the same seed reproduces the old one).
  void Reseed(std::uint64_t seed) noexcept { rng_.Seed(seed); }
  // Takes the sample of time t_s (true force on the platform, rig axes) and returns the reading the host
  // holds at t_s (the sample of L cycles ago, unless a fault says otherwise).
  const runtime::ForceReading& Sample(double t_s, double fx_N, double fz_N) noexcept;
  const runtime::ForceReading& last() const { return out_; }

  void SetFault(SensorFault fault) noexcept { fault_ = fault; }
  SensorFault fault() const { return fault_; }
  void SetStatus(std::uint32_t status) noexcept { status_ = status; }  // non-zero: the reading's health is a fault
  const SensorParams& params() const { return params_; }

 private:
  double Measure(double f_N) noexcept;

  SensorParams params_;
  GaussianRng rng_;
  std::vector<runtime::ForceReading> ring_;  // size L + 1
  std::size_t head_ = 0;                     // slot of the newest sample
  std::uint32_t seq_ = 0;
  runtime::ForceReading out_;
  SensorFault fault_ = SensorFault::kNone;
  std::uint32_t status_ = 0;
};

}  // namespace forcebot::sim
