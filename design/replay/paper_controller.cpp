#include "design/replay/paper_controller.hpp"

namespace forcebot::replay {

profile::RigProfile WithPaperController(profile::RigProfile p) {
  for (profile::Axis* a : {&p.x, &p.z}) {
    a->admittance.mass_kg = kPaperAdmittanceMass_kg;
    a->admittance.damping_Ns_per_m = kPaperAdmittanceDamping_Ns_per_m;
    a->admittance.transition_mass_kg = 0;
    a->admittance.transition_damping_Ns_per_m = 0;
    a->admittance.transition_window_s = 0;
    a->admittance.discretisation = "forward_euler";
    a->admittance.provenance = "the paper's hand-tuned gains (replay --controller paper)";
  }
  p.walking.toe_off_unload_force_N = 0;
  p.walking.push_off_assist_vx_mps = 0;
  p.walking.push_off_assist_vz_mps = 0;
  p.walking.push_off_assist_window_s = 0;
  p.walking.swing_feedforward_gain = 0;
  return p;
}

}  // namespace forcebot::replay
