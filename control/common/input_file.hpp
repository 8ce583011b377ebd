// Opening an input file at the edges: a directory or a device given where a file is expected gets its own
// message (naming the path and what was expected) instead of a parser's complaint about the first line.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include "control/common/input_error.hpp"

namespace forcebot {

// Throws InputError "<path>: <why>, expected <what>" unless path names a regular file (or a link to one).
// A path that does not exist passes: the caller's open then says "cannot open" as before.
inline void CheckInputFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return;
  if (std::filesystem::is_directory(st)) throw InputError(path + ": is a directory, expected " + what);
  if (!std::filesystem::is_regular_file(st)) throw InputError(path + ": not a regular file, expected " + what);
}

}  // namespace forcebot
