#include "tools/cli/profile_checks.hpp"

#include <cstdio>

#include "control/common/input_error.hpp"
#include "control/core/controller.hpp"
#include "control/profile/profile_io.hpp"
#include "design/fit/admittance_fit.hpp"

namespace forcebot::cli {

std::string AdmittanceInstability(const profile::RigProfile& p, const std::string& path) {
  const fit::UserBox box = fit::UserBoxFromProfile(p);
  const control::ControllerParams params = control::ParamsFromProfile(p);
  for (const char axis : {'x', 'z'}) {
    const profile::Axis& a = axis == 'x' ? p.x : p.z;
    const std::string key = std::string("axes.") + axis + ".admittance";
    const fit::AxisLoopParams model = fit::AxisLoopFromProfile(p, axis);
    const control::Discretisation disc =
        (axis == 'x' ? params.walking.admittance_x : params.walking.admittance_z).discretisation;
    const fit::LinearAxisModel linear(model, box, fit::SyntheticSwing({}, axis, model.period_s), disc,
                                      a.admittance.transition_window_s);
    fit::GainSet g;
    g.mass_kg = a.admittance.mass_kg;
    g.damping_Ns_per_m = a.admittance.damping_Ns_per_m;
    g.transition_mass_kg = a.admittance.transition_mass_kg;
    g.transition_damping_Ns_per_m = a.admittance.transition_damping_Ns_per_m;
    g.transition_window_s = a.admittance.transition_window_s;
    const fit::StabilityReport s = linear.Stability(g);
    if (!s.stable) {
      char buf[600];
      std::snprintf(buf, sizeof buf,
                    "%s: %s: m_v %.4g kg, c_v %.4g N·s/m: the closed loop is unstable for the user with leg stiffness "
                    "%.4g N/m and damping %.4g N·s/m (largest pole modulus %.4f, must be < 1; user box %.4g..%.4g N/m, "
                    "%.4g..%.4g N·s/m): refit with `forcebot fit admittance`",
                    path.c_str(), key.c_str(), g.mass_kg, g.damping_Ns_per_m, s.worst_k_N_per_m, s.worst_c_Ns_per_m,
                    1.0 - s.stability_margin, box.k_min_N_per_m, box.k_max_N_per_m, box.c_min_Ns_per_m,
                    box.c_max_Ns_per_m);
      return buf;
    }
  }
  return "";
}

void CheckAdmittanceStable(const profile::RigProfile& p, const std::string& path) {
  const std::string problem = AdmittanceInstability(p, path);
  if (!problem.empty()) throw InputError(problem);
}

void CheckProfileForRun(const std::string& path) { CheckAdmittanceStable(profile::LoadProfileOrThrow(path), path); }

}  // namespace forcebot::cli
