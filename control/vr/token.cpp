// Where the VR link's token comes from (see token.hpp).
#include "control/vr/token.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "control/common/input_error.hpp"

namespace forcebot::vr {

namespace {

void CheckToken(const std::string& token, const std::string& where) {
  if (token.empty()) throw InputError(where + ": the VR token is empty");
  for (char c : token)
    if (c <= ' ' || c > '~')
      throw InputError(where + ": the VR token has a character outside printable ASCII (or a space)");
  if (token.size() < kMinVrTokenChars)
    throw InputError(where + ": the VR token has " + std::to_string(token.size()) + " characters; at least " +
                     std::to_string(kMinVrTokenChars) + " are needed");
}

std::string ReadTokenFile(const std::string& path) {
  const std::string where = "vr.token_file " + path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(where + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(where + ": not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw InputError(where + ": readable or writable by group or others (mode " + mode + "); chmod 600 it");
  }
  std::ifstream in(path);
  std::string token;
  if (!in || !std::getline(in, token)) throw InputError(where + ": cannot read a first line");
  if (!token.empty() && token.back() == '\r') token.pop_back();
  CheckToken(token, where);
  return token;
}

}  // namespace

VrToken ResolveVrToken(const char* env_value, const std::string& token_file) {
  VrToken t;
  if (env_value) {
    t.token = env_value;
    t.source = "FORCEBOT_VR_TOKEN";
    CheckToken(t.token, t.source);
  } else if (!token_file.empty()) {
    t.token = ReadTokenFile(token_file);
    t.source = token_file;
  }
  return t;
}

}  // namespace forcebot::vr
