// The sizing report page: the sizing job's result (design/size_run) drawn and tabulated with reports/draw/.
#include "reports/pages/sizing_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "control/common/input_error.hpp"
#include "design/sizing/drivetrain.hpp"
#include "reports/draw/plot.hpp"
#include "reports/pages/torque_speed_panel.hpp"

namespace forcebot::report_jobs {

namespace rp = forcebot::reports;
namespace sz = forcebot::sizing;

namespace {

constexpr double kTwoPi = 6.283185307179586;


// printf-style formatting of one number; every caller passes a literal format.

std::string Num(double v) { return rp::FormatValue(v, 3); }
std::string V(double v) { return rp::FormatValue(v, 3); }
std::string Unit(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " " + unit; }
std::string Pct(double ours, double paper) {
  if (paper == 0) return "—";
  const double pct = 100.0 * (ours / paper - 1.0);
  return std::abs(pct) < 0.5 ? "0 %" : Fmt("%+.0f %%", pct);
}

using sz::Chosen;  // the candidate the profile and the tables show (size_job.hpp)


// A candidate's catalog parts and its drivetrain on this axis.
struct Drive {
  const sz::Motor* motor = nullptr;
  const sz::Gearbox* gearbox = nullptr;
  const sz::GearStage* stage = nullptr;
  sz::DrivetrainParams params;
  double eta = 1;
  std::string name;        // "Omron R88M-1L2K030T + Parker PV90 3:1"
  std::string short_name;  // "R88M-1L2K030T + PV90 3:1"
};
Drive DriveOf(const sz::SizeResult& r, const sz::AxisResult& a, const sz::Candidate& c) {
  Drive d;
  d.motor = r.catalog.FindMotor(c.motor);
  d.gearbox = r.catalog.FindGearbox(c.gearbox);
  d.stage = r.catalog.FindStage(c.gearbox, c.gear_ratio);
  if (!d.motor || !d.stage)
    throw InputError("sizing report: candidate " + c.motor + " + " + c.gearbox + " is not in the catalog");
  d.params = sz::MakeDrivetrain(*d.motor, *d.stage, a.mechanics);
  d.eta = d.stage->efficiency.value;
  const auto maker = [](const std::string& m) { return m.substr(0, m.find_first_of(" (")); };
  const std::string motor = d.motor->maker.empty() ? c.motor : maker(d.motor->maker) + " " + ShortModel(d.motor->model, c.motor);
  std::string gear = c.gearbox;
  if (c.gearbox == "direct") gear = "direct drive";
  else if (d.gearbox) gear = maker(d.gearbox->maker) + " " + ShortModel(d.gearbox->model, c.gearbox);
  d.name = motor + " + " + gear + (c.gearbox == "direct" ? "" : " " + Fmt("%.0f", c.gear_ratio) + ":1");
  d.short_name = ShortModel(d.motor->model, c.motor) + " + " +
                 (c.gearbox == "direct" ? std::string("direct") : d.gearbox ? ShortModel(d.gearbox->model, c.gearbox) : c.gearbox) +
                 " " + Fmt("%.0f", c.gear_ratio) + ":1";
  return d;
}

const char* AxisName(const sz::AxisResult& a) { return a.axis == "x" ? "X" : "Z"; }

std::vector<bool> Bools(const std::vector<std::uint8_t>& v) { return std::vector<bool>(v.begin(), v.end()); }

// Torque and speed against time for one axis, right foot left column, left foot right column, stance
// shaded, the motor's limits drawn (motor shaft), or the same at the gearbox output with the motor's limits
// taken through the gear (x ratio x efficiency, / ratio) and the gearbox's own limits and the paper's need.
rp::Figure TimeFigure(const sz::SizeResult& r, const sz::AxisResult& a, bool motor_side, const ReportOptions& o) {
  const sz::Candidate& c = Chosen(a);
  const Drive d = DriveOf(r, a, c);
  const bool is_x = a.axis == "x";
  const sz::PaperTable1 paper;
  const double i = c.gear_ratio;
  rp::Figure f;
  f.width_px = o.figure_width_px;
  f.height_px = 760;
  f.columns = 2;
  f.title = std::string(AxisName(a)) + " axis, " + (motor_side ? "motor shaft" : "gearbox output shaft") + ": " + d.name;
  const double rated = motor_side ? d.motor->rated_torque_Nm.value : d.motor->rated_torque_Nm.value * i * d.eta;
  const double momentary = motor_side ? d.motor->peak_torque_Nm.value : d.motor->peak_torque_Nm.value * i * d.eta;
  const double max_speed = motor_side ? d.motor->max_speed_rpm.value : d.motor->max_speed_rpm.value / i;
  const double rated_speed = motor_side ? d.motor->rated_speed_rpm.value : d.motor->rated_speed_rpm.value / i;
  const std::string tq = motor_side ? "motor torque τ_{m}" : "output torque τ_{o}";
  const std::string sp = motor_side ? "motor speed n_{m}" : "output speed n_{o}";
  std::vector<rp::Panel> torque_panels, speed_panels;
  for (const sz::FootReplay* foot : {&r.right, &r.left}) {
    const sz::MotorSeries s = sz::ComputeSeries(sz::DemandOf(*foot, is_x), d.params);
    const auto& tau = motor_side ? s.motor_torque_Nm : s.out_torque_Nm;
    const auto& n = motor_side ? s.motor_speed_rpm : s.out_speed_rpm;
    const auto bands = rp::BandsWhere(foot->t_s, Bools(foot->stance), foot->name + " foot in stance");
    const double rms = sz::RmsOverCycles(tau, foot->cycles);
    double peak_t = 0, peak_n = 0;
    for (double v : tau) peak_t = std::max(peak_t, std::abs(v));
    for (double v : n) peak_n = std::max(peak_n, std::abs(v));
    // Positive limits labelled (the negative ones repeat them, colour and dash say which), in priority order.
    rp::Panel pt;
    pt.title = foot->name + " foot: torque (peak " + V(peak_t) + ", RMS " + V(rms) + " N·m)";
    pt.x = {"time", "s"};
    pt.y = {tq, "N·m"};
    pt.bands = bands;
    pt.lines.push_back({foot->t_s, tau, "", rp::colours::kBlack, 1.6});
    pt.limits.push_back({momentary, "momentary " + V(momentary) + " N·m", rp::colours::kVermillion});
    pt.limits.push_back({rated, "rated " + V(rated) + " N·m", rp::colours::kBlue});
    pt.limits.push_back({-rated, "", rp::colours::kBlue});
    pt.limits.push_back({-momentary, "", rp::colours::kVermillion});
    pt.limits.push_back({rms, "RMS", rp::colours::kGreen, rp::Dash::kDotted, 2.0});
    rp::Panel ps;
    ps.title = foot->name + " foot: speed (peak " + V(peak_n) + " rpm)";
    ps.x = {"time", "s"};
    ps.y = {sp, "rpm"};
    ps.bands = bands;
    ps.lines.push_back({foot->t_s, n, "", rp::colours::kBlack, 1.6});
    ps.limits.push_back({max_speed, "max " + V(max_speed) + " rpm", rp::colours::kVermillion});
    ps.limits.push_back({rated_speed, "rated " + V(rated_speed) + " rpm", rp::colours::kBlue});
    ps.limits.push_back({-rated_speed, "", rp::colours::kBlue});
    ps.limits.push_back({-max_speed, "", rp::colours::kVermillion});
    if (!motor_side) {
      const double need_t = is_x ? paper.x_torque_Nm : paper.z_torque_Nm;
      const double need_n = is_x ? paper.x_speed_rpm : paper.z_speed_rpm;
      pt.limits.push_back({need_t, "paper " + V(need_t) + " N·m", rp::colours::kGrey, rp::Dash::kDotted});
      ps.limits.push_back({need_n, "paper " + V(need_n) + " rpm", rp::colours::kGrey, rp::Dash::kDotted});
      // The gearbox's own limits only where they bind before the motor's (else they squash the plot).
      const double g_peak = d.stage->peak_output_torque_Nm.value, g_rated = d.stage->rated_output_torque_Nm.value;
      if (std::isfinite(g_peak) && g_peak < momentary)
        pt.limits.push_back({g_peak, "gearbox peak " + V(g_peak) + " N·m", rp::colours::kPurple, rp::Dash::kDashDot});
      if (std::isfinite(g_rated) && g_rated < rated)
        pt.limits.push_back({g_rated, "gearbox rated " + V(g_rated) + " N·m", rp::colours::kPurple, rp::Dash::kDotted});
    }
    pt.legend = rp::LegendPlace::kNone;
    ps.legend = rp::LegendPlace::kNone;
    torque_panels.push_back(pt);
    speed_panels.push_back(ps);
  }
  f.panels = {torque_panels[0], torque_panels[1], speed_panels[0], speed_panels[1]};
  ThinLimitLabels(f);
  return f;
}

// Up to four candidates of an axis: the chosen one, the paper's drivetrain, then the next passing ones.
std::vector<const sz::Candidate*> TopCandidates(const sz::AxisResult& a, std::size_t n) {
  std::vector<const sz::Candidate*> out = {&Chosen(a)};
  if (a.paper && a.paper != out.front()) out.push_back(a.paper);
  // Further passing ones with a motor and ratio not shown yet (the same motor at the same ratio through
  // another gearbox draws nearly the same picture).
  for (const auto& c : a.sweep) {
    if (out.size() >= n) break;
    const bool shown = std::any_of(out.begin(), out.end(), [&](const sz::Candidate* o) {
      return o->motor == c.motor && o->gear_ratio == c.gear_ratio;
    });
    if (c.passes && !shown) out.push_back(&c);
  }
  return out;
}

std::string Role(const sz::AxisResult& a, const sz::Candidate& c) {
  std::string role = a.selected == &c ? "selected" : c.passes ? "passes" : "fails";
  if (a.paper == &c) role += ", paper's drivetrain";
  return "#" + std::to_string(c.rank) + " (" + role + ")";
}

// Operating points of both feet (motor shaft) over each top candidate's motor envelope.
rp::Figure EnvelopeFigure(const sz::SizeResult& r, const sz::AxisResult& a, const ReportOptions& o) {
  const bool is_x = a.axis == "x";
  const auto top = TopCandidates(a, 4);
  rp::Figure f;
  f.width_px = o.figure_width_px;
  f.columns = 2;
  f.height_px = top.size() > 2 ? 900 : 460;
  f.title = std::string(AxisName(a)) + " axis: motor-shaft operating points over the motor's torque-speed envelope";
  for (const sz::Candidate* c : top) {
    const Drive d = DriveOf(r, a, *c);
    rp::TorqueSpeedEnvelope e;
    e.name = d.name;
    e.rated_torque_Nm = d.motor->rated_torque_Nm.value;
    e.rated_speed_rpm = d.motor->rated_speed_rpm.value;
    e.max_speed_rpm = d.motor->max_speed_rpm.value;
    e.momentary_torque_Nm = d.motor->peak_torque_Nm.value;
    std::vector<rp::OperatingPoints> points;
    std::vector<double> rms_n, rms_t;
    const rp::Marker markers[] = {rp::Marker::kCircle, rp::Marker::kTriangle};
    const rp::Colour cols[] = {rp::colours::kBlack, rp::colours::kVermillion};
    int k = 0;
    for (const sz::FootReplay* foot : {&r.right, &r.left}) {
      const sz::MotorSeries s = sz::ComputeSeries(sz::DemandOf(*foot, is_x), d.params);
      points.push_back({Every(s.motor_speed_rpm, 4), Every(s.motor_torque_Nm, 4), foot->name + " foot",
                        cols[k], markers[k], 3.5});
      rms_n.push_back(sz::RmsOverCycles(s.motor_speed_rpm, foot->cycles));
      rms_t.push_back(sz::RmsOverCycles(s.motor_torque_Nm, foot->cycles));
      ++k;
    }
    rp::Panel p = rp::TorqueSpeedPanel(e, points, d.short_name + " " + Role(a, *c));
    p.points.push_back({rms_n, rms_t, "RMS point", rp::colours::kOrange, rp::Marker::kDiamond, 11});
    p.legend = rp::LegendPlace::kNone;
    f.panels.push_back(p);
  }
  ThinLimitLabels(f);
  return f;
}

std::vector<rp::Cell> CheckRow(const sz::RuleCheck& chk) {
  const std::string headroom = chk.demand > 0 ? Fmt("%+.0f %%", 100 * (chk.limit / chk.demand - 1)) : "—";
  const std::string margin = chk.unit == "m" ? Fmt("%.3f m", chk.margin) : Fmt("%.0f %%", 100 * chk.margin);
  std::string foot = chk.foot == 0 ? "right" : chk.foot == 1 ? "left" : "—";
  return {chk.description,
          foot,
          Num(chk.demand) + Unit(chk.unit),
          Num(chk.limit) + Unit(chk.unit),
          margin,
          Fmt("%.0f %%", 100 * chk.utilisation),
          headroom,
          Judged(chk.passes ? "yes" : "no", chk.passes)};
}

void AddTable1(rp::Report& rep, const sz::SizeResult& r) {
  const sz::PaperTable1 p;
  const auto& s = r.summary.overall;
  const sz::Candidate& cx = Chosen(r.x);
  const sz::Candidate& cz = Chosen(r.z);
  const Drive dx = DriveOf(r, r.x, cx), dz = DriveOf(r, r.z, cz);
  const double px = r.x.mechanics.travel_per_rev_m, pz = r.z.mechanics.travel_per_rev_m;
  const auto row = [&](const std::string& name, double ours, double paper, const char* fmt, const std::string& unit) {
    return std::vector<rp::Cell>{name, Fmt(fmt, ours) + Unit(unit), Fmt(fmt, paper) + Unit(unit), Pct(ours, paper)};
  };
  rep.Table("Motion capture data (the trial's platform point, treadmill frame)", {"quantity", "ours", "paper", "difference"},
            {row("foot step length x (heel to heel)", r.summary.max_step_length_heel_m, p.step_length_m, "%.2f", "m"),
             row("foot clearance z (platform point)", s.clearance_m, p.clearance_m, "%.2f", "m"),
             row("foot velocity |vx| max", s.peak_vx_tm_mps, p.vx_mps, "%.2f", "m/s"),
             row("foot velocity |vz| max", s.peak_vz_mps, p.vz_mps, "%.2f", "m/s"),
             row("foot acceleration |ax| max", s.peak_ax_mps2, p.ax_mps2, "%.2f", "m/s²"),
             row("foot acceleration |az| max", s.peak_az_mps2, p.az_mps2, "%.2f", "m/s²")});
  const auto row2 = [&](const std::string& name, double ox, double px_, double oz, double pz_, const char* fmt,
                        const std::string& unit) {
    const auto cell = [&](double v, bool paper) -> rp::Cell {
      if (paper && v == 0) return rp::Cell("—");
      return rp::Cell(Fmt(fmt, v) + Unit(unit));
    };
    return std::vector<rp::Cell>{name, cell(ox, false), cell(px_, true), Pct(ox, px_), cell(oz, false), cell(pz_, true),
                                 Pct(oz, pz_)};
  };
  const std::vector<std::string> head = {"quantity", "X ours", "X paper", "X diff", "Z ours", "Z paper", "Z diff"};
  rep.Table("Simulation result at the gearbox output (the selected drivetrains)", head,
            {row2("max torque |τ|", cx.figures.peak_out_torque_Nm, p.x_torque_Nm, cz.figures.peak_out_torque_Nm,
                  p.z_torque_Nm, "%.1f", "N·m"),
             row2("max actuator force", cx.figures.peak_force_N, p.x_force_N, cz.figures.peak_force_N, p.z_force_N, "%.0f",
                  "N"),
             row2("max speed |n|", cx.figures.peak_out_speed_rpm, p.x_speed_rpm, cz.figures.peak_out_speed_rpm,
                  p.z_speed_rpm, "%.0f", "rpm"),
             row2("RMS torque over whole gait cycles", cx.figures.rms_out_torque_Nm, 0, cz.figures.rms_out_torque_Nm, 0,
                  "%.1f", "N·m")});
  const double ix = cx.gear_ratio, iz = cz.gear_ratio;
  rep.Table(
      "Selected motor and gear (after-gear figures: x ratio x efficiency; forces through the travel per revolution)",
      head,
      {{"motor", dx.motor->maker + " " + dx.motor->model, "Omron R88M-1L2K030TS2", "", dz.motor->maker + " " + dz.motor->model,
        "Omron R88M-1L2K030TS2", ""},
       {"gearbox", dx.gearbox ? dx.gearbox->maker + " " + dx.gearbox->model : cx.gearbox, "Parker PV90", "",
        dz.gearbox ? dz.gearbox->maker + " " + dz.gearbox->model : cz.gearbox, "Parker RX90", ""},
       row2("gear reduction ratio", ix, p.x_ratio, iz, p.z_ratio, "%.0f", ""),
       row2("rated torque after gear", dx.motor->rated_torque_Nm.value * ix * dx.eta, p.x_rated_after_Nm,
            dz.motor->rated_torque_Nm.value * iz * dz.eta, p.z_rated_after_Nm, "%.1f", "N·m"),
       row2("rated actuator force", dx.motor->rated_torque_Nm.value * ix * dx.eta * kTwoPi / px, p.x_rated_force_N,
            dz.motor->rated_torque_Nm.value * iz * dz.eta * kTwoPi / pz, p.z_rated_force_N, "%.0f", "N"),
       row2("momentary max torque after gear", dx.motor->peak_torque_Nm.value * ix * dx.eta, p.x_peak_after_Nm,
            dz.motor->peak_torque_Nm.value * iz * dz.eta, p.z_peak_after_Nm, "%.1f", "N·m"),
       row2("momentary max force", dx.motor->peak_torque_Nm.value * ix * dx.eta * kTwoPi / px, p.x_peak_force_N,
            dz.motor->peak_torque_Nm.value * iz * dz.eta * kTwoPi / pz, p.z_peak_force_N, "%.0f", "N"),
       row2("max rotation speed after gear", dx.motor->max_speed_rpm.value / ix, p.x_max_after_rpm,
            dz.motor->max_speed_rpm.value / iz, p.z_max_after_rpm, "%.0f", "rpm")},
      "The paper's \"motor torque\" and \"motor speed\" are gearbox-output figures (its after-gear table and forces imply ~" +
          Fmt("%.3f", px) + " m and ~" + Fmt("%.3f", pz) +
          " m of travel per output revolution, the values the rig description uses). The paper's Z speed (403 rpm) "
          "does not agree with its own foot speed (0.86 m/s at ~0.24 m/rev is ~216 rpm); ours are computed from the "
          "trial and not tuned to it.");
}

void AddSelection(rp::Report& rep, const sz::SizeResult& r) {
  const auto& m = r.options.margins;
  rep.Paragraph("A check passes when demand × (1 + margin) ≤ limit; headroom = limit / demand − 1. Margins: peak torque " +
                Fmt("%.0f %%", 100 * m.peak_torque) + ", RMS torque " + Fmt("%.0f %%", 100 * m.rms_torque) + ", speed " +
                Fmt("%.0f %%", 100 * m.speed) + ", inertia ratio " + Fmt("%.0f %%", 100 * m.inertia_ratio) +
                ", workspace " + Fmt("%.3f m", m.workspace_m) + " kept free at each end. The worse foot decides.");
  for (const sz::AxisResult* a : {&r.x, &r.z}) {
    const sz::Candidate& c = Chosen(*a);
    const Drive d = DriveOf(r, *a, c);
    std::vector<std::vector<rp::Cell>> rows;
    for (const auto& chk : c.checks) rows.push_back(CheckRow(chk));
    rows.push_back(CheckRow(a->workspace));
    rows.back()[0] = rp::Cell("workspace " + a->axis + " (travel used)");
    const std::string what = a->selected ? "selected" : "NO candidate passes; shown: " +
                                                            std::string(a->paper ? "the rig's own drivetrain" : "the closest");
    rep.Subsection(std::string("Axis ") + AxisName(*a) + ": " + d.name + " (" + what + ")");
    rep.Table("", {"check", "worse foot", "demand", "limit", "margin", "utilisation", "headroom", "passes"}, rows,
              "RMS basis: " + c.figures.rms_basis + ". Inertia ratio: (m (p/2π)² + J_o) / i² + J_g over the rotor inertia.");
    if (a->paper && a->paper != &c) {
      std::string text = "The paper's drivetrain on this axis (" + DriveOf(r, *a, *a->paper).name + ") " +
                         (a->paper->passes ? "passes" : "fails") + ", rank " + std::to_string(a->paper->rank) + " of " +
                         std::to_string(a->sweep.size()) + ", min headroom " + Fmt("%+.0f %%", 100 * a->paper->min_margin) +
                         ".";
      for (const auto& reason : a->paper->reasons) text += " " + reason + ".";
      rep.Paragraph(text);
    } else if (a->paper == &c) {
      rep.Paragraph("This is the paper's drivetrain on this axis.");
    }
  }
}

void AddCandidates(rp::Report& rep, const sz::SizeResult& r, std::size_t shown) {
  for (const sz::AxisResult* a : {&r.x, &r.z}) {
    std::size_t passing = 0;
    for (const auto& c : a->sweep) passing += c.passes;
    rep.Subsection(std::string("Axis ") + AxisName(*a) + ": " + std::to_string(passing) + " of " +
                   std::to_string(a->sweep.size()) + " candidates pass");
    std::vector<std::vector<rp::Cell>> pass_rows, fail_rows;
    for (const auto& c : a->sweep) {
      const Drive d = DriveOf(r, *a, c);
      if (c.passes && pass_rows.size() < shown) {
        pass_rows.push_back({std::to_string(c.rank), d.name, Fmt("%.2f", c.figures.peak_motor_torque_Nm),
                             Fmt("%.2f", c.figures.rms_motor_torque_Nm), Fmt("%.0f", c.figures.peak_motor_speed_rpm),
                             Fmt("%.1f", c.figures.inertia_ratio), Fmt("%+.0f %%", 100 * c.min_margin)});
      } else if (!c.passes && fail_rows.size() < shown) {
        std::string why;
        for (const auto& reason : c.reasons) why += (why.empty() ? "" : "; ") + reason;
        fail_rows.push_back({std::to_string(c.rank), d.name, Fmt("%.2f", c.figures.peak_motor_torque_Nm),
                             Fmt("%.2f", c.figures.rms_motor_torque_Nm), Fmt("%.0f", c.figures.peak_motor_speed_rpm),
                             Fmt("%.1f", c.figures.inertia_ratio), rp::Cell(why, rp::Mark::kBad)});
      }
    }
    const std::vector<std::string> head = {"rank", "motor + gearbox", "peak τ_m [N·m]", "RMS τ_m [N·m]",
                                           "peak n_m [rpm]", "inertia ratio", "min headroom"};
    if (!pass_rows.empty())
      rep.Table("Passing, best first (smallest motor, then headroom): the first " + std::to_string(pass_rows.size()), head,
                pass_rows);
    std::vector<std::string> fhead = head;
    fhead.back() = "why it fails";
    if (!fail_rows.empty())
      rep.Table("Failing, closest to passing first: the first " + std::to_string(fail_rows.size()), fhead, fail_rows,
                "sizing.json lists every candidate with every check.");
  }
}

std::string Str(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get_ref<const std::string&>() : std::string();
}

// "/work/.../data/catalog/motors.yaml: motors[x].rated_torque_Nm" -> "motors.yaml: motors[x].rated_torque_Nm".
std::string AssumptionName(const std::string& name) {
  const auto colon = name.find(": ");
  if (colon == std::string::npos || name.rfind('/', colon) == std::string::npos) return name;
  return name.substr(name.rfind('/', colon) + 1);
}

constexpr std::size_t kMaxSource = 240;

void AddAssumptions(rp::Report& rep, const sz::SizeResult& r) {
  const nlohmann::json list = sz::SizingJson(r)["assumptions"];
  std::vector<std::vector<rp::Cell>> rows;
  std::size_t unverified = 0;
  for (const auto& a : list) {
    const auto v = a.find("verified");
    const bool verified = v != a.end() && v->is_boolean() && v->get<bool>();
    unverified += !verified;
    const double value = a["value"].is_number() ? a["value"].get<double>() : std::nan("");
    std::string source = Str(a, "source");
    if (source.size() > kMaxSource) source = source.substr(0, source.rfind(' ', kMaxSource)) + " … (sizing.json has it whole)";
    const std::string unit = Str(a, "unit");
    rows.push_back({AssumptionName(Str(a, "name")),
                    rp::Cell(std::isfinite(value) ? Fmt("%.4g", value) : std::string("∞"),
                             verified ? rp::Mark::kNone : rp::Mark::kUnverified),
                    unit == "1" ? "" : unit, source,
                    rp::Cell(verified ? "yes" : "no", verified ? rp::Mark::kNone : rp::Mark::kUnverified)});
  }
  rep.Paragraph(std::to_string(unverified) + " of " + std::to_string(list.size()) +
                " numbers the sizing rests on are not verified (estimates, marked): check them before buying.");
  rep.Table("Assumptions and catalog numbers used", {"name", "value", "unit", "source", "verified"}, rows);
}

// The unverified numbers the selection rests on, each 20 % worse (design/size_run/sensitivity.hpp).
void AddUnverifiedDependencies(rp::Report& rep, const sz::SizeResult& r) {
  std::vector<std::vector<rp::Cell>> rows;
  std::size_t failing = 0;
  for (const auto& d : r.unverified) {
    failing += !d.passes_worse;
    const std::string unit = d.unit == "1" ? "" : " " + d.unit;
    std::string source = d.source;
    if (source.size() > kMaxSource) source = source.substr(0, source.rfind(' ', kMaxSource)) + " … (sizing.json has it whole)";
    rows.push_back({d.axis, AssumptionName(d.name), rp::Cell(Fmt("%.4g", d.value) + unit, rp::Mark::kUnverified),
                    Fmt("%.4g", d.worse_value) + unit, Fmt("%+.0f %%", 100 * d.headroom),
                    Fmt("%+.0f %%", 100 * d.headroom_worse), Fmt("%.0f %%", 100 * d.share_of_headroom),
                    d.deciding_rule,
                    rp::Cell(d.passes_worse ? "yes" : "no", d.passes_worse ? rp::Mark::kNone : rp::Mark::kBad),
                    source});
  }
  rep.Paragraph(std::to_string(r.unverified.size()) + " unverified numbers move a check of the selected drivetrains. "
                "Each is made 20 % worse in turn (limits lower, moving masses and friction higher "
                "with the gantry replay re-run, gear losses higher, inertias and travel per revolution the worse way) and the selected "
                "candidate re-checked: " + std::to_string(failing) + (failing == 1 ? " of them makes" : " of them make") +
                " the selection fail (some check no longer clears its margin). Headroom is the smallest limit / demand − 1 over its checks; the share is how "
                "much of it the worse value uses up.");
  rep.Table("Unverified values the selection depends on",
            {"axis", "value", "as sized", "20 % worse", "headroom", "headroom, worse", "share", "deciding rule",
             "still passes", "source"},
            rows);
}

void AddSummary(rp::Report& rep, const sz::SizeResult& r) {
  const sz::Candidate& cx = Chosen(r.x);
  const sz::Candidate& cz = Chosen(r.z);
  const auto sel = [&](const sz::AxisResult& a, const sz::Candidate& c) -> rp::KeyValue {
    return {std::string("axis ") + AxisName(a), DriveOf(r, a, c).name, "",
            a.selected ? "min headroom " + Fmt("%+.0f %%", 100 * c.min_margin) : "no candidate passes",
            a.selected ? rp::Mark::kGood : rp::Mark::kBad};
  };
  rep.Section("Summary")
      .KeyValues("Run",
                 {{"trial", r.trial.markers_file, "", r.trial.treadmill ? "treadmill" : "overground"},
                  {"ground reaction forces", r.trial.grf_file.empty() ? "none" : r.trial.grf_file, "", ""},
                  {"subject mass", Fmt("%.1f", r.trial.subject_mass_kg), "kg", r.trial.mass_source},
                  {"walking speed", Fmt("%.3f", r.trial.walking_speed_mps), "m/s", r.trial.speed_source},
                  {"duration", Fmt("%.2f", r.trial.duration_s), "s", Fmt("%.0f Hz", r.trial.sample_rate_hz)},
                  {"design user", Fmt("%.0f", r.options.load.design_mass_kg), "kg", "load model " + sz::ToString(r.options.load.model)},
                  {"rig description", r.options.profile_path, "", ""},
                  {"catalog", r.options.catalog_dir, "", ""}})
      .KeyValues("Selection",
                 {sel(r.x, cx), sel(r.z, cz),
                  {"workspace", "x " + Fmt("%.3f", r.x.workspace.demand) + " of " + Fmt("%.3f", r.x.workspace.limit) +
                                    " m, z " + Fmt("%.3f", r.z.workspace.demand) + " of " + Fmt("%.3f", r.z.workspace.limit) + " m",
                   "", r.x.workspace.passes && r.z.workspace.passes ? "fits" : "does not fit",
                   r.x.workspace.passes && r.z.workspace.passes ? rp::Mark::kGood : rp::Mark::kBad}});
}

// The motor-shaft and gearbox-output figures per axis; step() after each.
void AddTimeFigures(RunReport& out, const sz::SizeResult& r, const ReportOptions& o, const std::function<void()>& step) {
  out.page.Section("Torque and speed against time");
  out.page.Paragraph("Each axis of the selected drivetrain, right foot (left column) and left foot (right column), "
                     "stance shaded. Dashed lines: the motor's rated (blue) and momentary (vermillion) torque and its "
                     "rated and maximum speed; dotted green: the RMS torque over whole gait cycles, the figure the rated "
                     "torque limits. The peak torque is checked against the momentary limit, the RMS against the rated "
                     "one.");
  for (const sz::AxisResult* a : {&r.x, &r.z}) {
    out.Plot(TimeFigure(r, *a, true, o), "sizing_" + a->axis + "_motor.png",
             std::string(AxisName(*a)) + " axis at the motor shaft: the motor's own limits.");
    step();
    out.Plot(TimeFigure(r, *a, false, o), "sizing_" + a->axis + "_output.png",
             std::string(AxisName(*a)) + " axis at the gearbox output: the motor's limits through the gear (× ratio × "
             "efficiency, ÷ ratio), the gearbox's own torque limits (purple) and the paper's simulated need (grey).");
    step();
  }
}

// The envelope figure per axis; step() after each.
void AddEnvelopeFigures(RunReport& out, const sz::SizeResult& r, const ReportOptions& o,
                        const std::function<void()>& step) {
  out.page.Section("Operating points over the motor envelopes");
  out.page.Paragraph("Every 4th sample's |motor speed|, |motor torque| (both feet) over the continuous (rated) and "
                     "momentary regions of each top candidate's motor: the selected one, the paper's drivetrain and the "
                     "next passing ones with another motor or ratio. Black circles: right foot; vermillion triangles: "
                     "left foot; orange diamonds: each foot's RMS speed and RMS torque over whole gait cycles, which "
                     "must lie in the continuous region. The catalog gives no torque-speed curve above rated speed, so "
                     "the regions are drawn flat to the maximum speed (real servo curves fall there: check the vendor's "
                     "curve).");
  for (const sz::AxisResult* a : {&r.x, &r.z}) {
    out.Plot(EnvelopeFigure(r, *a, o), "sizing_" + a->axis + "_envelope.png",
             std::string(AxisName(*a)) + " axis: operating points over the envelopes of the top candidates.");
    step();
  }
}

// The render strip (calls o.on_step once).
void AddRigStrip(RunReport& out, const sz::SizeResult& r, const ReportOptions& o) {
  out.page.Section("The rig during the trial");
  const auto track = [](const sz::FootReplay& f) {
    PlatformTrack t;
    t.t_s = f.t_s;
    t.x_m = f.x_m;
    t.z_m = f.z_m;
    t.stance = Bools(f.stance);
    return t;
  };
  AddRenderStrip(out, track(r.right), track(r.left), GeometryFromProfile(r.rig), "sizing_strip.png",
                 "the sizing replay (platform point placed in the workspace)", o);
}

void AddNotes(rp::Report& rep, const sz::SizeResult& r) {
  if (r.notes.empty() && r.trial.notes.empty()) return;
  std::vector<std::string> notes = r.trial.notes;
  notes.insert(notes.end(), r.notes.begin(), r.notes.end());
  rep.Section("Notes").Bullets(notes);
}

// The page, section by section; o.on_step after each picture.
RunReport Build(const sz::SizeResult& r, const ReportOptions& o) {
  if (r.x.sweep.empty() || r.z.sweep.empty()) throw InputError("sizing report: the result has no candidates");
  const std::function<void()> step = [&] {
    if (o.on_step) o.on_step();
  };
  const std::string trial = std::filesystem::path(r.trial.markers_file).filename().string();
  RunReport out("Actuator sizing: " + trial);
  rp::Report& rep = out.page;
  if (!r.passes)
    rep.Warning("Not every axis has a passing drivetrain, or the trajectory does not fit the workspace: see the "
                "selection and the candidates below.");
  AddSummary(rep, r);
  rep.Section("The paper's Table 1 beside ours");
  AddTable1(rep, r);
  rep.Section("Selection, with margins");
  AddSelection(rep, r);
  AddTimeFigures(out, r, o, step);
  AddEnvelopeFigures(out, r, o, step);
  AddRigStrip(out, r, o);
  rep.Section("Candidates");
  AddCandidates(rep, r, o.candidates_shown);
  rep.Section("Assumptions");
  AddAssumptions(rep, r);
  rep.Section("Unverified values the selection depends on");
  AddUnverifiedDependencies(rep, r);
  AddNotes(rep, r);
  return out;
}

}  // namespace

static const sz::AxisResult& AxisOf(const sz::SizeResult& r, const std::string& axis) {
  if (axis == "x") return r.x;
  if (axis == "z") return r.z;
  throw InputError("sizing report: axis \"" + axis + "\" (expected x or z)");
}

rp::Figure SizingTimeFigure(const sz::SizeResult& result, const std::string& axis, bool motor_side,
                            const ReportOptions& options) {
  return TimeFigure(result, AxisOf(result, axis), motor_side, options);
}

rp::Figure SizingEnvelopeFigure(const sz::SizeResult& result, const std::string& axis, const ReportOptions& options) {
  return EnvelopeFigure(result, AxisOf(result, axis), options);
}

RunReport BuildSizingReport(const sz::SizeResult& result, const ReportOptions& options) { return Build(result, options); }

std::vector<std::string> WriteSizingReport(const sz::SizeResult& result, const std::string& dir,
                                           const ReportOptions& options) {
  return WriteReportFiles(Build(result, options), dir);
}

}  // namespace forcebot::report_jobs
