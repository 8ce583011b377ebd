// Velocity-loop identification (see plant_id.hpp for the model, the error, the loss and the checks).
#include "design/fit/plant_id.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include <ceres/ceres.h>

#include "control/common/input_error.hpp"

namespace forcebot::fit {

const char* const kLogAxes[4] = {"r_x", "r_z", "l_x", "l_z"};

AxisColumns ColumnsForAxis(const std::string& axis) {
  if (axis.size() == 3 && (axis[0] == 'r' || axis[0] == 'l') && axis[1] == '_' && (axis[2] == 'x' || axis[2] == 'z')) {
    const std::string foot(1, axis[0]), ax(1, axis[2]);
    return {foot + "_v" + ax + "_mps", foot + "_v" + ax + "_cmd_mps", ax};
  }
  throw InputError("axis '" + axis + "': not one of r_x, r_z, l_x, l_z");
}

std::vector<std::string> ParseAxes(const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&]() {
    std::string a;
    for (char ch : cur)
      if (ch != ' ' && ch != '\t') a += ch;
    cur.clear();
    if (a.empty()) return;
    ColumnsForAxis(a);  // throws naming the bad entry
    if (std::find(out.begin(), out.end(), a) != out.end()) throw InputError("--axes: '" + a + "' given twice");
    out.push_back(a);
  };
  for (char ch : list) {
    if (ch == ',') flush();
    else cur += ch;
  }
  flush();
  if (out.empty()) out.assign(kLogAxes, kLogAxes + 4);
  return out;
}

std::vector<std::string> RequiredPlantColumns(const std::vector<std::string>& axes) {
  std::vector<std::string> cols = {"t_s", "fault"};
  for (const auto& a : axes) {
    const AxisColumns c = ColumnsForAxis(a);
    cols.push_back(c.measured);
    cols.push_back(c.command);
  }
  return cols;
}

namespace {

inline double Scalar(double x) { return x; }
template <typename T, int N>
inline double Scalar(const ceres::Jet<T, N>& j) { return j.a; }

// The data the residual needs: the held command history, the measurements, the segments.
struct Segment {
  std::size_t begin = 0, end = 0;  // [begin, end): every row valid
};
struct FitData {
  std::vector<double> u;  // NaN-free command (held)
  std::vector<double> y;
  std::vector<Segment> segments;
  std::size_t residuals = 0;  // sum (len - 1)
  double dt_s = 0;
  double U(long j) const { return u[static_cast<std::size_t>(std::max(j, 0L))]; }
};

// The recursion of plant_id.hpp over every segment; calls emit(row, y_hat) for each simulated row (not the first
// of a segment, which is the measurement itself).
template <typename T, typename Emit>
void Simulate(const FitData& d, const T& K, const T& tau, const T& delay_s, Emit&& emit) {
  using std::exp;
  using std::floor;
  const T D = delay_s / d.dt_s;
  const double n_d = std::floor(Scalar(D));
  const long n = static_cast<long>(n_d);
  const T f = D - n_d;
  const T a = exp(-d.dt_s / tau);
  const T af = exp(-(1.0 - f) * d.dt_s / tau);
  const T b0 = K * (1.0 - af);
  const T b1 = K * (af - a);
  for (const Segment& s : d.segments) {
    T yh = T(d.y[s.begin]);
    for (std::size_t k = s.begin; k + 1 < s.end; ++k) {
      const long kk = static_cast<long>(k);
      yh = a * yh + b0 * d.U(kk - n) + b1 * d.U(kk - n - 1);
      emit(k + 1, yh);
    }
  }
}

template <typename T>
T HuberTransform(const T& e, double delta) {
  using std::sqrt;
  if (e <= T(delta) && e >= T(-delta)) return e;
  const T ae = e < T(0.0) ? -e : e;
  const T v = sqrt(2.0 * delta * ae - delta * delta);
  return e < T(0.0) ? -v : v;
}

struct OutputErrorResidual {
  const FitData* d;
  double delta;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    std::size_t i = 0;
    Simulate(*d, p[0], p[1], p[2], [&](std::size_t k, const T& yh) { r[i++] = HuberTransform(T(d->y[k]) - yh, delta); });
    return true;
  }
};

std::vector<double> Residuals(const FitData& d, const PlantModel& m) {
  std::vector<double> e;
  e.reserve(d.residuals);
  Simulate(d, m.gain, m.tau_s, m.delay_s, [&](std::size_t k, double yh) { e.push_back(d.y[k] - yh); });
  return e;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  return v[mid];
}

// 1.4826 MAD: the standard deviation of Gaussian residuals, insensitive to outliers.
double RobustScale(const std::vector<double>& e) {
  const double med = Median(e);
  std::vector<double> dev(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) dev[i] = std::fabs(e[i] - med);
  return 1.4826 * Median(dev);
}

// Grid point: K by least squares for fixed (tau, delay) (y_hat is affine in K). Returns the sum of squares.
double GridCost(const FitData& d, double tau_s, double delay_s, const PlantFitOptions& o, double& K_out) {
  const double a = std::exp(-d.dt_s / tau_s);
  // z: unit-gain response from zero; free: a^(k - s) y(s).
  double Szz = 0, Szr = 0, Srr = 0;
  const long n = static_cast<long>(std::floor(delay_s / d.dt_s + 1e-9));
  const double f = delay_s / d.dt_s - static_cast<double>(n);
  const double af = std::exp(-(1.0 - f) * d.dt_s / tau_s);
  const double b0 = 1.0 - af, b1 = af - a;
  for (const Segment& s : d.segments) {
    double z = 0, free = d.y[s.begin];
    for (std::size_t k = s.begin; k + 1 < s.end; ++k) {
      const long kk = static_cast<long>(k);
      z = a * z + b0 * d.U(kk - n) + b1 * d.U(kk - n - 1);
      free *= a;
      const double r = d.y[k + 1] - free;
      Szz += z * z;
      Szr += z * r;
      Srr += r * r;
    }
  }
  double K = Szz > 0 ? Szr / Szz : 1.0;
  K = std::clamp(K, o.gain_min, o.gain_max);
  K_out = K;
  return Srr - 2.0 * K * Szr + K * K * Szz;
}

// printf("%.<sig>g") / ("%.<dec>f" when fixed) without a non-literal format string.
std::string Num(double a, int sig, bool fixed = false) {
  char buf[64];
  if (fixed) std::snprintf(buf, sizeof buf, "%.*f", sig, a);
  else std::snprintf(buf, sizeof buf, "%.*g", sig, a);
  return buf;
}

}  // namespace

std::vector<double> SimulatePlant(const PlantModel& model, const std::vector<double>& u_mps, double y0_mps,
                                  double dt_s) {
  std::vector<double> y(u_mps.size(), y0_mps);
  if (u_mps.empty()) return y;
  FitData d;
  d.u = u_mps;
  d.y = y;
  d.dt_s = dt_s;
  d.segments = {{0, u_mps.size()}};
  Simulate(d, model.gain, model.tau_s, model.delay_s, [&](std::size_t k, double yh) { y[k] = yh; });
  return y;
}

namespace {

void CheckFitInputs(const std::vector<double>& u_mps, const std::vector<double>& y_mps,
                    const std::vector<std::uint8_t>& valid, double dt_s, const PlantFitOptions& o,
                    const std::string& axis) {
  if (u_mps.size() != y_mps.size() || (!valid.empty() && valid.size() != u_mps.size()))
    throw InputError("FitPlant " + axis + ": command, measurement and valid flags differ in length");
  if (!(dt_s > 0)) throw InputError("FitPlant " + axis + ": sample period must be > 0");
  if (!(o.gain_min > 0 && o.gain_min < o.gain_max && o.tau_min_s > 0 && o.tau_min_s < o.tau_max_s &&
        o.delay_min_s >= 0 && o.delay_min_s < o.delay_max_s))
    throw InputError("FitPlant " + axis + ": parameter bounds are empty or invalid");
}

// The data: the command held over its NaN rows, and the segments of valid rows at least min_segment_samples long.
FitData PrepareData(const std::vector<double>& u_mps, const std::vector<double>& y_mps,
                    const std::vector<std::uint8_t>& valid, double dt_s, const PlantFitOptions& o) {
  const std::size_t N = u_mps.size();
  FitData d;
  d.dt_s = dt_s;
  d.y = y_mps;
  d.u.resize(N, 0.0);
  double last = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < N; ++k)
    if (std::isfinite(u_mps[k])) {
      last = u_mps[k];
      break;
    }
  for (std::size_t k = 0; k < N; ++k) {
    if (std::isfinite(u_mps[k])) last = u_mps[k];
    d.u[k] = std::isfinite(last) ? last : 0.0;
  }
  const auto ok = [&](std::size_t i) {
    return std::isfinite(u_mps[i]) && std::isfinite(y_mps[i]) && (valid.empty() || valid[i] != 0);
  };
  std::size_t k = 0;
  while (k < N) {
    if (!ok(k)) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < N && ok(e)) ++e;
    if (e - k >= o.min_segment_samples) {
      d.segments.push_back({k, e});
      d.residuals += e - k - 1;
    }
    k = e;
  }
  return d;
}

// Excitation: the command's spread and where its power sits (command_std_mps, command_rms_frequency_hz).
void MeasureExcitation(const FitData& d, PlantFit& fit) {
  double su = 0, suu = 0, sdu = 0, sdudu = 0;
  std::size_t nu = 0, ndu = 0;
  for (const Segment& s : d.segments)
    for (std::size_t i = s.begin; i < s.end; ++i) {
      su += d.u[i];
      suu += d.u[i] * d.u[i];
      ++nu;
      if (i > s.begin) {
        const double du = (d.u[i] - d.u[i - 1]) / d.dt_s;
        sdu += du;
        sdudu += du * du;
        ++ndu;
      }
    }
  if (nu > 1) fit.command_std_mps = std::sqrt(std::max(0.0, suu / nu - (su / nu) * (su / nu)));
  if (ndu > 1 && fit.command_std_mps > 0) {
    const double sd_du = std::sqrt(std::max(0.0, sdudu / ndu - (sdu / ndu) * (sdu / ndu)));
    fit.command_rms_frequency_hz = sd_du / (2.0 * M_PI * fit.command_std_mps);
  }
}

// Why the data cannot identify the axis before any fit (too few samples, a command that does not move), or "".
std::string DataTooPoor(const PlantFit& fit, const PlantFitOptions& o, const std::string& name, double dt_s) {
  const double dur_s = static_cast<double>(fit.samples_used) * dt_s;
  if (fit.samples_used < o.min_samples)
    return name + ": not identifiable: only " + std::to_string(fit.samples_used) +
           " valid samples in segments of at least " + std::to_string(o.min_segment_samples) + " rows (needs " +
           std::to_string(o.min_samples) + "; rows with NaN or fault != 0 are left out)";
  if (fit.command_std_mps < o.min_command_std_mps)
    return name + ": not identifiable: the command does not excite the axis: std(v_cmd) = " +
           Num(fit.command_std_mps, 4) + " m/s over " + Num(dur_s, 1, true) + " s (needs >= " +
           Num(o.min_command_std_mps, 3) + " m/s); use a log in which this axis moves";
  return "";
}

// The initial delay: the lag L in [0, L_max] maximising the cross-correlation of du and dy.
int CrossCorrelationLag(const FitData& d, long L_max) {
  double best = -std::numeric_limits<double>::infinity();
  int best_L = 1;
  for (long L = 0; L <= L_max; ++L) {
    double c = 0;
    for (const Segment& s : d.segments)
      for (std::size_t i = s.begin + 1; i + static_cast<std::size_t>(L) < s.end; ++i) {
        const double du = d.u[i] - d.u[i - 1];
        const std::size_t j = i + static_cast<std::size_t>(L);
        c += du * (d.y[j] - d.y[j - 1]);
      }
    if (c > best) {
      best = c;
      best_L = static_cast<int>(L);
    }
  }
  return best_L;
}

// The coarse grid over tau (log) x whole-cycle delays n_min..n_max around D0; K by least squares.
PlantModel CoarseGrid(const FitData& d, long D0, long n_min, long n_max, const PlantFitOptions& o) {
  const double dt_s = d.dt_s;
  double best_cost = std::numeric_limits<double>::infinity();
  PlantModel best;
  const int nt = std::max(2, o.tau_grid_points);
  for (int it = 0; it < nt; ++it) {
    const double tau = o.tau_min_s * std::pow(o.tau_max_s / o.tau_min_s, static_cast<double>(it) / (nt - 1));
    // The cross-correlation peak lags the true delay by up to ~tau for a smooth command: search below it.
    const long lo = std::max(n_min, D0 - static_cast<long>(std::ceil(tau / dt_s)) - 3);
    const long hi = std::min(n_max, D0 + 2);
    const long span = std::max(1L, hi - lo);
    const long stride = std::max(1L, span / 12);
    for (long n = lo; n <= hi; n += stride) {
      double K = 1;
      const double c = GridCost(d, tau, static_cast<double>(n) * dt_s, o, K);
      if (c < best_cost) {
        best_cost = c;
        best = {K, tau, static_cast<double>(n) * dt_s};
      }
    }
  }
  best.delay_s = std::clamp(best.delay_s, o.delay_min_s, o.delay_max_s);
  return best;
}

// Refinement from fit.initial: Ceres, output error, Huber, two passes (scale from the previous residuals); then
// the uncertainty, ceres::Covariance scaled by the residual variance. Fills model, cost, delta, iterations, stds.
void Refine(const FitData& d, const PlantFitOptions& o, PlantFit& fit) {
  double p[3] = {fit.initial.gain, fit.initial.tau_s, fit.initial.delay_s};
  ceres::Solver::Summary summary;
  std::unique_ptr<ceres::Problem> problem;
  double delta = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<double> e = Residuals(d, {p[0], p[1], p[2]});
    double rms = 0;
    for (double v : e) rms += v * v;
    rms = std::sqrt(rms / std::max<std::size_t>(1, e.size()));
    // A floor keeps delta > 0 on noise-free data (then the loss is plain least squares over the range).
    delta = std::max(o.huber_k * RobustScale(e), 1e-6 * std::max(rms, 1e-3));
    problem = std::make_unique<ceres::Problem>();
    auto* cost = new ceres::AutoDiffCostFunction<OutputErrorResidual, ceres::DYNAMIC, 3>(
        new OutputErrorResidual{&d, delta}, static_cast<int>(d.residuals));
    problem->AddResidualBlock(cost, nullptr, p);
    problem->SetParameterLowerBound(p, 0, o.gain_min);
    problem->SetParameterUpperBound(p, 0, o.gain_max);
    problem->SetParameterLowerBound(p, 1, o.tau_min_s);
    problem->SetParameterUpperBound(p, 1, o.tau_max_s);
    problem->SetParameterLowerBound(p, 2, o.delay_min_s);
    problem->SetParameterUpperBound(p, 2, o.delay_max_s);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-12;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solve(so, problem.get(), &summary);
    fit.iterations += static_cast<int>(summary.iterations.size());
  }
  fit.fitted = true;
  fit.model = {p[0], p[1], p[2]};
  fit.final_cost = summary.final_cost;
  fit.huber_delta_mps = delta;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{p, p}};
  if (cov.Compute(blocks, problem.get())) {
    double C[9];
    cov.GetCovarianceBlock(p, p, C);
    const double dof = static_cast<double>(std::max<std::size_t>(1, d.residuals - 3));
    const double s2 = 2.0 * summary.final_cost / dof;
    fit.gain_std = std::sqrt(std::max(0.0, C[0] * s2));
    fit.tau_s_std = std::sqrt(std::max(0.0, C[4] * s2));
    fit.delay_s_std = std::sqrt(std::max(0.0, C[8] * s2));
    fit.covariance_ok = std::isfinite(fit.gain_std) && std::isfinite(fit.tau_s_std) && std::isfinite(fit.delay_s_std);
  }
}

// Quality: NRMSE of the simulated output; robust noise scale.
void MeasureQuality(const FitData& d, PlantFit& fit) {
  const std::vector<double> e = Residuals(d, fit.model);
  double see = 0, sy = 0, syy = 0;
  std::size_t m = 0;
  for (const Segment& s : d.segments)
    for (std::size_t i = s.begin + 1; i < s.end; ++i) {
      sy += d.y[i];
      syy += d.y[i] * d.y[i];
      ++m;
    }
  for (double v : e) see += v * v;
  const double var_y = std::max(0.0, syy / m - (sy / m) * (sy / m));
  fit.nrmse = var_y > 0 ? std::sqrt(see / m) / std::sqrt(var_y) : std::numeric_limits<double>::infinity();
  fit.noise_scale_mps = RobustScale(e);
}

// The verdict on a fitted model: identifiable, or why not (rank-deficient covariance, too uncertain, a poor fit).
void Judge(const PlantFitOptions& o, const std::string& name, double dt_s, PlantFit& fit) {
  const std::string excitation = "std(v_cmd) = " + Num(fit.command_std_mps, 3) + " m/s, rms frequency " +
                                 Num(fit.command_rms_frequency_hz, 3) + " Hz";
  const std::string summary_line = "K = " + Num(fit.model.gain, 4) + " +- " + Num(fit.gain_std, 2) +
                                   ", tau = " + Num(fit.model.tau_s * 1e3, 4) + " +- " +
                                   Num(fit.tau_s_std * 1e3, 2) + " ms, delay = " +
                                   Num(fit.model.delay_s * 1e3, 4) + " +- " +
                                   Num(fit.delay_s_std * 1e3, 2) + " ms, nrmse = " + Num(fit.nrmse, 3);
  if (!fit.covariance_ok) {
    fit.message = name + ": not identifiable: the covariance of (gain, tau, delay) is rank-deficient: the command (" +
                  excitation + ") does not separate them; " + summary_line;
    return;
  }
  std::string weak;
  if (fit.gain_std > o.max_relative_gain_std * fit.model.gain)
    weak += " gain_std/gain = " + Num(fit.gain_std / fit.model.gain, 2) + " > " + Num(o.max_relative_gain_std, 2) + ";";
  if (fit.tau_s_std > o.max_relative_tau_std * fit.model.tau_s)
    weak += " tau_s_std/tau_s = " + Num(fit.tau_s_std / fit.model.tau_s, 2) + " > " + Num(o.max_relative_tau_std, 2) + ";";
  const double delay_tol = std::max(o.max_delay_std_cycles * dt_s, 0.25 * fit.model.delay_s);
  if (fit.delay_s_std > delay_tol)
    weak += " delay_s_std = " + Num(fit.delay_s_std * 1e3, 3) + " ms > " + Num(delay_tol * 1e3, 3) + " ms;";
  if (!weak.empty()) {
    weak.pop_back();
    fit.message = name + ": not identifiable: the uncertainty is too large against the values (" + weak.substr(1) +
                  "): the command (" + excitation + ") has too little bandwidth to tell lag, delay and gain apart; " +
                  summary_line;
    return;
  }
  if (!(fit.nrmse <= o.max_nrmse)) {
    fit.message = name + ": not identifiable: the first-order-lag-plus-delay model does not explain the data (nrmse " +
                  Num(fit.nrmse, 3) + " > " + Num(o.max_nrmse, 3) + "); " + summary_line;
    return;
  }
  fit.identifiable = true;
  fit.message = name + ": identified from " + std::to_string(fit.samples_used) + " samples in " +
                std::to_string(fit.segments) + " segment(s) (" + excitation + "): " + summary_line;
}

}  // namespace

PlantFit FitPlant(const std::vector<double>& u_mps, const std::vector<double>& y_mps,
                  const std::vector<std::uint8_t>& valid, double dt_s, const PlantFitOptions& o,
                  const std::string& axis) {
  CheckFitInputs(u_mps, y_mps, valid, dt_s, o, axis);
  PlantFit fit;
  fit.axis = axis;
  fit.dt_s = dt_s;
  const std::string name = axis.empty() ? std::string("axis") : "axis " + axis;
  const FitData d = PrepareData(u_mps, y_mps, valid, dt_s, o);
  fit.segments = d.segments.size();
  fit.samples_used = d.residuals;
  MeasureExcitation(d, fit);
  fit.message = DataTooPoor(fit, o, name, dt_s);
  if (!fit.message.empty()) return fit;
  const long n_max = static_cast<long>(std::ceil(o.delay_max_s / dt_s));
  const long n_min = static_cast<long>(std::ceil(o.delay_min_s / dt_s - 1e-9));
  fit.crosscorr_lag_cycles = CrossCorrelationLag(d, n_max + 12);
  const long D0 = std::clamp(static_cast<long>(fit.crosscorr_lag_cycles) - 1, n_min, n_max);
  fit.initial = CoarseGrid(d, D0, n_min, n_max, o);
  Refine(d, o, fit);
  MeasureQuality(d, fit);
  Judge(o, name, dt_s, fit);
  return fit;
}

PlantFit FitPlantAxis(const runtime::RigLogTable& log, const std::string& axis, const PlantFitOptions& options) {
  const AxisColumns c = ColumnsForAxis(axis);
  const std::vector<double>& u = log.Column(c.command);
  const std::vector<double>& y = log.Column(c.measured);
  std::vector<std::uint8_t> valid(log.rows, 1);
  if (options.exclude_faults && log.Has("fault")) {
    const std::vector<double>& fault = log.Column("fault");
    for (std::size_t i = 0; i < log.rows; ++i) valid[i] = (fault[i] == 0.0) ? 1 : 0;
  }
  PlantFit fit = FitPlant(u, y, valid, log.dt_s, options, axis);
  return fit;
}

}  // namespace forcebot::fit
