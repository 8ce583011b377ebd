// sizing.md (see sizing_markdown.hpp): one function per section.
#include "reports/pages/sizing_markdown.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "design/sizing/sizing_json.hpp"

namespace forcebot::report_jobs {

namespace {

using namespace forcebot::sizing;

// printf-style formatting of one number; every caller passes a literal format.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string MdFmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}
#pragma GCC diagnostic pop

// " N·m" etc.; nothing for a dimensionless "1".
std::string Unit(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " " + unit; }

std::string Pct(double ours, double paper) {
  if (paper == 0) return "";
  return MdFmt("%+.0f %%", 100.0 * (ours / paper - 1.0));
}

constexpr double kTwoPiLocal = 6.283185307179586;

// One row of the X / Z tables; a paper value of 0 means the paper gives none.
void Row2(std::ostream& md, const std::string& name, double ox, double px_, double oz, double pz_, const char* fmt,
          const std::string& unit) {
  const auto cell = [&](double v, bool paper) {
    if (paper && v == 0) return std::string("—");
    return MdFmt(fmt, v) + (unit.empty() ? "" : " " + unit);
  };
  md << "| " << name << " | " << cell(ox, false) << " | " << cell(px_, true) << " | " << cell(oz, false) << " | "
     << cell(pz_, true) << " |\n";
}

void Header(std::ostream& md, const SizeResult& r) {
  md << "# Actuator sizing: " << std::filesystem::path(r.trial.markers_file).filename().string() << "\n\n";
  md << "Trial: `" << r.trial.markers_file << "` + `" << r.trial.grf_file << "`, subject "
     << MdFmt("%.1f", r.trial.subject_mass_kg) << " kg (" << r.trial.mass_source << "), walking speed "
     << MdFmt("%.3f", r.trial.walking_speed_mps) << " m/s (" << r.trial.speed_source << "), "
     << (r.trial.treadmill ? "treadmill" : "overground") << ", " << MdFmt("%.2f", r.trial.duration_s) << " s.\n";
  md << "Design user " << MdFmt("%.0f", r.options.load.design_mass_kg) << " kg, load model `"
     << ToString(r.options.load.model) << "`. Rig description `" << r.options.profile_path << "`.\n\n";
  md << "**Result: " << (r.passes ? "both axes have a passing drivetrain" : "NOT every axis has a passing drivetrain")
     << ".**\n\n";
}

// Table 1's motion-capture half: ours beside the paper's, with the difference.
void MocapTable(std::ostream& md, const SizeResult& r) {
  const PaperTable1 p;
  const auto& s = r.summary.overall;
  md << "## Table 1, ours beside the paper's\n\n";
  md << "| Motion capture data | ours | paper | diff |\n|---|---|---|---|\n";
  const auto row = [&](const std::string& name, double ours, double paper, const char* fmt, const std::string& unit) {
    md << "| " << name << " | " << MdFmt(fmt, ours) << " " << unit << " | " << MdFmt(fmt, paper) << " " << unit << " | "
       << Pct(ours, paper) << " |\n";
  };
  row("Foot step length x (heel to heel)", r.summary.max_step_length_heel_m, p.step_length_m, "%.2f", "m");
  row("Foot clearance z (platform point)", s.clearance_m, p.clearance_m, "%.2f", "m");
  row("Foot velocity \\|vx\\| max (treadmill frame)", s.peak_vx_tm_mps, p.vx_mps, "%.2f", "m/s");
  row("Foot velocity \\|vz\\| max", s.peak_vz_mps, p.vz_mps, "%.2f", "m/s");
  row("Foot acceleration \\|ax\\| max", s.peak_ax_mps2, p.ax_mps2, "%.2f", "m/s²");
  row("Foot acceleration \\|az\\| max", s.peak_az_mps2, p.az_mps2, "%.2f", "m/s²");
}

// Table 1's simulation half, for the chosen drivetrains (gearbox output).
void SimulationTable(std::ostream& md, const SizeResult& r) {
  const PaperTable1 p;
  const Candidate& cx = Chosen(r.x);
  const Candidate& cz = Chosen(r.z);
  md << "\n| Simulation result (gearbox output) | X ours | X paper | Z ours | Z paper |\n|---|---|---|---|---|\n";
  Row2(md, "Max torque \\|τ\\| (gearbox output)", cx.figures.peak_out_torque_Nm, p.x_torque_Nm, cz.figures.peak_out_torque_Nm,
       p.z_torque_Nm, "%.1f", "N·m");
  Row2(md, "Max actuator force", cx.figures.peak_force_N, p.x_force_N, cz.figures.peak_force_N, p.z_force_N, "%.0f", "N");
  Row2(md, "Max speed \\|ω\\| (gearbox output)", cx.figures.peak_out_speed_rpm, p.x_speed_rpm, cz.figures.peak_out_speed_rpm,
       p.z_speed_rpm, "%.0f", "rpm");
  Row2(md, "RMS torque over whole gait cycles (gearbox output)", cx.figures.rms_out_torque_Nm, 0,
       cz.figures.rms_out_torque_Nm, 0, "%.1f", "N·m");
}

// The chosen motors and gearboxes beside the paper's, with their after-gear ratings, and the note on the paper's
// gearbox-output figures.
void MotorTable(std::ostream& md, const SizeResult& r) {
  const PaperTable1 p;
  const Candidate& cx = Chosen(r.x);
  const Candidate& cz = Chosen(r.z);
  const Motor* mx = r.catalog.FindMotor(cx.motor);
  const Motor* mz = r.catalog.FindMotor(cz.motor);
  const GearStage* gx = r.catalog.FindStage(cx.gearbox, cx.gear_ratio);
  const GearStage* gz = r.catalog.FindStage(cz.gearbox, cz.gear_ratio);
  const double ex = gx ? gx->efficiency.value : 1.0, ez = gz ? gz->efficiency.value : 1.0;
  const double px = r.x.mechanics.travel_per_rev_m, pz = r.z.mechanics.travel_per_rev_m;
  md << "\n| Selected motor | X ours | X paper | Z ours | Z paper |\n|---|---|---|---|---|\n";
  md << "| Motor | " << cx.motor << " | omron R88M-1L2K030TS2 | " << cz.motor << " | omron R88M-1L2K030TS2 |\n";
  md << "| Gearbox | " << cx.gearbox << " | Parker PV90 | " << cz.gearbox << " | Parker RX90 |\n";
  if (mx && mz) {
    Row2(md, "Gear reduction ratio", cx.gear_ratio, p.x_ratio, cz.gear_ratio, p.z_ratio, "%.0f", "");
    Row2(md, "Rated motor torque (after gear, x ratio x efficiency)", mx->rated_torque_Nm.value * cx.gear_ratio * ex,
         p.x_rated_after_Nm, mz->rated_torque_Nm.value * cz.gear_ratio * ez, p.z_rated_after_Nm, "%.1f", "N·m");
    Row2(md, "Rated actuator force (after gear)", mx->rated_torque_Nm.value * cx.gear_ratio * ex * kTwoPiLocal / px,
         p.x_rated_force_N, mz->rated_torque_Nm.value * cz.gear_ratio * ez * kTwoPiLocal / pz, p.z_rated_force_N,
         "%.0f", "N");
    Row2(md, "Momentary max torque (after gear)", mx->peak_torque_Nm.value * cx.gear_ratio * ex, p.x_peak_after_Nm,
         mz->peak_torque_Nm.value * cz.gear_ratio * ez, p.z_peak_after_Nm, "%.1f", "N·m");
    Row2(md, "Momentary max force (after gear)", mx->peak_torque_Nm.value * cx.gear_ratio * ex * kTwoPiLocal / px,
         p.x_peak_force_N, mz->peak_torque_Nm.value * cz.gear_ratio * ez * kTwoPiLocal / pz, p.z_peak_force_N,
         "%.0f", "N");
    Row2(md, "Max rotation speed (after gear)", mx->max_speed_rpm.value / cx.gear_ratio, p.x_max_after_rpm,
         mz->max_speed_rpm.value / cz.gear_ratio, p.z_max_after_rpm, "%.0f", "rpm");
  }
  md << "\nThe paper's \"motor torque\" and \"motor speed\" are gearbox-output figures (its after-gear table and "
        "forces imply ~"
     << MdFmt("%.3f", px) << " m and ~" << MdFmt("%.3f", pz)
     << " m of travel per output revolution, the values the rig description uses). Ours are computed from the "
        "trial with the moving masses, friction and load model stated below. The paper's Z speed (403 rpm) "
        "is not consistent with its own foot speed (0.86 m/s at ~0.24 m/rev is ~216 rpm); we do not tune to it.\n\n";
}

// Per axis, the chosen candidate's checks with demand, limit and headroom, and the paper's drivetrain on it.
void Selection(std::ostream& md, const SizeResult& r) {
  md << "## Selection, with margins\n\n";
  md << "Rule: a check passes when demand x (1 + margin) <= limit. Margins: peak torque "
     << MdFmt("%.0f %%", 100 * r.options.margins.peak_torque) << ", RMS torque "
     << MdFmt("%.0f %%", 100 * r.options.margins.rms_torque) << ", speed " << MdFmt("%.0f %%", 100 * r.options.margins.speed)
     << ", inertia ratio " << MdFmt("%.0f %%", 100 * r.options.margins.inertia_ratio) << ", workspace "
     << MdFmt("%.3f m", r.options.margins.workspace_m) << " each end.\n\n";
  for (const AxisResult* a : {&r.x, &r.z}) {
    const Candidate& c = Chosen(*a);
    md << "### Axis " << a->axis << ": " << c.motor << " + " << c.gearbox << " " << MdFmt("%.0f", c.gear_ratio) << ":1"
       << (a->selected ? " (selected)" : " (NO candidate passes; shown: " + std::string(a->paper ? "the rig's own" : "closest") + ")")
       << "\n\n| check | demand | limit | utilisation | headroom | passes |\n|---|---|---|---|---|---|\n";
    for (const auto& chk : c.checks)
      md << "| " << chk.description << " | " << FormatNumber(chk.demand) << Unit(chk.unit) << " | "
         << FormatNumber(chk.limit) << Unit(chk.unit) << " | " << MdFmt("%.0f %%", 100 * chk.utilisation) << " | "
         << (chk.demand > 0 ? MdFmt("%+.0f %%", 100 * (chk.limit / chk.demand - 1)) : std::string("-")) << " | "
         << (chk.passes ? "yes" : "**no**") << " |\n";
    md << "| workspace " << a->axis << " | " << MdFmt("%.3f", a->workspace.demand) << " m | "
       << MdFmt("%.3f", a->workspace.limit) << " m | " << MdFmt("%.0f %%", 100 * a->workspace.utilisation) << " | "
       << MdFmt("%.3f m", a->workspace.limit - a->workspace.demand) << " | " << (a->workspace.passes ? "yes" : "**no**")
       << " |\n\nRMS basis: " << c.figures.rms_basis << ".\n\n";
    if (a->paper && a->paper != &c) {
      md << "The paper's drivetrain on this axis (" << a->paper->motor << " + " << a->paper->gearbox << " "
         << MdFmt("%.0f", a->paper->gear_ratio) << ":1): " << (a->paper->passes ? "passes" : "fails") << ", rank "
         << a->paper->rank << " of " << a->sweep.size() << ", min headroom "
         << MdFmt("%+.0f %%", 100 * a->paper->min_margin) << ".";
      for (const auto& reason : a->paper->reasons) md << " " << reason << ".";
      md << "\n\n";
    }
  }
}

// Per axis, the first passing and the closest failing candidates.
void Candidates(std::ostream& md, const SizeResult& r) {
  md << "## Candidates\n\n";
  for (const AxisResult* a : {&r.x, &r.z}) {
    std::size_t passing = 0;
    for (const auto& c : a->sweep) passing += c.passes;
    md << "### Axis " << a->axis << ": " << passing << " of " << a->sweep.size() << " pass\n\n"
       << "| rank | motor | gearbox | ratio | peak τm N·m | RMS τm N·m | peak nm rpm | J ratio | passes | why not |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    // The first passing ones and the closest failing ones here; every candidate is in sizing.json.
    constexpr int kShown = 12;
    int shown_pass = 0, shown_fail = 0;
    for (const auto& c : a->sweep) {
      if (c.passes ? ++shown_pass > kShown : ++shown_fail > kShown) continue;
      std::string why;
      for (const auto& reason : c.reasons) why += (why.empty() ? "" : "; ") + reason;
      md << "| " << c.rank << " | " << c.motor << " | " << c.gearbox << " | " << MdFmt("%.0f", c.gear_ratio) << " | "
         << MdFmt("%.2f", c.figures.peak_motor_torque_Nm) << " | " << MdFmt("%.2f", c.figures.rms_motor_torque_Nm) << " | "
         << MdFmt("%.0f", c.figures.peak_motor_speed_rpm) << " | " << MdFmt("%.1f", c.figures.inertia_ratio) << " | "
         << (c.passes ? "yes" : "no") << " | " << why << " |\n";
    }
    md << "\n(The first " << kShown << " passing and the " << kShown
       << " closest failing candidates; sizing.json lists all.)\n\n";
  }
}

// The unverified numbers the selection rests on, each 20 % worse (design/size_run/sensitivity.hpp).
void UnverifiedSection(std::ostream& md, const SizeResult& r) {
  std::size_t failing = 0;
  for (const auto& d : r.unverified) failing += !d.passes_worse;
  md << "## Unverified values the selection depends on\n\n"
     << r.unverified.size() << " unverified numbers move a check of the selected drivetrains; with each one 20 % "
     << "worse (limits lower, gear losses, masses and friction higher, inertias and travel the worse way), "
     << failing << " would make the selection fail (some check no longer clears its margin). Headroom is the "
     << "smallest limit / demand - 1 over the candidate's checks; the share is how much of it the worse value "
     << "uses up.\n\n"
     << "| axis | value | as sized | 20 % worse | headroom | headroom, worse | share | deciding rule | still passes |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& d : r.unverified) {
    md << "| " << d.axis << " | " << d.name << " | " << MdFmt("%.4g", d.value) << Unit(d.unit) << " | "
       << MdFmt("%.4g", d.worse_value) << Unit(d.unit) << " | " << MdFmt("%+.0f %%", 100 * d.headroom) << " | "
       << MdFmt("%+.0f %%", 100 * d.headroom_worse) << " | " << MdFmt("%.0f %%", 100 * d.share_of_headroom) << " | "
       << d.deciding_rule << " | " << (d.passes_worse ? "yes" : "**no**") << " |\n";
  }
}

// The assumptions (unverified ones marked) and the notes.
void AssumptionsAndNotes(std::ostream& md, const SizeResult& r) {
  md << "## Assumptions\n\nUnverified numbers are marked **unverified**: check them before buying.\n\n"
        "| name | value | unit | source | verified |\n|---|---|---|---|---|\n";
  const nlohmann::json assumptions = SizingJson(r)["assumptions"];
  for (const auto& a : assumptions)
    md << "| " << a["name"].get<std::string>() << " | " << FormatNumber(a["value"].is_null() ? 0.0 : a["value"].get<double>())
       << " | " << a["unit"].get<std::string>() << " | " << a["source"].get<std::string>() << " | "
       << (a["verified"].get<bool>() ? "yes" : "**unverified**") << " |\n";
  md << "\n";
  UnverifiedSection(md, r);
  if (!r.notes.empty() || !r.trial.notes.empty()) {
    md << "\n## Notes\n\n";
    for (const auto& n : r.trial.notes) md << "- " << n << "\n";
    for (const auto& n : r.notes) md << "- " << n << "\n";
  }
}

}  // namespace

std::string SizingMarkdown(const sizing::SizeResult& r) {
  std::ostringstream md;
  Header(md, r);
  MocapTable(md, r);
  SimulationTable(md, r);
  MotorTable(md, r);
  Selection(md, r);
  Candidates(md, r);
  AssumptionsAndNotes(md, r);
  return md.str();
}

std::string WriteSizingMarkdown(const sizing::SizeResult& r, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--out " + dir + ": cannot create the folder: " + ec.message());
  const std::string path = (fs::path(dir) / "sizing.md").string();
  std::ofstream f(path);
  if (!f) throw InputError(path + ": cannot write");
  f << SizingMarkdown(r);
  if (!f) throw InputError(path + ": error while writing");
  return path;
}

}  // namespace forcebot::report_jobs
