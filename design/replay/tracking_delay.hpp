// The tracking delay: how far a measured velocity lags its command (the paper's section 6, "tracking delay ranges
// from 6 ms to 20 ms"). One estimate for every page that shows it: the replay report (per foot and axis) and the
// paper comparison of `forcebot validate` and the replay report (right foot, both axes together).
//
// For each segment [begin, end) of samples and each lag L = 0 .. max_lag, the normalised cross-correlation over
// the channels ch (one axis, or several taken together)
//   rho(L) = sum_ch sum_k (c_k - c̄)(m_{k+L} - m̄) / sqrt(sum_ch sum_k (c_k - c̄)^2 · sum_ch sum_k (m_{k+L} - m̄)^2)
// with k and k+L in the segment, means per channel and lag, is maximised over L, refined by a parabola through the
// neighbouring lags (the delay is not a whole number of cycles). The pooled estimate maximises the sums of all
// segments together. A correlation peak, not the least-squares lag: it is blind to a gain or an offset between
// command and response, and resolves a fraction of a cycle. Segments shorter than 4 max_lag, or whose command
// barely moves (RMS over the channels of its standard deviation < min_std), are skipped.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace forcebot::replay {

using SampleSegments = std::vector<std::pair<std::size_t, std::size_t>>;  // [begin, end) sample ranges

// One command and the response measured to it, sample for sample (same length).
struct DelayChannel {
  const std::vector<double>& command;
  const std::vector<double>& measured;
};

struct DelayEstimate {
  double pooled_ms = 0;               // NaN when no segment qualified
  double pooled_correlation = 0;
  std::vector<double> segment_ms;     // one per qualifying segment
  double min_ms = 0, median_ms = 0, max_ms = 0;  // over segment_ms (NaN when empty)
  std::size_t segments = 0;
};

// Throws forcebot::InputError when a channel's series differ in length or dt_s / max_lag_s are not positive.
DelayEstimate EstimateDelay(const std::vector<DelayChannel>& channels, const SampleSegments& segments, double dt_s,
                            double max_lag_s = 0.15, double min_std = 0.02);
// One channel.
DelayEstimate EstimateDelay(const std::vector<double>& command, const std::vector<double>& measured,
                            const SampleSegments& segments, double dt_s, double max_lag_s = 0.15,
                            double min_std = 0.02);

// Maximal runs of samples where flag is true and no change of flag lies within window samples: the "swing,
// outside transitions" segments of the tracking figures (flag = swing).
SampleSegments SegmentsAwayFromChanges(const std::vector<bool>& flag, std::size_t window);

}  // namespace forcebot::replay
