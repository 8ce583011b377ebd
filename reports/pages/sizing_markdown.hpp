// sizing.md, the sizing run's plain-text summary (`forcebot size` writes it beside sizing.json, with or without
// the report page): the paper's Table 1 beside ours, the selection with margins, the first passing and closest
// failing candidates and why, the assumptions with the unverified ones marked. From the in-process result
// (design/size_run); the HTML page with its figures is sizing_report.hpp.
#pragma once

#include <string>

#include "design/size_run/size_job.hpp"

namespace forcebot::report_jobs {

std::string SizingMarkdown(const sizing::SizeResult& result);
// Writes dir/sizing.md (the folder created). Returns its path. Throws forcebot::InputError naming the file.
std::string WriteSizingMarkdown(const sizing::SizeResult& result, const std::string& dir);

}  // namespace forcebot::report_jobs
