// Sensitivity of the selection to its unverified numbers (see sensitivity.hpp). Offline.
#include "design/size_run/sensitivity.hpp"

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

namespace forcebot::sizing {
namespace {

// How a number is made worse (sensitivity.hpp).
enum class Worse { kLower, kHigher, kEither };

Worse HowWorse(const std::string& key) {
  const auto has = [&](const char* s) { return key.find(s) != std::string::npos; };
  if (has("inertia_kgm2") || has("travel_per_rev_m")) return Worse::kEither;
  if (has("moving_mass_kg") || has("friction")) return Worse::kHigher;
  return Worse::kLower;
}

// Catalog numbers no check reads (they rank or describe a candidate only).
bool ReadByNoCheck(const std::string& key) {
  for (const char* k : {".rated_power_W", ".rated_speed_rpm", ".torque_constant_Nm_per_A", ".ratio",
                        ".no_load_torque_Nm", ".travel_per_rev_m"}) {
    const std::string s = k;
    if (key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return true;
  }
  return false;
}

double MinHeadroom(const Candidate& c, std::string* rule) {
  double h = std::numeric_limits<double>::infinity();
  for (const RuleCheck& r : c.checks) {
    const double x = r.demand > 0 ? r.limit / r.demand - 1.0 : std::numeric_limits<double>::infinity();
    if (x < h) {
      h = x;
      if (rule) *rule = r.rule;
    }
  }
  return h;
}

bool SameChecks(const Candidate& a, const Candidate& b) {
  if (a.checks.size() != b.checks.size()) return false;
  for (std::size_t k = 0; k < a.checks.size(); ++k) {
    const RuleCheck &x = a.checks[k], &y = b.checks[k];
    if (std::fabs(x.demand - y.demand) > 1e-12 * std::fabs(x.demand) ||
        std::fabs(x.limit - y.limit) > 1e-12 * std::fabs(x.limit))
      return false;
  }
  return true;
}

struct AxisInputs {
  const AxisResult* axis;
  Motor motor;
  Gearbox gearbox;
  GearStage stage;
  LinearStage linear;
  AxisMechanics mech;
  std::vector<AxisDemand> feet;
};

Candidate Evaluate(const AxisInputs& in, const Margins& margins) {
  AxisMechanics m = in.mech;
  m.stage = &in.linear;
  return EvaluateCandidate(in.axis->axis, in.feet, in.motor, in.gearbox, in.stage, m, margins);
}

// The worse values of one axis's numbers tried against its selected candidate; a number whose worse value moves
// a check is recorded in out.
struct AxisTrial {
  const AxisInputs& base;
  const Margins& margins;
  double worse;                // the fraction a number is made worse by
  double headroom;             // the selection's smallest headroom as sized
  std::vector<UnverifiedDependency>& out;

  // Tries the worse value(s) of one number through `apply` (which edits a copy of the inputs) and records it
  // when some check moves.
  void Consider(const std::string& name, const std::string& key, const Quantity& q,
                const std::function<void(AxisInputs&, double)>& apply) const {
    if (q.verified || !std::isfinite(q.value)) return;
    const Worse how = HowWorse(key);
    std::vector<double> tries;
    if (how != Worse::kHigher) tries.push_back(q.value * (1.0 - worse));
    if (how != Worse::kLower) tries.push_back(q.value * (1.0 + worse));
    // An efficiency is made worse by its loss: 20 % more of 1 - eta (0.96 -> 0.952), not 0.96 x 0.8.
    if (key.find("efficiency") != std::string::npos) tries = {1.0 - (1.0 - q.value) * (1.0 + worse)};
    const Candidate c0 = Evaluate(base, margins);
    bool found = false;
    UnverifiedDependency d;
    for (double v : tries) {
      AxisInputs in = base;
      apply(in, v);
      const Candidate c = Evaluate(in, margins);
      if (SameChecks(c, c0)) continue;
      std::string rule;
      const double h = MinHeadroom(c, &rule);
      if (found && h >= d.headroom_worse) continue;
      found = true;
      d.worse_value = v;
      d.headroom_worse = h;
      d.deciding_rule = rule;
      d.passes_worse = c.passes;
    }
    if (!found) return;
    d.axis = base.axis->axis;
    d.name = name;
    d.value = q.value;
    d.unit = q.unit;
    d.source = q.source;
    d.headroom = headroom;
    d.share_of_headroom = headroom > 0 ? (headroom - d.headroom_worse) / headroom : 0.0;
    out.push_back(std::move(d));
  }
};

// Catalog numbers of the motor, the gear stage and the linear stage, by position in QuantitiesOf.
void ConsiderCatalogNumbers(const AxisTrial& t) {
  const auto catalog_numbers = [&](const std::vector<const Quantity*>& qs,
                                   const std::function<std::vector<Quantity*>(AxisInputs&)>& of) {
    for (std::size_t k = 0; k < qs.size(); ++k) {
      if (ReadByNoCheck(qs[k]->key)) continue;
      t.Consider(std::filesystem::path(qs[k]->file).filename().string() + ": " + qs[k]->key, qs[k]->key, *qs[k],
                 [&, k](AxisInputs& in, double v) { of(in)[k]->value = v; });
    }
  };
  const auto mutable_of = [](auto& obj) {
    std::vector<Quantity*> v;
    for (const Quantity* q : QuantitiesOf(obj)) v.push_back(const_cast<Quantity*>(q));  // our own copy
    return v;
  };
  catalog_numbers(QuantitiesOf(t.base.motor), [&](AxisInputs& in) { return mutable_of(in.motor); });
  catalog_numbers(QuantitiesOf(t.base.stage), [&](AxisInputs& in) { return mutable_of(in.stage); });
  catalog_numbers(QuantitiesOf(t.base.linear), [&](AxisInputs& in) { return mutable_of(in.linear); });
}

// A rig-profile number as a quantity, with its source note (verified only where the note says so).
Quantity RigQuantity(const profile::RigProfile& rig, const std::string& key, double value, const std::string& unit) {
  Quantity q;
  q.value = value;
  q.unit = unit;
  q.key = key;
  q.verified = false;
  q.source = "(no source note)";
  for (const auto& s : rig.sources) {
    if (s.key == key) {
      q.source = s.source;
      q.verified = s.verified;
    }
  }
  return q;
}

// The rig profile's numbers: travel per revolution (drivetrain maths), and the moving masses and friction (the
// actuator force: the gantry replay is re-run with the worse value).
void ConsiderRigNumbers(const AxisTrial& t, const SizeResult& r) {
  const bool is_x = t.base.axis->axis == "x";
  const profile::Axis& rig_axis = is_x ? r.rig.x : r.rig.z;
  const std::string prefix = "axes." + t.base.axis->axis + ".";
  t.Consider("rig profile: " + prefix + "drivetrain.travel_per_rev_m", "travel_per_rev_m",
             RigQuantity(r.rig, prefix + "drivetrain.travel_per_rev_m", rig_axis.drivetrain.travel_per_rev_m, "m"),
             [](AxisInputs& in, double v) { in.mech.travel_per_rev_m = v; });
  struct MechField {
    const char* key;
    double profile::Mechanics::*field;
    const char* unit;
  };
  const MechField fields[] = {{"moving_mass_kg", &profile::Mechanics::moving_mass_kg, "kg"},
                              {"coulomb_friction_N", &profile::Mechanics::coulomb_friction_N, "N"},
                              {"viscous_friction_Ns_per_m", &profile::Mechanics::viscous_friction_Ns_per_m, "N·s/m"}};
  for (const MechField& f : fields) {
    const std::string key = prefix + "mechanics." + f.key;
    t.Consider("rig profile: " + key, f.key, RigQuantity(r.rig, key, rig_axis.mechanics.*f.field, f.unit),
               [&](AxisInputs& in, double v) {
                 profile::RigProfile rig = r.rig;
                 (is_x ? rig.x : rig.z).mechanics.*f.field = v;
                 FootReplay right = r.right, left = r.left;
                 ComputeActuatorForces(rig, r.options.load.gravity_mps2, right, left);
                 in.feet = {DemandOf(right, is_x), DemandOf(left, is_x)};
                 if (std::string(f.key) == "moving_mass_kg") in.mech.moving_mass_kg = v;
               });
  }
}

}  // namespace

std::vector<UnverifiedDependency> UnverifiedDependencies(const SizeResult& r, double worse) {
  std::vector<UnverifiedDependency> out;
  const Margins& margins = r.options.margins;
  for (const AxisResult* a : {&r.x, &r.z}) {
    if (!a->selected || !a->mechanics.stage) continue;
    const Candidate& sel = *a->selected;
    const bool is_x = a->axis == "x";
    const AxisInputs base{a, *r.catalog.FindMotor(sel.motor), *r.catalog.FindGearbox(sel.gearbox),
                          *r.catalog.FindStage(sel.gearbox, sel.gear_ratio), *a->mechanics.stage, a->mechanics,
                          {DemandOf(r.right, is_x), DemandOf(r.left, is_x)}};
    const AxisTrial trial{base, margins, worse, MinHeadroom(Evaluate(base, margins), nullptr), out};
    ConsiderCatalogNumbers(trial);
    ConsiderRigNumbers(trial, r);
  }
  return out;
}

}  // namespace forcebot::sizing
