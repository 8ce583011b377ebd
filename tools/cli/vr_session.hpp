// `--vr-listen HOST:PORT` for every rig backend (and `forcebot vr-play`): one VR link for one run. It builds the
// link (a runtime::CycleHook the caller hands to its RigController, whichever backend), starts the WebSocket
// server thread, prints where it listens and writes OUT/vr.json {protocol, host, port, ws, page} before the loop;
// Finish() stops the server and rewrites vr.json with the server's counts, and writes OUT/vr_inputs.csv (every VR
// input as the loop took it, at its loop time: terrain, and contact beside the rig's own stance detection).
// The token for an address other than 127.0.0.1 comes from the environment (FORCEBOT_VR_TOKEN), else from the owner-only
// file the profile's vr.token_file names (control/vr/token.hpp). Extra allowed
// page origins: FORCEBOT_VR_ORIGINS (comma-separated).
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "control/profile/rig_profile.hpp"
#include "control/vr/link.hpp"
#include "control/vr/server.hpp"

namespace forcebot::cli {

struct VrFlags {
  std::string listen;         // "" off
  double rate_hz = 90;
};

void AddVrFlags(CLI::App* cmd, VrFlags& flags);

class VrSession {
 public:
  // flags.listen empty: off (hook() is nullptr). read_only: every client a viewer. Throws InputError.
  VrSession(const VrFlags& flags, const profile::RigProfile& profile, const std::string& out_dir, const char* who,
            bool read_only = false);
  ~VrSession();
  runtime::CycleHook* hook() noexcept { return link_.get(); }
  vr::VrLink* link() noexcept { return link_.get(); }
  // Stops the server; writes vr.json (with counts) and vr_inputs.csv. Returns the paths written.
  std::vector<std::string> Finish();

 private:
  std::unique_ptr<vr::VrLink> link_;
  std::unique_ptr<vr::VrServer> server_;
  std::string out_dir_, host_;
  const char* who_;
  void WriteJson(bool final_counts);
};

}  // namespace forcebot::cli
