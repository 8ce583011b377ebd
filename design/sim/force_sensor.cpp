// Simulated force/torque sensor electronics: noise, quantisation, latency, stamps, faults (force_sensor.hpp).
// One Sample per control cycle; N, s.
#include "design/sim/force_sensor.hpp"

#include <cmath>
#include <limits>

namespace forcebot::sim {

namespace {

std::uint64_t SplitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

constexpr double kTwoPi = 6.28318530717958647692;

}  // namespace

void GaussianRng::Seed(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (std::uint64_t& w : s_) w = SplitMix64(x);
  has_spare_ = false;
}

// xoshiro256**: next 64 bits; the top 53 give a double in (0, 1) (0 excluded by the half-step offset).
double GaussianRng::Uniform01() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return (static_cast<double>(result >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

// Box-Muller: (u1, u2) -> sqrt(-2 ln u1) (cos 2 pi u2, sin 2 pi u2); the sine half is kept for the next call.
double GaussianRng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(Uniform01()));
  const double a = kTwoPi * Uniform01();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

ForceSensorSim::ForceSensorSim(const SensorParams& params, std::uint64_t seed)
    : params_(params), rng_(seed), ring_(static_cast<std::size_t>(params.latency_cycles < 0 ? 0 : params.latency_cycles) + 1) {}

double ForceSensorSim::Measure(double f_N) noexcept {
  double y = f_N + (params_.noise_N > 0 ? params_.noise_N * rng_.Normal() : 0.0);
  if (params_.quantisation_N > 0) y = params_.quantisation_N * std::round(y / params_.quantisation_N);
  return y;
}

void ForceSensorSim::Prime(double t_s, double period_s, double fx_N, double fz_N) noexcept {
  const std::size_t n = ring_.size();
  seq_ = 0;
  // Slots hold the samples of t - (n-1) T ... t - T (oldest first); the newest (head) is the one of t - T,
  // so the first Sample(t) pushes the sample of t and returns the one of t - L T.
  for (std::size_t i = 0; i < n; ++i) {
    runtime::ForceReading& r = ring_[i];
    r = runtime::ForceReading{};
    r.fx_N = Measure(fx_N);
    r.fy_N = Measure(0.0);
    r.fz_N = Measure(fz_N);
    r.stamp_s = t_s - static_cast<double>(n - i) * period_s;
    r.seq = ++seq_;
    r.valid = true;
  }
  head_ = n - 1;
  out_ = ring_[0];
}

const runtime::ForceReading& ForceSensorSim::Sample(double t_s, double fx_N, double fz_N) noexcept {
  const std::size_t n = ring_.size();
  head_ = (head_ + 1) % n;
  runtime::ForceReading& r = ring_[head_];
  r = runtime::ForceReading{};
  r.fx_N = Measure(fx_N);
  r.fy_N = Measure(0.0);
  r.fz_N = Measure(fz_N);
  r.stamp_s = t_s;
  r.seq = ++seq_;
  r.status = status_;
  // The simulated sensor knows no status bits: any status it is given is its own fault report.
  if (status_ != 0) r.health = {HealthLevel::kFault, static_cast<std::uint16_t>(status_), "sim_sensor_status"};
  r.valid = true;
  if (fault_ == SensorFault::kFrozen) return out_;  // the host keeps the last reading it got
  out_ = ring_[(head_ + 1) % n];                     // oldest slot = the sample of L cycles ago
  if (fault_ == SensorFault::kNaN) {
    out_.fx_N = out_.fy_N = out_.fz_N = std::numeric_limits<double>::quiet_NaN();
  }
  return out_;
}

}  // namespace forcebot::sim
