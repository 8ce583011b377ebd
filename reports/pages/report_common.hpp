// Pieces the run reports share (reports/pages: sizing, replay, render; fit next): the gantry geometry a
// rig profile implies, the four moments of a gait cycle and their render scenes, the velocity delay by
// cross-correlation, stride helpers and good/bad cells. Report time only (after a run, never in a loop).
// Lengths in metres in the rig frame (x forward, z up), times in seconds, forces in newtons.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "control/profile/rig_profile.hpp"
#include "reports/draw/plot.hpp"
#include "reports/draw/render.hpp"
#include "reports/draw/report.hpp"

namespace forcebot::report_jobs {

// Settings every run report takes.
struct ReportOptions {
  bool render = true;                 // the OSMesa strip (false: left out, said so on the page)
  int strip_width_px = 560, strip_height_px = 350;  // one render of the strip
  int figure_width_px = 1200;
  std::size_t candidates_shown = 8;   // sizing: passing and failing candidates listed per axis
  std::function<void()> on_step;      // called after each figure or render (a progress line)
};

// The drawing geometry of the rig a profile describes: the platforms' travel is the axes' hard travel.
reports::GantryGeometry GeometryFromProfile(const profile::RigProfile& rig);

// One platform's path, sample by sample (rig frame), with its phase (true = stance).
struct PlatformTrack {
  std::vector<double> t_s, x_m, z_m;
  std::vector<bool> stance;
  std::size_t size() const { return t_s.size(); }
};

// Heel strike, mid-stance, toe-off and mid-swing of one whole gait cycle, as sample indices:
// heel strike = a swing -> stance change, toe-off = the next stance -> swing change, the cycle ends at the
// following heel strike; mid-stance and mid-swing are the midpoints in time. The last whole cycle in the
// record is used (the trace behind each moment then has the most history). A record too short for a whole
// cycle (whole = false) uses its first heel strike and the toe-off after it (the swing then ends at the next
// heel strike or the record's end), else its first toe-off and the heel strike after it (the stance then
// ends at the record's end). [first, last] is the span the moments cover. found = false when the flags hold
// no stance-swing or swing-stance pair.
struct GaitMoments {
  bool found = false;
  bool whole = false;
  std::size_t heel_strike = 0, mid_stance = 0, toe_off = 0, mid_swing = 0;
  std::size_t first = 0, last = 0;
};
GaitMoments FindGaitMoments(const std::vector<bool>& stance);

// The scene at sample k of both tracks (same time base, same length): platforms at k, each trace the
// trace_samples before k (oldest first, every trace_stride-th sample).
reports::GantryScene SceneAt(const PlatformTrack& right, const PlatformTrack& left, std::size_t k,
                             const reports::GantryGeometry& rig, std::size_t trace_samples, std::size_t trace_stride,
                             int width_px, int height_px, const std::string& label);

// The four scenes of the report strip for the moments m of `foot` ("right" / "left", for the captions);
// labels name the moment, the foot and the time.
std::vector<reports::GantryScene> StripScenes(const PlatformTrack& right, const PlatformTrack& left,
                                              const GaitMoments& m, const reports::GantryGeometry& rig,
                                              int width_px, int height_px, const std::string& foot = "right");

// A report page and the images it names, each with the size it was made at (what the PNG must be).
struct ImageSpec {
  std::string file;
  int width_px = 0, height_px = 0;
};
struct RunReport {
  reports::Report page;
  std::vector<ImageSpec> images;
  explicit RunReport(const std::string& title) : page(title) {}
  // Renders the figure now (MathGL) and adds it to the page under file.
  void Plot(const reports::Figure& figure, const std::string& file, const std::string& caption);
  void Picture(const reports::Image& image, const std::string& file, const std::string& caption);
};

// The strip as a report picture (file name given): the right foot's moments, the left foot's when only it has
// a whole cycle (or the right foot has none at all); a warning on the page instead when neither foot changes
// phase twice or the GL context fails, a note when rendering is off. Calls options.on_step once.
void AddRenderStrip(RunReport& report, const PlatformTrack& right, const PlatformTrack& left,
                    const reports::GantryGeometry& rig, const std::string& file, const std::string& what,
                    const ReportOptions& options);

// Limit-line labels sit right of the axes at their line's height, so lines close together would write
// over each other: keeps the labels in the order given (the first has priority) and clears each label that
// would come within min_gap_em text heights of one already kept, in that panel's final layout.
void ThinLimitLabels(reports::Figure& figure, double min_gap_em = 1.15);

// "R88M-1L2K030T" from "R88M-1L2K030T (the paper's ...)", "PV90" from "Stealth PV90 inline ...": the first
// word of a catalog model that holds a digit (fallback when none does).
std::string ShortModel(const std::string& model, const std::string& fallback);

// Every stride-th element (the last one always kept), for dense series on plots.
std::vector<double> Every(const std::vector<double>& v, std::size_t stride);
std::vector<bool> Every(const std::vector<bool>& v, std::size_t stride);

// Writes dir/report.html, dir/report.md and the report's images (dir created). Returns report.html,
// report.md, then the image paths.
std::vector<std::string> WriteReportFiles(const RunReport& report, const std::string& dir);

// A cell marked good or bad.
reports::Cell Judged(const std::string& text, bool good);
// "≥ 0.95", "≤ 40 N": a target written for the tables.
std::string AtLeast(double v, const std::string& unit = "", int significant = 3);
std::string AtMost(double v, const std::string& unit = "", int significant = 3);
// A number as short as it reads well: integers as integers ("200000", "90"), others with 4 significant
// digits ("0.4045", "1.24"), an exponent only for very large or small magnitudes.
std::string ShortNumber(double v);
// A count ("7000", "0").
std::string Count(double v);
// FormatValue with a unit after it.
std::string WithUnit(double v, const std::string& unit, int significant = 3);

// printf-style formatting of one number for the pages (callers pass a literal format): a signed zero
// prints without its sign, and a negative number with a real minus sign (U+2212).
std::string Fmt(const char* fmt, double v);

}  // namespace forcebot::report_jobs
