// `forcebot can plan` and `forcebot can decode`: the CAN bus layout of a rig profile (its `bus:` section).
//   can plan --profile P [--json]: the worst-case frames, bits per cycle and load of every bus; exit 0 within the
//     layout's load limit, 3 over it (with the suggestions: which frames to move or slow).
//   can decode --log capture.log --profile P [--ati-base right=0x..,left=0x..] [--bus NAME] [--tare-seconds S]
//     --out DIR: a `candump -l` capture of the rig's buses -> DIR/forces.csv (t_s,foot,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,
//     tz_Nm,status; one row per complete READ_SG reply, in the sensor's own axes, N and N·m from the capture's
//     unit codes, untared unless --tare-seconds) and DIR/drives.csv (drive states, positions and velocities in
//     the drive's direction, metres through the profile's drivetrain, EMCY / NMT events). A malformed line: exit 2
//     naming the file and line.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "control/can/bus_layout.hpp"
#include "control/can/bus_plan.hpp"
#include "control/can/can_json.hpp"
#include "control/can/candump.hpp"
#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/profile/profile_io.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/trial_flags.hpp"
#include "tools/output/output_dir.hpp"

namespace forcebot::cli {

namespace {

struct CanFlags {
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  bool json = false;
  std::string log;
  std::string ati_base;
  std::string bus;
  double tare_seconds = 0.0;
  std::string out;
};

// The profile (validated) and its bus layout (parsed from the same file, so errors name its lines).
struct ProfileAndLayout {
  profile::RigProfile profile;
  can::BusLayout layout;
};

ProfileAndLayout LoadProfileAndLayout(const std::string& path) {
  ProfileAndLayout r;
  r.profile = profile::LoadProfileOrThrow(path);
  if (r.profile.bus_yaml.empty()) {
    throw InputError(path + ": no `bus:` section (the CAN bus layout; control/can/default_bus.yaml is the default, "
                            "paste it into the profile)");
  }
  r.layout = can::LoadBusLayout(path);
  return r;
}

int RunPlan(const CanFlags& f) {
  const ProfileAndLayout pl = LoadProfileAndLayout(f.profile);
  const can::BusPlan plan = can::PlanBuses(pl.layout);
  const can::PlanCheck check = can::CheckPlan(pl.layout);
  if (f.json) {
    nlohmann::json j = can::PlanToJson(plan);
    j["profile"] = f.profile;
    j["ok"] = check.ok;
    j["problems"] = check.problems;
    j["suggestions"] = check.suggestions;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "forcebot can plan: " << f.profile << "\n" << can::PlanToText(plan);
    if (check.ok) {
      std::cout << "every bus is within the " << 100.0 * plan.load_limit << " % load limit\n";
    } else {
      for (const auto& p : check.problems) std::cout << "OVER BUDGET: " << p << "\n";
      std::cout << "suggestions (each alone brings its bus under the limit):\n";
      for (const auto& s : check.suggestions) std::cout << "  " << s << "\n";
    }
  }
  return check.ok ? 0 : 3;
}

// "right=0x11,left=0x12" -> {right: 0x11, left: 0x12}.
std::map<Foot, int> ParseAtiBase(const std::string& text) {
  std::map<Foot, int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('=');
    const std::string foot = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (foot != "right" && foot != "left") {
      throw InputError("--ati-base: '" + item + "': expected right=ID or left=ID (ID 0..0x7F, e.g. right=0x11)");
    }
    std::size_t used = 0;
    long id = -1;
    try {
      id = std::stol(value, &used, 0);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.empty() || used != value.size() || id < 0 || id > 0x7F) {
      throw InputError("--ati-base: '" + item + "': the base id must be an integer 0..0x7F (decimal or 0x hex)");
    }
    const Foot ft = foot == "right" ? Foot::kRight : Foot::kLeft;
    if (out.count(ft)) throw InputError("--ati-base: foot " + foot + " given twice");
    out[ft] = int(id);
  }
  return out;
}

can::cia402::DriveUnits UnitsOf(const profile::Drivetrain& d) {
  can::cia402::DriveUnits u;
  u.encoder_counts_per_rev = d.encoder_counts_per_rev;
  u.gear_ratio = d.gear_ratio;
  u.travel_per_rev_m = d.travel_per_rev_m;
  return u;
}

int RunDecode(const CanFlags& f) {
  const ProfileAndLayout pl = LoadProfileAndLayout(f.profile);
  std::error_code ec;
  if (std::filesystem::is_directory(f.log, ec))
    throw InputError(f.log + ": is a folder; expected a capture file written by `candump -l`");
  std::ifstream in(f.log);
  if (!in) throw InputError(f.log + ": cannot open the capture: " + std::strerror(errno));
  can::CandumpParseNotes parse_notes;
  const std::vector<can::CandumpRecord> records = can::ParseCandump(in, f.log, &parse_notes);
  if (in.bad()) throw InputError(f.log + ": read error: " + std::strerror(errno));
  can::DecodeOptions o;
  o.origin = f.log;
  o.layout = &pl.layout;
  o.bus = f.bus;
  if (!f.ati_base.empty()) o.ati_base = ParseAtiBase(f.ati_base);
  o.tare_seconds = f.tare_seconds;
  o.units_x = UnitsOf(pl.profile.x.drivetrain);
  o.units_z = UnitsOf(pl.profile.z.drivetrain);
  const can::DecodeResult r = can::DecodeCandump(records, o);

  output::OutputDir out(f.out);  // lock, work folder; committed below once both tables are written in full
  const std::string forces = out.Path() + "/forces.csv", drives = out.Path() + "/drives.csv";
  for (const auto& [path, write] : {std::pair<std::string, void (*)(const can::DecodeResult&, std::ostream&)>{
                                        forces, can::WriteForcesCsv},
                                    {drives, can::WriteDrivesCsv}}) {
    std::ofstream file(path);
    if (!file) throw WriteError(path, errno);
    write(r, file);
    CloseChecked(file, path);
  }
  for (const auto& input : {f.log, f.profile}) out.AddInput(input);
  out.Commit();
  PerFoot<std::size_t> per_foot;
  for (const auto& row : r.forces) ++per_foot[row.foot];
  std::cout << "forcebot can decode: " << f.log << ": " << records.size() << " frames\n"
            << "  force rows: " << per_foot[Foot::kRight] << " right, " << per_foot[Foot::kLeft] << " left ("
            << (f.tare_seconds > 0 ? "tared over the first " + std::to_string(f.tare_seconds) + " s" : "untared")
            << ", sensor axes)\n"
            << "  drive rows: " << r.drives.size() << "\n";
  for (const auto& n : r.notes) std::cout << "  " << n << "\n";
  if (parse_notes.fd_lines)
    std::cout << "  " << parse_notes.fd_lines << " CAN FD line(s) skipped (first at " << f.log << ":"
              << parse_notes.first_fd_line << "): the rig's buses are classic CAN\n";
  std::cout << "  wrote " << out.Final(forces) << "\n  wrote " << out.Final(drives) << "\n";
  return 0;
}

}  // namespace

void RegisterCan(CLI::App& app, Registry& registry) {
  auto flags = std::make_shared<CanFlags>();
  CLI::App* can = app.add_subcommand("can", "The CAN bus layout of a rig profile: load planning, capture decoding");
  can->require_subcommand(1);

  CLI::App* plan = can->add_subcommand(
      "plan", "Worst-case frames, bits per cycle and load of every bus of the profile's layout (exit 3 over budget)");
  plan->add_option("--profile", flags->profile, "rig profile with a `bus:` section")->capture_default_str();
  plan->add_flag("--json", flags->json, "print the plan as JSON");

  CLI::App* decode = can->add_subcommand(
      "decode", "Decode a `candump -l` capture of the rig's buses into DIR/forces.csv and DIR/drives.csv");
  decode->add_option("--log", flags->log, "the capture (candump -l)")->required();
  decode->add_option("--profile", flags->profile, "rig profile with a `bus:` section")->capture_default_str();
  decode->add_option("--ati-base", flags->ati_base, "sensor base ids if not the layout's: right=0x11,left=0x12");
  decode->add_option("--bus", flags->bus, "decode only this bus (layout name or interface)");
  decode->add_option("--tare-seconds", flags->tare_seconds, "bias from the first S seconds of readings (0: untared)")
      ->check(bounds::TareSeconds());
  decode->add_option("--out", flags->out, "output folder")->required();

  registry.Add("can", [flags, plan, decode]() -> int {
    if (plan->parsed()) return RunPlan(*flags);
    if (decode->parsed()) return RunDecode(*flags);
    throw InputError("can: expected a subcommand: plan or decode");
  });
}

}  // namespace forcebot::cli
