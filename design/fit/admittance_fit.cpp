// Admittance gain fitting (see admittance_fit.hpp for the cost, constraints and search).
#include "design/fit/admittance_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include <ceres/ceres.h>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"

namespace forcebot::fit {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double a, int sig) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", sig, a);
  return buf;
}

control::Discretisation ParseDiscretisation(const std::string& s, const std::string& key) {
  if (s == "zoh") return control::Discretisation::kZoh;
  if (s == "backward_euler") return control::Discretisation::kBackwardEuler;
  if (s == "forward_euler") return control::Discretisation::kForwardEuler;
  throw InputError(key + " = '" + s + "': not one of zoh, backward_euler, forward_euler");
}

std::vector<double> LogSpace(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo * std::pow(hi / lo, n == 1 ? 0.0 : double(i) / (n - 1));
  return v;
}

}  // namespace

UserBox UserBoxFromProfile(const profile::RigProfile& p) {
  UserBox b;
  b.k_min_N_per_m = p.user.leg_stiffness_min_N_per_m;
  b.k_max_N_per_m = p.user.leg_stiffness_max_N_per_m;
  b.c_min_Ns_per_m = p.user.leg_damping_min_Ns_per_m;
  b.c_max_Ns_per_m = p.user.leg_damping_max_Ns_per_m;
  b.k_nominal_N_per_m = p.user.leg_stiffness_N_per_m;
  b.c_nominal_Ns_per_m = p.user.leg_damping_Ns_per_m;
  return b;
}

control::AdmittanceParams ToAdmittanceParams(const GainSet& g, control::Discretisation d) {
  control::AdmittanceParams p;
  p.mass_kg = g.mass_kg;
  p.damping_Ns_per_m = g.damping_Ns_per_m;
  p.transition_mass_kg = g.transition_mass_kg;
  p.transition_damping_Ns_per_m = g.transition_damping_Ns_per_m;
  p.transition_window_s = g.transition_window_s;
  p.discretisation = d;
  return p;
}

// --- LinearAxisModel -------------------------------------------------------------------------------------------

LinearAxisModel::LinearAxisModel(const AxisLoopParams& nominal, const UserBox& box, const SwingReference& reference,
                                 control::Discretisation discretisation, double transition_window_s,
                                 double gain_margin_check_dB)
    : nominal_(nominal), box_(box), reference_(ResampleReference(reference, nominal.period_s)),
      disc_(discretisation), window_s_(transition_window_s), gm_check_dB_(gain_margin_check_dB) {
  if (!(box.k_min_N_per_m > 0 && box.k_min_N_per_m <= box.k_max_N_per_m && box.c_min_Ns_per_m >= 0 &&
        box.c_min_Ns_per_m <= box.c_max_Ns_per_m))
    throw InputError("user box: need 0 < leg_stiffness_min <= leg_stiffness_max and 0 <= leg_damping_min <= "
                     "leg_damping_max (user.leg_*)");
  AxisLoopParams p = nominal_;
  p.leg_stiffness_N_per_m = box.k_nominal_N_per_m;
  p.leg_damping_Ns_per_m = box.c_nominal_Ns_per_m;
  nominal_ = p;
  nominal_plant_ = DiscretiseAxis(nominal_);
  nominal_user_ = MakeUser(box.k_nominal_N_per_m, box.c_nominal_Ns_per_m);
  for (double k : {box.k_min_N_per_m, box.k_max_N_per_m})
    for (double c : {box.c_min_Ns_per_m, box.c_max_Ns_per_m}) corners_.push_back(MakeUser(k, c));
}

LinearAxisModel::UserPlant LinearAxisModel::MakeUser(double k, double c) const {
  UserPlant u;
  u.k = k;
  u.c = c;
  AxisLoopParams p = nominal_;
  p.leg_stiffness_N_per_m = k;
  p.leg_damping_Ns_per_m = c;
  u.exact = DiscretiseAxis(p, false);
  u.fractional = u.exact.f > 0;
  u.whole = u.fractional ? DiscretiseAxis(p, true) : u.exact;
  return u;
}

void LinearAxisModel::Check(const UserPlant& u, const GainSet& g, bool margins, StabilityReport& r) const {
  const double T = nominal_.period_s;
  std::vector<AdmittanceCoefficients> sets = {CoefficientsOf(g.mass_kg, g.damping_Ns_per_m, disc_, T)};
  if (g.transition_window_s > 0 && g.transition_mass_kg > 0)
    sets.push_back(CoefficientsOf(g.transition_mass_kg, g.transition_damping_Ns_per_m, disc_, T));
  const double gain_up = std::pow(10.0, gm_check_dB_ / 20.0);
  for (const AdmittanceCoefficients& a : sets) {
    const LoopStability e = AnalyseLoop(u.exact, a, margins);
    const LoopStability w = u.fractional ? AnalyseLoop(u.whole, a, false) : e;
    AdmittanceCoefficients up = a;
    up.beta *= gain_up;
    const double mg_e = AnalyseLoop(u.exact, up, false).margin;
    const double mg = u.fractional ? std::min(mg_e, AnalyseLoop(u.whole, up, false).margin) : mg_e;
    r.margin_at_gain_margin = std::min(r.margin_at_gain_margin, mg);
    const double m = std::min(e.margin, w.margin);
    const double z = std::min(e.min_damping_ratio, w.min_damping_ratio);
    // The worst user: the least stable while any is unstable, else the least damped.
    const bool worse = r.checks == 0 || (m < 0 || r.stability_margin < 0 ? m < r.stability_margin
                                                                                 : z < r.min_damping_ratio);
    if (worse) {
      r.worst_k_N_per_m = u.k;
      r.worst_c_Ns_per_m = u.c;
      r.worst_pole_hz = e.margin <= w.margin ? e.worst_pole_hz : w.worst_pole_hz;
    }
    r.margin_exact_delay = std::min(r.margin_exact_delay, e.margin);
    r.margin_whole_cycle_delay = std::min(r.margin_whole_cycle_delay, w.margin);
    r.stability_margin = std::min(r.stability_margin, m);
    r.min_damping_ratio = std::min(r.min_damping_ratio, z);
    if (margins) {
      r.gain_margin_dB = std::min(r.gain_margin_dB, e.gain_margin_dB);
      r.phase_margin_deg = std::min(r.phase_margin_deg, e.phase_margin_deg);
    }
    ++r.checks;
  }
}

StabilityReport LinearAxisModel::Stability(const GainSet& g, Users users, bool margins, int grid_n) const {
  StabilityReport r;
  r.stability_margin = r.margin_exact_delay = r.margin_whole_cycle_delay = r.margin_at_gain_margin = kInf;
  r.min_damping_ratio = kInf;
  r.gain_margin_dB = r.phase_margin_deg = margins ? kInf : 0.0;
  switch (users) {
    case Users::kNominal:
      Check(nominal_user_, g, margins, r);
      break;
    case Users::kCorners:
      for (const UserPlant& u : corners_) Check(u, g, margins, r);
      if (margins) {  // the gain / phase margins of the nominal user too (it is the one the effort is for)
        StabilityReport n = r;
        Check(nominal_user_, g, true, n);
        r.gain_margin_dB = n.gain_margin_dB;
        r.phase_margin_deg = n.phase_margin_deg;
      }
      break;
    case Users::kGrid: {
      const std::vector<double> ks = LogSpace(box_.k_min_N_per_m, box_.k_max_N_per_m, grid_n);
      const std::vector<double> cs =
          box_.c_min_Ns_per_m > 0 ? LogSpace(box_.c_min_Ns_per_m, box_.c_max_Ns_per_m, grid_n)
                                  : std::vector<double>{box_.c_min_Ns_per_m, box_.c_max_Ns_per_m};
      for (double k : ks)
        for (double c : cs) Check(MakeUser(k, c), g, margins, r);
      break;
    }
  }
  if (r.min_damping_ratio == kInf) r.min_damping_ratio = 1.0;
  r.stable = r.stability_margin > 0;
  return r;
}

EffortResult LinearAxisModel::Effort(const GainSet& g) const {
  EffortResult e;
  const SwingForces<double> f = SimulateSwing(nominal_plant_, reference_, ToAdmittanceParams(g, disc_), window_s_);
  e.swing_force_rms_N = f.rms_N;
  e.swing_force_peak_N = f.peak_N;
  e.transition_force_peak_N = f.transition_peak_N;
  e.transition_force_rms_N = f.transition_rms_N;
  e.transition_peak_time_s = f.transition_peak_time_s;
  e.ok = std::isfinite(f.rms_N);
  if (!e.ok) e.note = "the swing simulation diverged";
  return e;
}

std::vector<double> LinearAxisModel::CornerEfforts(const GainSet& g) const {
  std::vector<double> out;
  for (const UserPlant& u : corners_)
    out.push_back(SimulateSwing(u.exact, reference_, ToAdmittanceParams(g, disc_), window_s_).rms_N);
  return out;
}

EffortEvaluator LinearAxisModel::AsEvaluator() const {
  return [this](const GainSet& g) { return Effort(g); };
}

// --- The fit ---------------------------------------------------------------------------------------------------

namespace {

struct Requirements {
  double margin = 0, zeta = 0;
  bool gain_margin = true;  // margin_at_gain_margin > 0
  control::Discretisation disc = control::Discretisation::kZoh;
  double period_s = 0.001;
};

// Forward Euler: c T / m <= 1 for both gain sets (stable below 2, rings above 1). ZOH, backward Euler: none.
bool WithinBound(const GainSet& g, const Requirements& q) {
  if (q.disc != control::Discretisation::kForwardEuler) return true;
  if (g.damping_Ns_per_m * q.period_s / g.mass_kg > 1.0) return false;
  if (g.transition_window_s > 0 && g.transition_mass_kg > 0 &&
      g.transition_damping_Ns_per_m * q.period_s / g.transition_mass_kg > 1.0)
    return false;
  return true;
}

bool Meets(const StabilityReport& s, const GainSet& g, const Requirements& q) {
  return s.stability_margin >= q.margin && s.min_damping_ratio >= q.zeta &&
         (!q.gain_margin || s.margin_at_gain_margin > 0) && WithinBound(g, q);
}

double Violation(const StabilityReport& s, const GainSet& g, const Requirements& q) {
  double v = std::max(0.0, q.margin - s.stability_margin) / std::max(q.margin, 1e-6) +
             std::max(0.0, q.zeta - s.min_damping_ratio) / std::max(q.zeta, 1e-3);
  if (q.gain_margin) v += std::max(0.0, 1e-4 - s.margin_at_gain_margin) / 1e-3;
  if (q.disc == control::Discretisation::kForwardEuler)
    v += std::max(0.0, g.damping_Ns_per_m * q.period_s / g.mass_kg - 1.0);
  return v;
}

GainSet WithGains(const GainSet& base, double m, double c) {
  GainSet g = base;
  g.mass_kg = m;
  g.damping_Ns_per_m = c;
  return g;
}

// Effort residuals through the controller's law under ceres::Jet: F(k) / sqrt(N).
struct EffortResidualAD {
  const LinearAxisModel* model;
  GainSet base;
  std::size_t n;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    using std::exp;
    std::vector<T> F;
    model->SwingForcesOf(exp(p[0]), exp(p[1]), base, F);
    if (F.size() != n) return false;
    const double s = 1.0 / std::sqrt(static_cast<double>(n));
    for (std::size_t i = 0; i < n; ++i) r[i] = F[i] * s;
    return true;
  }
};

// A pluggable evaluator's effort (numeric derivative).
struct EffortResidualNumeric {
  const EffortEvaluator* eval;
  GainSet base;
  bool operator()(const double* p, double* r) const {
    const EffortResult e = (*eval)(WithGains(base, std::exp(p[0]), std::exp(p[1])));
    if (!e.ok || !std::isfinite(e.swing_force_rms_N)) return false;
    r[0] = e.swing_force_rms_N;
    return true;
  }
};

struct PenaltyResidual {
  const LinearAxisModel* model;
  GainSet base;
  Requirements q;
  double weight;
  bool operator()(const double* p, double* r) const {
    const GainSet g = WithGains(base, std::exp(p[0]), std::exp(p[1]));
    r[0] = weight * Violation(model->Stability(g), g, q);
    return true;
  }
};

struct SearchResult {
  bool feasible = false;
  GainSet best;
  double best_rms = kInf;
  bool refined = false;
  int iterations = 0;
  std::string method;
};

// Counts evaluations; a failed or non-finite evaluation costs infinitely much (never chosen).
class CountedEffort {
 public:
  explicit CountedEffort(EffortEvaluator eval) : eval_(std::move(eval)) {}
  EffortResult operator()(const GainSet& g) {
    ++evaluations_;
    EffortResult e = eval_(g);
    if (!e.ok || !std::isfinite(e.swing_force_rms_N)) e.swing_force_rms_N = kInf;
    return e;
  }
  const EffortEvaluator& evaluator() const { return eval_; }
  int evaluations() const { return evaluations_; }

 private:
  EffortEvaluator eval_;
  int evaluations_ = 0;
};

void CheckFitInputs(const profile::RigProfile& profile, char axis, const AdmittanceFitOptions& o) {
  if (axis != 'x' && axis != 'z') throw InputError(std::string("admittance fit: axis '") + axis + "': not x or z");
  const std::vector<profile::Problem> problems = profile::ValidateProfile(profile);
  if (!problems.empty())
    throw InputError("admittance fit: the profile has problems:\n" + profile::FormatProblems(problems, "profile"));
  if (!(o.mass_min_kg > 0 && o.mass_min_kg < o.mass_max_kg && o.damping_min_Ns_per_m > 0 &&
        o.damping_min_Ns_per_m < o.damping_max_Ns_per_m && o.mass_points >= 3 && o.damping_points >= 3))
    throw InputError("admittance fit: the (m_v, c_v) grid is empty (need 0 < min < max and >= 3 points each)");
}

// Where the admittance takes over in the reference, and by which rule (AxisAdmittanceFit::toe_off_note).
std::string ToeOffNote(const profile::RigProfile& profile, char axis, bool shared, std::size_t used,
                       std::size_t ref_toe_off, double T) {
  const auto& w = profile.walking;
  return "admittance from " + Num(used * T * 1e3, 4) + " ms into the reference (" +
         (used < ref_toe_off ? "the controller's lift rule: the z force held " + Num(w.swing_lift_force_N, 3) +
                                   " N for " + Num(w.debounce_s * 1e3, 3) + " ms, " +
                                   Num((ref_toe_off - used) * T * 1e3, 4) + " ms before the reference's toe-off"
                             : std::string("the reference's own toe-off; the lift force did not reach ") +
                                   Num(w.swing_lift_force_N, 3) + " N before it") +
         (axis == 'x' && !shared ? "; x and z references differ in time base: lift rule not applied to x" : "") + ")";
}

// The swing reference of this axis at the model's period (the options' or a synthetic swing), its toe-off moved
// to the controller's lift rule when that comes first (options.controller_toe_off); sets r.toe_off_note.
SwingReference AxisReference(const profile::RigProfile& profile, char axis, const AdmittanceFitOptions& o,
                             AxisAdmittanceFit& r) {
  const double T = r.model.period_s;
  SwingReference refs[2];  // x, z at the model's period
  for (int i = 0; i < 2; ++i) {
    const char ax = i == 0 ? 'x' : 'z';
    refs[i] = ax == 'z' ? o.reference_z : o.reference_x;
    if (refs[i].v_ref_mps.empty()) {
      SwingShape shape = o.swing;
      if (shape.walk_speed_mps < 0) shape.walk_speed_mps = profile.walking.speed_mps;
      refs[i] = SyntheticSwing(shape, ax, T);
    }
    refs[i] = ResampleReference(refs[i], T);
  }
  SwingReference& mine = refs[axis == 'z' ? 1 : 0];
  const std::size_t ref_toe_off = mine.toe_off_index;
  if (!o.controller_toe_off) {
    r.toe_off_note = "admittance from the reference's own toe-off (" + Num(ref_toe_off * T * 1e3, 4) + " ms)";
    return mine;
  }
  AxisLoopParams zp = AxisLoopFromProfile(profile, 'z', o.foot_plate_mass_kg);
  zp.leg_stiffness_N_per_m = r.box.k_nominal_N_per_m;
  zp.leg_damping_Ns_per_m = r.box.c_nominal_Ns_per_m;
  const std::size_t lift =
      LiftOffIndex(DiscretiseAxis(zp), refs[1], profile.walking.swing_lift_force_N, profile.walking.debounce_s);
  const bool shared =
      refs[0].v_ref_mps.size() == refs[1].v_ref_mps.size() && refs[0].toe_off_index == refs[1].toe_off_index;
  if (axis == 'z' || shared) mine.toe_off_index = lift;
  r.toe_off_note = ToeOffNote(profile, axis, shared, mine.toe_off_index, ref_toe_off, T);
  return mine;
}

// The requirements: the options' levels, raised to the paper's own values on this model with at_least_paper.
Requirements RequirementsFor(const AdmittanceFitOptions& o, control::Discretisation disc, double T,
                             AxisAdmittanceFit& r) {
  Requirements q;
  q.disc = disc;
  q.period_s = T;
  q.margin = o.required_margin;
  q.zeta = o.required_damping_ratio;
  q.gain_margin = o.required_gain_margin_dB > 0;
  r.required_gain_margin_dB = std::max(0.0, o.required_gain_margin_dB);
  if (o.at_least_paper) {
    q.margin = std::max(q.margin, r.paper_stability.stability_margin);
    q.zeta = std::max(q.zeta, r.paper_stability.min_damping_ratio);
  }
  r.required_margin = q.margin;
  r.required_damping_ratio = q.zeta;
  return q;
}

// The heat map over the log grid, with the nominal user's stability per cell (for the single-user comparison);
// returns the cheapest feasible cell (H.mass_kg.size() * H.damping_Ns_per_m.size(): none).
std::size_t FillGrid(const LinearAxisModel& model, CountedEffort& effort, const Requirements& q,
                     const AdmittanceFitOptions& o, Heatmap& H, std::vector<StabilityReport>& nominal_st) {
  H.mass_kg = LogSpace(o.mass_min_kg, o.mass_max_kg, o.mass_points);
  H.damping_Ns_per_m = LogSpace(o.damping_min_Ns_per_m, o.damping_max_Ns_per_m, o.damping_points);
  const std::size_t nm = H.mass_kg.size(), nc = H.damping_Ns_per_m.size();
  H.swing_force_rms_N.assign(nm * nc, 0);
  H.stability_margin.assign(nm * nc, 0);
  H.min_damping_ratio.assign(nm * nc, 0);
  H.feasible.assign(nm * nc, 0);
  nominal_st.assign(nm * nc, StabilityReport{});
  std::size_t best_i = nm * nc;
  for (std::size_t ic = 0; ic < nc; ++ic)
    for (std::size_t im = 0; im < nm; ++im) {
      const std::size_t i = ic * nm + im;
      const GainSet g = WithGains(GainSet{}, H.mass_kg[im], H.damping_Ns_per_m[ic]);
      const StabilityReport s = model.Stability(g);
      H.swing_force_rms_N[i] = effort(g).swing_force_rms_N;
      H.stability_margin[i] = s.stability_margin;
      H.min_damping_ratio[i] = s.min_damping_ratio;
      H.feasible[i] = Meets(s, g, q);
      if (o.nominal_user_comparison) nominal_st[i] = model.Stability(g, LinearAxisModel::Users::kNominal);
      if (H.feasible[i] && (best_i == nm * nc || H.swing_force_rms_N[i] < H.swing_force_rms_N[best_i])) best_i = i;
    }
  return best_i;
}

// The search's start: the cheapest feasible grid cell, or the paper's point when it is feasible and cheaper.
SearchResult StartingPoint(const Heatmap& H, std::size_t best_i, const AxisAdmittanceFit& r, const Requirements& q) {
  const std::size_t nm = H.mass_kg.size(), nc = H.damping_Ns_per_m.size();
  SearchResult sr;
  if (best_i < nm * nc) {
    sr.feasible = true;
    sr.best = WithGains(GainSet{}, H.mass_kg[best_i % nm], H.damping_Ns_per_m[best_i / nm]);
    sr.best_rms = H.swing_force_rms_N[best_i];
    sr.method = "grid " + std::to_string(nm) + " x " + std::to_string(nc);
  }
  if (Meets(r.paper_stability, r.paper, q) && r.paper_effort.swing_force_rms_N < sr.best_rms) {
    sr.feasible = true;
    sr.best = WithGains(GainSet{}, r.paper.mass_kg, r.paper.damping_Ns_per_m);
    sr.best_rms = r.paper_effort.swing_force_rms_N;
    sr.method = "paper point (better than every grid point)";
  }
  return sr;
}

// Least effort with a penalty on the requirements, in (log m, log c), within the neighbouring grid cells. The
// effort's residuals go through the controller's law under autodiff (the linear model), or numeric derivatives
// of a pluggable evaluator. Leaves p at the solution; returns the iterations.
int SolveRefinement(const LinearAxisModel& model, const CountedEffort& effort, bool custom, const Requirements& q,
                    const AdmittanceFitOptions& o, const Heatmap& H, const SearchResult& sr, double p[2]) {
  const double lm = p[0], lc = p[1];
  const double dlm = std::log(H.mass_kg[1] / H.mass_kg[0]), dlc = std::log(H.damping_Ns_per_m[1] / H.damping_Ns_per_m[0]);
  ceres::Problem problem;
  if (custom) {
    problem.AddResidualBlock(new ceres::NumericDiffCostFunction<EffortResidualNumeric, ceres::CENTRAL, 1, 2>(
                                 new EffortResidualNumeric{&effort.evaluator(), GainSet{}}),
                             nullptr, p);
  } else {
    std::vector<double> F;
    model.SwingForcesOf(sr.best.mass_kg, sr.best.damping_Ns_per_m, GainSet{}, F);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EffortResidualAD, ceres::DYNAMIC, 2>(
                                 new EffortResidualAD{&model, GainSet{}, F.size()}, static_cast<int>(F.size())),
                             nullptr, p);
  }
  problem.AddResidualBlock(new ceres::NumericDiffCostFunction<PenaltyResidual, ceres::CENTRAL, 1, 2>(
                               new PenaltyResidual{&model, GainSet{}, q, 10.0 * std::max(1.0, sr.best_rms)}),
                           nullptr, p);
  problem.SetParameterLowerBound(p, 0, std::max(std::log(o.mass_min_kg), lm - dlm));
  problem.SetParameterUpperBound(p, 0, std::min(std::log(o.mass_max_kg), lm + dlm));
  problem.SetParameterLowerBound(p, 1, std::max(std::log(o.damping_min_Ns_per_m), lc - dlc));
  problem.SetParameterUpperBound(p, 1, std::min(std::log(o.damping_max_Ns_per_m), lc + dlc));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return static_cast<int>(summary.iterations.size());
}

// Ceres refinement from the starting point; an infeasible solution is bisected in log space back toward the
// feasible start. Kept only when it lowers the effort.
void Refine(const LinearAxisModel& model, CountedEffort& effort, bool custom, const Requirements& q,
            const AdmittanceFitOptions& o, const Heatmap& H, SearchResult& sr) {
  const double lm = std::log(sr.best.mass_kg), lc = std::log(sr.best.damping_Ns_per_m);
  double p[2] = {lm, lc};
  sr.iterations = SolveRefinement(model, effort, custom, q, o, H, sr, p);
  GainSet g = WithGains(GainSet{}, std::exp(p[0]), std::exp(p[1]));
  std::string how = "Ceres refinement";
  if (!Meets(model.Stability(g), g, q)) {
    double lo = 0, hi = 1;
    for (int it = 0; it < 30; ++it) {
      const double t = 0.5 * (lo + hi);
      const GainSet gt = WithGains(GainSet{}, std::exp(lm + t * (p[0] - lm)), std::exp(lc + t * (p[1] - lc)));
      if (Meets(model.Stability(gt), gt, q)) lo = t;
      else hi = t;
    }
    g = WithGains(GainSet{}, std::exp(lm + lo * (p[0] - lm)), std::exp(lc + lo * (p[1] - lc)));
    how = "Ceres refinement + bisection to the constraint";
  }
  const double rms = effort(g).swing_force_rms_N;
  if (rms < sr.best_rms - 1e-9 && Meets(model.Stability(g), g, q)) {
    sr.best = g;
    sr.best_rms = rms;
    sr.refined = true;
    sr.method += " + " + how + " (" + std::to_string(sr.iterations) + " iterations)";
  } else {
    sr.method += " (Ceres refinement did not lower the effort: grid point kept)";
  }
}

// Polish on the constraint boundary: a feasible compass search in (log m, log c) from the best point so far
// (the constraints are a minimum over poles and users: non-smooth where the optimum usually sits).
void Polish(const LinearAxisModel& model, CountedEffort& effort, const Requirements& q, const AdmittanceFitOptions& o,
            const Heatmap& H, SearchResult& sr) {
  double lm = std::log(sr.best.mass_kg), lc = std::log(sr.best.damping_Ns_per_m);
  double step = 0.5 * std::log(H.mass_kg[1] / H.mass_kg[0]);
  const double dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  int moves = 0, tries = 0;
  while (step > 1e-4 && tries < 400) {
    bool improved = false;
    for (const auto& d : dirs) {
      const double m = std::exp(lm + step * d[0]), c = std::exp(lc + step * d[1]);
      if (m < o.mass_min_kg || m > o.mass_max_kg || c < o.damping_min_Ns_per_m || c > o.damping_max_Ns_per_m)
        continue;
      const GainSet g = WithGains(GainSet{}, m, c);
      ++tries;
      if (!Meets(model.Stability(g), g, q)) continue;
      const double rms = effort(g).swing_force_rms_N;
      if (rms < sr.best_rms - 1e-12) {
        sr.best = g;
        sr.best_rms = rms;
        lm = std::log(m);
        lc = std::log(c);
        improved = true;
        ++moves;
        break;
      }
    }
    if (!improved) step *= 0.5;
  }
  if (moves > 0) {
    sr.refined = true;
    sr.method += " + feasible compass search on the constraint boundary (" + std::to_string(moves) + " moves)";
  }
}

// Why transition gains were not offered (TransitionOffer::message).
std::string TransitionNotPaid(const TransitionOffer& tr, bool any, const EffortResult& base, const AxisLoopParams& m,
                              double T, const AdmittanceFitOptions& o) {
  // Before the loop can respond (dead time + one lag time constant) no gain changes the force.
  const double respond_s = m.plant_delay_s + (m.sensor_latency_cycles + 1) * T + m.plant_tau_s;
  const std::string when = "; the window's peak comes " + Num(base.transition_peak_time_s * 1e3, 3) +
                           " ms after toe-off" +
                           (base.transition_peak_time_s <= respond_s + 1e-12
                                ? " (the push-off force present at toe-off, before the loop responds: dead time + "
                                  "lag = " + Num(respond_s * 1e3, 3) + " ms; no admittance gain acts on it)"
                                : std::string());
  const std::string best =
      !any ? "no schedule is both stable and within +" + Num(100 * o.transition_max_rms_increase, 3) + " % swing rms"
      : tr.peak_with_N >= tr.peak_without_N
          ? "no stable schedule lowers the window's force peak (" + Num(tr.peak_without_N, 3) + " N; the best reaches " +
                Num(tr.peak_with_N, 3) + " N)"
          : "the best of " + std::to_string(tr.candidates) + " schedules cuts the window's force peak by " +
                Num(100 * tr.reduction, 3) + " % (" + Num(tr.peak_without_N, 3) + " -> " + Num(tr.peak_with_N, 3) +
                " N)";
  return "they do not pay: " + best + ", needs >= " + Num(100 * o.transition_min_peak_reduction, 3) + " % within +" +
         Num(100 * o.transition_max_rms_increase, 3) + " % swing rms; swing gains used throughout" + when;
}

// Phase-scheduled transition gains: a small grid of multiples of the fitted gains for the window after toe-off,
// offered when the stable one with the lowest window peak (within the swing rms allowance) cuts it enough.
void OfferTransitionGains(const LinearAxisModel& model, CountedEffort& effort, const Requirements& q,
                          const AdmittanceFitOptions& o, AxisAdmittanceFit& r) {
  TransitionOffer& tr = r.transition;
  const EffortResult base = effort(r.fitted);
  tr.peak_without_N = tr.peak_with_N = base.transition_force_peak_N;
  tr.rms_without_N = tr.rms_with_N = base.swing_force_rms_N;
  GainSet best_g;
  bool any = false;
  for (double a : {0.5, 1.0, 1.5, 2.0, 3.0})
    for (double b : {0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0}) {
      if (a == 1.0 && b == 1.0) continue;
      GainSet g = r.fitted;
      g.transition_mass_kg = a * r.fitted.mass_kg;
      g.transition_damping_Ns_per_m = b * r.fitted.damping_Ns_per_m;
      g.transition_window_s = o.transition_window_s;
      ++tr.candidates;
      if (!Meets(model.Stability(g), g, q)) continue;
      const EffortResult e = effort(g);
      if (!(e.swing_force_rms_N <= base.swing_force_rms_N * (1.0 + o.transition_max_rms_increase))) continue;
      if (!any || e.transition_force_peak_N < tr.peak_with_N) {
        any = true;
        best_g = g;
        tr.peak_with_N = e.transition_force_peak_N;
        tr.rms_with_N = e.swing_force_rms_N;
      }
    }
  tr.reduction = tr.peak_without_N > 0 ? 1.0 - tr.peak_with_N / tr.peak_without_N : 0.0;
  const std::string head = "transition gains (" + Num(o.transition_window_s * 1e3, 3) + " ms after toe-off): ";
  if (any && tr.reduction >= o.transition_min_peak_reduction) {
    tr.offered = true;
    tr.gains = best_g;
    tr.message = head + "offered: m_t = " + Num(best_g.transition_mass_kg, 3) + " kg, c_t = " +
                 Num(best_g.transition_damping_Ns_per_m, 3) + " N s/m cut the window's force peak from " +
                 Num(tr.peak_without_N, 3) + " to " + Num(tr.peak_with_N, 3) + " N (" + Num(100 * tr.reduction, 3) +
                 " %, needs >= " + Num(100 * o.transition_min_peak_reduction, 3) + " %), swing rms " +
                 Num(tr.rms_without_N, 3) + " -> " + Num(tr.rms_with_N, 3) + " N";
    r.fitted = best_g;
  } else {
    tr.message = head + TransitionNotPaid(tr, any, base, r.model, r.model.period_s, o);
    tr.peak_with_N = tr.peak_without_N;
    tr.rms_with_N = tr.rms_without_N;
  }
}

std::string PaperDescription(const AxisAdmittanceFit& r) {
  return "the paper's " + Num(r.paper.mass_kg, 3) + " kg / " + Num(r.paper.damping_Ns_per_m, 3) + " N s/m";
}

// Against the paper: lower effort, margins at least the paper's, and why not when not (r.explanation).
void CompareWithPaper(const AdmittanceFitOptions& o, const Requirements& q, bool feasible, AxisAdmittanceFit& r) {
  r.lower_effort_than_paper = r.effort.swing_force_rms_N < r.paper_effort.swing_force_rms_N;
  r.margin_at_least_paper = r.stability.stability_margin >= r.paper_stability.stability_margin &&
                            r.stability.min_damping_ratio >= r.paper_stability.min_damping_ratio;
  const std::string paper_desc = PaperDescription(r);
  if (!feasible) {
    r.explanation = "no gain pair in the grid (" + Num(o.mass_min_kg, 3) + "-" + Num(o.mass_max_kg, 3) + " kg x " +
                    Num(o.damping_min_Ns_per_m, 3) + "-" + Num(o.damping_max_Ns_per_m, 3) +
                    " N s/m) meets margin >= " + Num(q.margin, 3) + ", damping ratio >= " + Num(q.zeta, 3) +
                    " and gain margin >= " + Num(r.required_gain_margin_dB, 3) + " dB" +
                    " for every user in the box: the profile's gains are kept";
  } else if (!r.lower_effort_than_paper) {
    if (!Meets(r.paper_stability, r.paper, q))
      r.explanation = paper_desc + " do not meet the requirements on this model (margin " +
                      Num(r.paper_stability.stability_margin, 3) + ", damping ratio " +
                      Num(r.paper_stability.min_damping_ratio, 3) + " at the user k = " +
                      Num(r.paper_stability.worst_k_N_per_m, 4) + " N/m, c = " +
                      Num(r.paper_stability.worst_c_Ns_per_m, 4) + " N s/m); the cheapest gains that do cost " +
                      Num(r.effort.swing_force_rms_N, 3) + " N rms against the paper's " +
                      Num(r.paper_effort.swing_force_rms_N, 3) + " N";
    else
      r.explanation = paper_desc + " are the best point found (no lower-effort pair meets the requirements)";
  } else if (!r.margin_at_least_paper) {
    r.explanation = "lower effort than " + paper_desc + " but a smaller margin or damping ratio than the paper's "
                    "(requirements below the paper's values: at_least_paper off)";
  }
}

// The same grid for the nominal user alone (the paper tuned with one pilot user).
void FitNominalUser(const LinearAxisModel& model, const Requirements& q, const AdmittanceFitOptions& o,
                    const std::vector<StabilityReport>& nominal_st, AxisAdmittanceFit& r) {
  const Heatmap& H = r.grid;
  const std::size_t nm = H.mass_kg.size(), nc = H.damping_Ns_per_m.size();
  NominalUserFit& nu = r.nominal_user;
  const StabilityReport ps = model.Stability(r.paper, LinearAxisModel::Users::kNominal);
  Requirements qn = q;
  qn.margin = std::max(o.required_margin, o.at_least_paper ? ps.stability_margin : 0.0);
  qn.zeta = std::max(o.required_damping_ratio, o.at_least_paper ? ps.min_damping_ratio : 0.0);
  nu.paper_swing_force_rms_N = r.paper_effort.swing_force_rms_N;
  nu.paper_stability_margin = ps.stability_margin;
  nu.paper_min_damping_ratio = ps.min_damping_ratio;
  double best = kInf;
  for (std::size_t i = 0; i < nm * nc; ++i) {
    const GainSet g = WithGains(GainSet{}, H.mass_kg[i % nm], H.damping_Ns_per_m[i / nm]);
    if (Meets(nominal_st[i], g, qn) && H.swing_force_rms_N[i] < best) {
      best = H.swing_force_rms_N[i];
      nu.fitted = g;
      nu.swing_force_rms_N = best;
      nu.stability_margin = nominal_st[i].stability_margin;
      nu.min_damping_ratio = nominal_st[i].min_damping_ratio;
      nu.feasible = true;
    }
  }
}

std::string AxisMessage(const AxisAdmittanceFit& r) {
  return std::string(1, r.axis) + ": m_v = " + Num(r.fitted.mass_kg, 4) + " kg, c_v = " +
         Num(r.fitted.damping_Ns_per_m, 4) + " N s/m (" + r.discretisation + "): swing force rms " +
         Num(r.effort.swing_force_rms_N, 4) + " N, margin " + Num(r.stability.stability_margin, 3) +
         ", damping ratio " + Num(r.stability.min_damping_ratio, 3) + "; " + PaperDescription(r) + ": " +
         Num(r.paper_effort.swing_force_rms_N, 4) + " N, margin " + Num(r.paper_stability.stability_margin, 3) +
         ", damping ratio " + Num(r.paper_stability.min_damping_ratio, 3) +
         (r.explanation.empty() ? std::string() : "; " + r.explanation);
}

}  // namespace

// The pipeline: inputs checked; the reference; the linear model and the effort evaluator; the paper's point and
// the requirements; the grid; refinement and polish from the cheapest feasible point; transition gains; the
// fitted point's figures; the comparison with the paper; the nominal user alone.
AxisAdmittanceFit FitAdmittanceAxis(const profile::RigProfile& profile, char axis, const AdmittanceFitOptions& o) {
  CheckFitInputs(profile, axis, o);
  const profile::Axis& pa = axis == 'z' ? profile.z : profile.x;
  const std::string akey = std::string("axes.") + axis + ".admittance.discretisation";
  const control::Discretisation disc =
      ParseDiscretisation(o.discretisation.empty() ? pa.admittance.discretisation : o.discretisation,
                          o.discretisation.empty() ? akey : "--discretisation");
  AxisAdmittanceFit r;
  r.axis = axis;
  r.discretisation = control::DiscretisationName(disc);
  r.model = AxisLoopFromProfile(profile, axis, o.foot_plate_mass_kg);
  r.box = UserBoxFromProfile(profile);
  const SwingReference ref = AxisReference(profile, axis, o, r);
  const LinearAxisModel model(r.model, r.box, ref, disc, o.transition_window_s,
                              std::max(0.0, o.required_gain_margin_dB));
  r.model = model.nominal();
  r.reference_source = model.reference().source;
  const EffortEvaluator& custom = axis == 'z' ? o.effort_z : o.effort_x;
  CountedEffort effort(custom ? custom : model.AsEvaluator());
  const std::string eval_name = custom ? "pluggable evaluator" : "linear closed-loop model";

  r.paper = o.paper;
  r.paper_effort = effort(r.paper);
  r.paper_stability = model.Stability(r.paper, LinearAxisModel::Users::kCorners, true);
  const Requirements q = RequirementsFor(o, disc, r.model.period_s, r);

  std::vector<StabilityReport> nominal_st;
  const std::size_t best_i = FillGrid(model, effort, q, o, r.grid, nominal_st);
  SearchResult sr = StartingPoint(r.grid, best_i, r, q);
  if (sr.feasible && o.refine) Refine(model, effort, static_cast<bool>(custom), q, o, r.grid, sr);
  if (sr.feasible && o.refine && o.polish) Polish(model, effort, q, o, r.grid, sr);
  r.method = (sr.method.empty() ? "grid: no feasible point" : sr.method) + "; effort from the " + eval_name;
  r.refined = sr.refined;
  r.refine_iterations = sr.iterations;
  r.feasible = sr.feasible;
  r.fitted = sr.feasible ? sr.best : r.paper;

  r.transition.window_s = o.transition_window_s;
  if (sr.feasible && o.transition_window_s > 0) OfferTransitionGains(model, effort, q, o, r);
  else
    r.transition.message = sr.feasible ? "transition gains: not evaluated (transition_window_s = 0)"
                                       : "transition gains: not evaluated (no feasible swing gains)";

  // The fitted point: effort, corners, verification on the box grid.
  r.effort = effort(r.fitted);
  r.stability = model.Stability(r.fitted, LinearAxisModel::Users::kCorners, true);
  r.verification = model.Stability(r.fitted, LinearAxisModel::Users::kGrid, false, 5);
  r.corner_swing_force_rms_N = model.CornerEfforts(r.fitted);
  CompareWithPaper(o, q, sr.feasible, r);
  if (o.nominal_user_comparison) FitNominalUser(model, q, o, nominal_st, r);
  r.evaluations = effort.evaluations();
  r.message = AxisMessage(r);
  return r;
}

AdmittanceFit FitAdmittance(const profile::RigProfile& profile, const AdmittanceFitOptions& options) {
  AdmittanceFit f;
  f.x = FitAdmittanceAxis(profile, 'x', options);
  f.z = FitAdmittanceAxis(profile, 'z', options);
  f.source = options.source.empty() ? f.x.reference_source + "; " + f.z.reference_source : options.source;
  return f;
}

}  // namespace forcebot::fit
