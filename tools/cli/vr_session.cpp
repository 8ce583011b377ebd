// One VR link for one run (see vr_session.hpp).
#include "tools/cli/vr_session.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/vr/token.hpp"
#include "control/vr/urdf.hpp"
#include "tools/cli/trial_flags.hpp"

namespace forcebot::cli {

void AddVrFlags(CLI::App* cmd, VrFlags& f) {
  cmd->add_option("--vr-listen", f.listen,
                  "serve the VR link (forcebot-vr/1 WebSocket at /ws, the browser client at /) on HOST:PORT; port 0 = "
                  "any free port (printed, and in OUT/vr.json); any HOST other than 127.0.0.1 needs a token (FORCEBOT_VR_TOKEN, else the profile's vr.token_file)");
  cmd->add_option("--vr-rate", f.rate_hz, "VR state messages per second (1..1000)")->capture_default_str();
}

VrSession::VrSession(const VrFlags& f, const profile::RigProfile& prof, const std::string& out_dir, const char* who,
                     bool read_only)
    : out_dir_(out_dir), who_(who) {
  if (f.listen.empty()) return;
  vr::ServerOptions o;
  vr::ParseListen(f.listen, o.host, o.port);
  host_ = o.host;
  o.rate_hz = f.rate_hz;
  const vr::VrToken token = vr::ResolveVrToken(std::getenv("FORCEBOT_VR_TOKEN"), prof.vr.token_file);
  o.token = token.token;
  if (const char* origins = std::getenv("FORCEBOT_VR_ORIGINS")) {
    std::stringstream ss(origins);
    for (std::string s; std::getline(ss, s, ',');)
      if (!s.empty()) o.allowed_origins.push_back(s);
  }
  o.static_root = SourceDir() + "/tools/vr-client";
  o.read_only = read_only;
  o.rig_json = vr::RigDescriptionJson(prof);
  o.urdf = vr::RigUrdf(prof);
  link_ = std::make_unique<vr::VrLink>();
  server_ = std::make_unique<vr::VrServer>(*link_, o, vr::LimitsFromProfile(prof));
  server_->Start();
  WriteJson(false);
  std::cout << who_ << ": VR link forcebot-vr/1 on ws://" << host_ << ":" << server_->port() << "/ws, page http://"
            << host_ << ":" << server_->port() << "/" << std::endl;
}

VrSession::~VrSession() {
  if (server_) server_->Stop();
}

void VrSession::WriteJson(bool final_counts) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  const std::string port = std::to_string(server_->port());
  nlohmann::json j = {{"protocol", vr::kProtocol},
                      {"host", host_},
                      {"port", server_->port()},
                      {"ws", "ws://" + host_ + ":" + port + "/ws"},
                      {"page", "http://" + host_ + ":" + port + "/"}};
  if (final_counts) {
    const vr::ServerStats s = server_->stats();
    j["counts"] = {{"connections", s.connections},   {"http_requests", s.http_requests},
                   {"refused_401", s.refused_401},   {"refused_403", s.refused_403},
                   {"refused_503", s.refused_503},   {"messages_in", s.messages_in},
                   {"inputs_to_loop", s.inputs_to_loop}, {"errors_sent", s.errors_sent},
                   {"states_sent", s.states_sent},   {"rate_limited", s.rate_limited},
                   {"queue_full", s.queue_full},     {"too_big", s.too_big},
                   {"inputs_logged", link_->inputs().size()}, {"inputs_dropped", link_->inputs_dropped()}};
  }
  WriteFileChecked(out_dir_ + "/vr.json", j.dump(2) + "\n");
}

std::vector<std::string> VrSession::Finish() {
  if (!server_) return {};
  server_->Stop();
  WriteJson(true);
  const std::string csv = out_dir_ + "/vr_inputs.csv";
  std::string text = "t_s,kind,foot,value,vr_t_s,vr_contact,rig_stance\n";
  char line[160];
  for (const auto& c : link_->inputs()) {
    const char* kind = c.kind == vr::InputKind::kStepHeight ? "step_height_m"
                       : c.kind == vr::InputKind::kSlope    ? "slope_deg"
                                                            : "contact";
    std::snprintf(line, sizeof line, "%.3f,%s,%s,%.4f,%.3f,%d,%d\n", c.t_s, kind, c.foot == 0 ? "right" : "left",
                  c.value, c.vr_t_s, c.vr_contact ? 1 : 0, c.rig_stance ? 1 : 0);
    text += line;
  }
  WriteFileChecked(csv, text);
  return {out_dir_ + "/vr.json", csv};
}

}  // namespace forcebot::cli
