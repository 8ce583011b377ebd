// The population sizing page (`forcebot size --manifest M` / `--aggregate DIR...`): report.html +
// report.md + PNGs in the population's output folder. Per axis: the envelope table (worst case, which
// case sets it, the percentile), the selections for the worst case and for the percentile, and one
// figure with the distribution of each demand over the cases (design-user mass across, one colour per
// trial, the worst case and the percentile as lines). Report time only.
#pragma once

#include <string>
#include <vector>

#include "design/size_run/population.hpp"
#include "reports/draw/plot.hpp"
#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs {

// Demand against design-user mass per case, one panel per figure of the axis ("x" or "z").
reports::Figure PopulationFigure(const sizing::Envelope& envelope, const std::string& axis);

RunReport BuildPopulationReport(const sizing::Envelope& envelope);

// Writes the page into dir; returns report.html, report.md, then the PNGs.
std::vector<std::string> WritePopulationReport(const sizing::Envelope& envelope, const std::string& dir);

}  // namespace forcebot::report_jobs
