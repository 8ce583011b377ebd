// The population sizing page (see population_report.hpp). Report time only.
#include "reports/pages/population_report.hpp"

#include <algorithm>
#include <map>

namespace forcebot::report_jobs {

namespace {

using reports::Cell;

const sizing::AxisEnvelope& AxisNamed(const sizing::Envelope& e, const std::string& axis) {
  return axis == "x" ? e.x : e.z;
}

std::string N(double v) { return sizing::FormatNumber(v); }

std::vector<const sizing::EnvelopeFigure*> FiguresOf(const sizing::AxisEnvelope& a) {
  std::vector<const sizing::EnvelopeFigure*> out;
  for (const sizing::EnvelopeFigure& f : a.figures)
    if (f.unit != "N" && f.unit != "m/s") out.push_back(&f);  // the motor-relevant demands on the figure
  if (!a.inertia_ratio_worst.values.empty()) out.push_back(&a.inertia_ratio_worst);
  return out;
}

std::string SelectionCell(const sizing::PopulationSelection& s, std::size_t n) {
  if (!s.found) return "none covers it";
  return s.motor + " + " + s.gearbox + " " + N(s.gear_ratio) + ":1, passes " + std::to_string(s.cases_passing) +
         " of " + std::to_string(n) + " cases";
}

}  // namespace

reports::Figure PopulationFigure(const sizing::Envelope& e, const std::string& axis) {
  const sizing::AxisEnvelope& a = AxisNamed(e, axis);
  reports::Figure fig;
  fig.title = "Axis " + axis + ": demand per case (" + sizing::PercentileName(e.percentile) + " and worst case as lines)";
  fig.columns = 2;
  fig.height_px = 760;
  std::map<std::string, std::size_t> trial_index;
  for (const sizing::CaseFigures& c : e.cases) trial_index.emplace(c.trial_file, trial_index.size());
  for (const sizing::EnvelopeFigure* f : FiguresOf(a)) {
    reports::Panel p;
    p.title = f->name;
    p.x = {"design user mass", "kg"};
    p.y = {f->name.substr(0, f->name.find(" (")), f->unit == "1" ? "-" : f->unit};
    std::vector<reports::PointSeries> series(trial_index.size());
    for (const auto& [trial, i] : trial_index) {
      series[i].label = trial.substr(trial.find_last_of('/') + 1);
      series[i].colour = reports::SeriesColour(i);
    }
    for (std::size_t k = 0; k < e.cases.size(); ++k) {
      reports::PointSeries& s = series[trial_index[e.cases[k].trial_file]];
      s.x.push_back(e.cases[k].design_mass_kg);
      s.y.push_back(f->values[k]);
    }
    for (auto& s : series) p.points.push_back(std::move(s));
    p.limits.push_back({f->worst, "worst " + N(f->worst) + " (" + f->worst_case + ")", reports::colours::kVermillion});
    p.limits.push_back({f->at_percentile, sizing::PercentileName(e.percentile) + " " + N(f->at_percentile), reports::colours::kGrey,
                        reports::Dash::kDotted});
    p.y.min = 0;
    p.y.max = 1.25 * f->worst;
    p.legend = reports::LegendPlace::kBelow;
    fig.panels.push_back(std::move(p));
  }
  return fig;
}

RunReport BuildPopulationReport(const sizing::Envelope& e) {
  RunReport r("Population sizing: " + std::to_string(e.cases.size()) + " cases");
  const std::string p = sizing::PercentileName(e.percentile);
  r.page.Section("Cases").Paragraph(
      "Each case is an independent forcebot size run of one trial scaled to one design user (the grf load model "
      "scales the measured GRF to the design user's mass). The envelope below is built from the cases' sizing.json "
      "alone, so cases sized on other hosts aggregate the same way.");
  std::vector<std::vector<Cell>> rows;
  for (const sizing::CaseFigures& c : e.cases)
    rows.push_back({c.name, N(c.design_mass_kg), N(c.subject_mass_kg), N(c.walking_speed_mps)});
  r.page.Table("Cases", {"case", "design user [kg]", "subject [kg]", "walking speed [m/s]"}, rows);
  for (const sizing::AxisEnvelope* a : {&e.x, &e.z}) {
    r.page.Section("Axis " + a->axis);
    std::vector<std::vector<Cell>> env;
    std::vector<const sizing::EnvelopeFigure*> figs;
    for (const sizing::EnvelopeFigure& f : a->figures) figs.push_back(&f);
    if (!a->inertia_ratio_worst.values.empty()) figs.push_back(&a->inertia_ratio_worst);
    for (const sizing::EnvelopeFigure* f : figs)
      env.push_back({f->name + " [" + f->unit + "]", N(f->worst), f->worst_case, N(f->at_percentile)});
    r.page.Table("Envelope, axis " + a->axis, {"demand", "worst case", "set by", p}, env,
                 "gearbox-output figures depend only on the rig's stages; the inertia ratio is the worst-case "
                 "selection's");
    r.page.KeyValues("Selection, axis " + a->axis,
                     {{"covers the worst case", SelectionCell(a->worst_case, e.cases.size()), "",
                       a->worst_case.found ? "min headroom " + N(100 * a->worst_case.min_margin) + " %" : "",
                       a->worst_case.found ? reports::Mark::kGood : reports::Mark::kBad},
                      {"covers " + p + " of the cases", SelectionCell(a->at_percentile, e.cases.size()), "",
                       a->at_percentile.found ? "min headroom " + N(100 * a->at_percentile.min_margin) + " %" : "",
                       a->at_percentile.found ? reports::Mark::kGood : reports::Mark::kBad}});
    r.Plot(PopulationFigure(e, a->axis), "population_" + a->axis + ".png",
           "Axis " + a->axis + ": each demand per case against the design user's mass, one colour per trial");
  }
  return r;
}

std::vector<std::string> WritePopulationReport(const sizing::Envelope& e, const std::string& dir) {
  return WriteReportFiles(BuildPopulationReport(e), dir);
}

}  // namespace forcebot::report_jobs
