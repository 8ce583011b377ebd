// candump parsing and capture decoding (see candump.hpp).
#include "control/can/candump.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>

#include "control/can/canopen.hpp"
#include "control/common/input_error.hpp"
#include "control/common/printable.hpp"

namespace forcebot::can {

namespace {

[[noreturn]] void Bad(const std::string& origin, int line, const std::string& why, const std::string& text) {
  throw InputError(origin + ":" + std::to_string(line) + ": malformed candump line (" + Printable(why, 80) + "): '" +
                   Printable(text, 80) + "' (expected '(<seconds>) <interface> <id>#<hex data>')");
}

// The line holds a CAN FD frame (`<id>##<flags><data>`).
bool IsFdLine(const std::string& text) {
  const size_t hash = text.find('#', text.find(')') == std::string::npos ? 0 : text.find(')'));
  return hash != std::string::npos && hash + 1 < text.size() && text[hash + 1] == '#';
}

// printf into a string of whatever length it needs (rows never cut short).
__attribute__((format(printf, 1, 2))) std::string Format(const char* fmt, ...) {
  va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string s(n > 0 ? size_t(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, again);
  va_end(again);
  return s;
}

bool IsHex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(uint8_t(c)) != 0; });
}

}  // namespace

bool ParseCandumpLine(const std::string& raw, int line_no, const std::string& origin, CandumpRecord* out) {
  std::string text = raw;
  while (!text.empty() && std::isspace(uint8_t(text.back()))) text.pop_back();
  size_t p = 0;
  while (p < text.size() && std::isspace(uint8_t(text[p]))) ++p;
  if (p == text.size() || text[p] == '#') return false;
  // (seconds)
  if (text[p] != '(') Bad(origin, line_no, "no '(' timestamp", text);
  const size_t close = text.find(')', p);
  if (close == std::string::npos) Bad(origin, line_no, "no ')' after the timestamp", text);
  const std::string ts = text.substr(p + 1, close - p - 1);
  if (ts.empty() || ts.find_first_not_of("0123456789.") != std::string::npos ||
      std::count(ts.begin(), ts.end(), '.') > 1) {
    Bad(origin, line_no, "timestamp '" + ts + "' is not <seconds>.<fraction>", text);
  }
  const double t_s = std::strtod(ts.c_str(), nullptr);
  // tokens after the timestamp
  std::vector<std::string> tok;
  size_t q = close + 1;
  while (q < text.size()) {
    while (q < text.size() && std::isspace(uint8_t(text[q]))) ++q;
    if (q >= text.size()) break;
    size_t e = q;
    while (e < text.size() && !std::isspace(uint8_t(text[e]))) ++e;
    tok.push_back(text.substr(q, e - q));
    q = e;
  }
  if (tok.size() < 2) Bad(origin, line_no, "missing interface or frame", text);
  if (tok.size() > 3 || (tok.size() == 3 && tok[2] != "T" && tok[2] != "R")) {
    Bad(origin, line_no, "unexpected text after the frame", text);
  }
  const std::string& fr = tok[1];
  const size_t hash = fr.find('#');
  if (hash == std::string::npos) Bad(origin, line_no, "no '#' between id and data", text);
  if (hash + 1 < fr.size() && fr[hash + 1] == '#') Bad(origin, line_no, "CAN FD frames are not supported", text);
  const std::string id = fr.substr(0, hash);
  const std::string data = fr.substr(hash + 1);
  if (!IsHex(id) || (id.size() != 3 && id.size() != 8)) {
    Bad(origin, line_no, "id '" + id + "' is not 3 or 8 hex digits", text);
  }
  CandumpRecord r;
  r.iface = tok[0];
  r.line = line_no;
  CanFrame& f = r.frame;
  f.t_s = t_s;
  const uint32_t v = uint32_t(std::strtoul(id.c_str(), nullptr, 16));
  if (id.size() == 3) {
    if (v > 0x7FF) Bad(origin, line_no, "11-bit id '" + id + "' above 0x7FF", text);
    f.id = v;
  } else {
    f.err = (v & 0x20000000u) != 0;  // CAN_ERR_FLAG
    f.ext = !f.err;
    f.id = v & 0x1FFFFFFFu;
  }
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    f.rtr = true;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      f.dlc = uint8_t(data[1] - '0');
    } else if (data.size() != 1) {
      Bad(origin, line_no, "remote frame '" + data + "' is not R or R<0-8>", text);
    }
  } else {
    if (data.size() % 2 != 0 || data.size() > 16 || (!data.empty() && !IsHex(data))) {
      Bad(origin, line_no, "data '" + data + "' is not 0..8 hex byte pairs", text);
    }
    f.dlc = uint8_t(data.size() / 2);
    for (size_t i = 0; i < f.dlc; ++i) f.data[i] = uint8_t(std::strtoul(data.substr(2 * i, 2).c_str(), nullptr, 16));
  }
  *out = r;
  return true;
}

std::vector<CandumpRecord> ParseCandump(std::istream& in, const std::string& origin, CandumpParseNotes* notes) {
  std::vector<CandumpRecord> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (notes && IsFdLine(line)) {
      if (notes->fd_lines++ == 0) notes->first_fd_line = n;
      continue;
    }
    CandumpRecord r;
    if (ParseCandumpLine(line, n, origin, &r)) out.push_back(r);
  }
  return out;
}

std::string FormatCandumpLine(const CanFrame& f, const std::string& iface) {
  char buf[96];
  int n = std::snprintf(buf, sizeof buf, "(%.6f) %s ", f.t_s, iface.c_str());
  if (f.err) {
    n += std::snprintf(buf + n, sizeof buf - size_t(n), "%08X#", f.id | 0x20000000u);
  } else if (f.ext) {
    n += std::snprintf(buf + n, sizeof buf - size_t(n), "%08X#", f.id);
  } else {
    n += std::snprintf(buf + n, sizeof buf - size_t(n), "%03X#", f.id);
  }
  if (f.rtr) {
    std::snprintf(buf + n, sizeof buf - size_t(n), f.dlc ? "R%d" : "R", f.dlc);
  } else {
    for (int i = 0; i < f.dlc; ++i) n += std::snprintf(buf + n, sizeof buf - size_t(n), "%02X", f.data[i]);
  }
  return buf;
}

// ---------------------------------------------------------------------------------------------------
namespace {

struct RawReading {
  double t_s;
  int16_t sg[6];
  uint16_t status;
  int line;
};

struct SensorTrack {
  std::string name;
  Foot foot;
  int base;
  ati::Calibration cal;
  int row = -1;                 // the matrix row last requested
  uint8_t row_parts[6] = {};    // which of the 3 reply frames of each row were seen
  bool have_a = false;
  uint16_t status = 0;
  int16_t sg[6] = {};
  std::vector<RawReading> raw;
  int unpaired = 0;
};

struct DriveTrack {
  const DriveLayout* L;
  cia402::DriveUnits units;
  DriveRow latest;
  uint8_t nmt = 0xFF;
};

struct BusTrack {
  const BusEntry* entry;
  std::vector<SensorTrack> sensors;
  std::vector<DriveTrack> drives;
};

void OnAti(SensorTrack& s, const CandumpRecord& r, const std::string& origin) {
  const CanFrame& f = r.frame;
  const int op = ati::OpcodeOf(f.id);
  switch (op) {
    case ati::kReadSg:
      if (f.dlc == 0) {  // the host's request
        if (s.have_a) ++s.unpaired;
        s.have_a = false;
      } else if (ati::DecodeSgA(f, s.status, s.sg)) {
        if (s.have_a) ++s.unpaired;
        s.have_a = true;
      }
      return;
    case ati::kReadSgB:
      if (!ati::DecodeSgB(f, s.sg)) return;
      if (!s.have_a) {
        ++s.unpaired;
        return;
      }
      s.have_a = false;
      if (!s.cal.Complete()) {
        throw InputError(origin + ":" + std::to_string(r.line) + ": READ_SG reply of ATI " + s.name + " (base 0x" +
                         [&] {
                           char b[8];
                           std::snprintf(b, sizeof b, "%02X", s.base);
                           return std::string(b);
                         }() +
                         ") before its calibration was complete in the capture (matrix rows, counts, units): "
                         "capture the rig's start-up too, or give the right --ati-base");
      }
      {
        RawReading raw;
        raw.t_s = f.t_s;
        std::copy(s.sg, s.sg + 6, raw.sg);
        raw.status = s.status;
        raw.line = r.line;
        s.raw.push_back(raw);
      }
      return;
    case ati::kReadMatrix:
    case ati::kReadMatrixB:
    case ati::kReadMatrixC:
      if (op == ati::kReadMatrix && f.dlc == 1) {
        s.row = f.data[0] <= 5 ? f.data[0] : -1;
        if (s.row >= 0) s.row_parts[s.row] = 0;
        return;
      }
      if (s.row >= 0 && ati::ApplyMatrixReply(f, s.row, s.cal)) {
        s.row_parts[s.row] |= uint8_t(1u << (op - ati::kReadMatrix));
        if (s.row_parts[s.row] == 0x7) s.cal.rows_received |= uint8_t(1u << s.row);
      }
      return;
    default:
      ati::ApplyInfoReply(f, s.cal);
      return;
  }
}

void OnDrive(DriveTrack& d, const CandumpRecord& r, std::vector<DriveRow>& rows) {
  const CanFrame& f = r.frame;
  const int node = d.L->node_id;
  DriveRow& x = d.latest;
  x.t_s = f.t_s;
  x.event.clear();
  if (f.id == canopen::EmcyId(node)) {
    canopen::Emcy e;
    if (!canopen::DecodeEmcy(f, e)) return;
    char b[96];
    std::snprintf(b, sizeof b, "emcy 0x%04X %s", e.code, canopen::EmcyCodeName(e.code));
    x.event = b;
    rows.push_back(x);
    return;
  }
  if (f.id == canopen::HeartbeatId(node)) {
    if (f.dlc < 1) return;
    const uint8_t s = f.data[0] & 0x7F;
    if (s != d.nmt) {
      d.nmt = s;
      x.event = std::string("nmt ") + canopen::NmtStateName(s);
      rows.push_back(x);
    }
    return;
  }
  for (const auto& p : d.L->tpdo) {
    if (f.id != canopen::TpdoId(p.number, node) || f.dlc != p.Bytes()) continue;
    const uint8_t* q = f.data;
    for (const PdoObjectInfo* o : p.objects) {
      switch (o->index) {
        case 0x6041:
          x.statusword = GetU16LE(q);
          x.state = cia402::DecodeStatusword(x.statusword);
          break;
        case 0x6064: x.position_m = d.units.CountsToMetres(int32_t(GetU32LE(q))); break;
        case 0x606C: x.velocity_mps = d.units.CountsPerSToMps(int32_t(GetU32LE(q))); break;
        case 0x60FD: x.digital_inputs = GetU32LE(q); break;
        default: break;
      }
      q += o->bits / 8;
    }
    rows.push_back(x);
    return;
  }
}

}  // namespace

namespace {

// The tracks of the chosen buses (all, or opt.bus): each sensor with its base id (opt.ati_base overrides), each
// drive with its units.
std::vector<BusTrack> MakeTracks(const DecodeOptions& opt) {
  std::vector<BusTrack> buses;
  for (const auto& e : opt.layout->buses) {
    if (!opt.bus.empty() && e.name != opt.bus && e.interface != opt.bus) continue;
    BusTrack b;
    b.entry = &e;
    for (const auto& a : e.ati) {
      SensorTrack s;
      s.name = a.name;
      s.foot = a.foot;
      auto it = opt.ati_base.find(a.foot);
      s.base = it != opt.ati_base.end() ? it->second : a.base_id;
      b.sensors.push_back(s);
    }
    for (const auto& d : e.drives) {
      DriveTrack t;
      t.L = &d;
      t.units = d.axis == Axis::kX ? opt.units_x : opt.units_z;
      t.latest.drive = d.name;
      t.latest.foot = d.foot;
      t.latest.axis = d.axis;
      b.drives.push_back(t);
    }
    buses.push_back(std::move(b));
  }
  if (buses.empty()) throw InputError("candump decode: no bus '" + opt.bus + "' in " + opt.layout->origin);
  return buses;
}

// A capture with no frame on any interface of the layout is an error naming what it saw.
void RequireFramesOnTheLayout(const std::vector<CandumpRecord>& records, const std::vector<BusTrack>& buses,
                              bool any_iface, const std::string& origin) {
  size_t on_layout = 0;
  for (const auto& r : records) {
    if (any_iface || std::any_of(buses.begin(), buses.end(),
                                 [&](const BusTrack& t) { return r.iface == t.entry->interface; }))
      ++on_layout;
  }
  if (on_layout > 0) return;
  std::string seen, want;
  for (const auto& r : records)
    if (seen.find(" " + r.iface + ",") == std::string::npos && seen.size() < 200) seen += " " + r.iface + ",";
  for (const auto& t : buses) want += (want.empty() ? "" : ", ") + t.entry->interface;
  if (!seen.empty()) seen.pop_back();
  throw InputError(origin + ": " +
                   (records.empty() ? std::string("no CAN frames in the capture (empty, or only comments)")
                                    : "none of its " + std::to_string(records.size()) +
                                          " frames is on an interface of the layout (" + want + "); seen:" +
                                          Printable(seen, 200) + ": give --bus NAME to decode them as that bus"));
}

enum class FrameUse { kUsed, kUnknown, kError };

// One frame of bus b: infrastructure (NMT, SYNC, host heartbeat, E-stop) is skipped, a sensor's or a drive's is
// decoded (SDO configuration traffic skipped).
FrameUse DecodeFrame(BusTrack& b, const CandumpRecord& r, const DecodeOptions& opt, DecodeResult& out) {
  const CanFrame& f = r.frame;
  if (f.err) return FrameUse::kError;
  if (f.ext || f.rtr) return FrameUse::kUnknown;
  if (f.id == canopen::kNmtId || (b.entry->sync && f.id == b.entry->sync_id) ||
      f.id == canopen::HeartbeatId(opt.layout->host_node_id) ||
      (b.entry->estop.present && f.id == b.entry->estop.id)) {
    return FrameUse::kUsed;
  }
  for (auto& s : b.sensors) {
    if (ati::BaseOf(f.id) == s.base) {
      OnAti(s, r, opt.origin);
      return FrameUse::kUsed;
    }
  }
  for (auto& d : b.drives) {
    const uint32_t n = uint32_t(d.L->node_id);
    if (f.id == canopen::SdoServerToClientId(int(n)) || f.id == canopen::SdoClientToServerId(int(n))) {
      return FrameUse::kUsed;  // configuration traffic
    }
    if (f.id == 0x080 + n || f.id == 0x700 + n || ((f.id & 0x7F) == n && f.id >= 0x180 && f.id < 0x580)) {
      OnDrive(d, r, out.drives);
      return FrameUse::kUsed;
    }
  }
  return FrameUse::kUnknown;
}

// One sensor's force rows (with the optional tare: the mean gauges of its first tare_seconds) and its notes.
void AddForceRows(const SensorTrack& s, const DecodeOptions& opt, DecodeResult& out) {
  for (int i = 0; i < 6 && s.cal.Complete(); ++i)
    for (int j = 0; j < 6; ++j)
      if (!std::isfinite(s.cal.matrix[i][j]))
        throw InputError(opt.origin + ": ATI " + s.name + ": the calibration matrix in the capture has a non-finite "
                         "value (row " + std::to_string(i) + ", gauge " + std::to_string(j) +
                         "): every force from it would be NaN");
  out.notes.push_back(Format("ATI %s base 0x%02X: serial '%s', calibration %u, units %s/%s, counts %u/%u, %zu readings%s",
                             s.name.c_str(), s.base, Printable(s.cal.serial, 8).c_str(), unsigned(s.cal.index),
                             ati::ForceUnitName(s.cal.force_unit), ati::TorqueUnitName(s.cal.torque_unit),
                             s.cal.counts_per_force, s.cal.counts_per_torque, s.raw.size(),
                             s.cal.Complete() ? "" : " (no complete calibration in the capture)"));
  if (s.unpaired) out.notes.push_back("ATI " + s.name + ": " + std::to_string(s.unpaired) + " unpaired reply halves skipped");
  double bias[6] = {0, 0, 0, 0, 0, 0};
  if (opt.tare_seconds > 0 && !s.raw.empty()) {
    const double t0 = s.raw.front().t_s;
    int n = 0;
    for (const auto& raw : s.raw) {
      if (raw.t_s - t0 > opt.tare_seconds) break;
      for (int j = 0; j < 6; ++j) bias[j] += raw.sg[j];
      ++n;
    }
    for (double& v : bias) v /= n;
    out.notes.push_back("ATI " + s.name + ": tare from " + std::to_string(n) + " readings");
  }
  for (const auto& raw : s.raw) {
    ForceRow fr;
    fr.t_s = raw.t_s;
    fr.foot = s.foot;
    fr.wrench = ati::ComputeWrench(s.cal, raw.sg, bias);
    fr.status = raw.status;
    fr.line = raw.line;
    out.forces.push_back(fr);
  }
}

}  // namespace

DecodeResult DecodeCandump(const std::vector<CandumpRecord>& records, const DecodeOptions& opt) {
  if (!opt.layout) throw InputError("candump decode: no bus layout");
  const std::string& origin = opt.origin;
  DecodeResult out;
  std::vector<BusTrack> buses = MakeTracks(opt);
  // With one bus chosen and no line on its interface, decode every line against it.
  bool any_iface = false;
  if (buses.size() == 1) {
    any_iface = std::none_of(records.begin(), records.end(),
                             [&](const CandumpRecord& r) { return r.iface == buses[0].entry->interface; });
    if (any_iface && !records.empty()) {
      out.notes.push_back("no line on " + buses[0].entry->interface + ": every line decoded as bus " +
                          buses[0].entry->name);
    }
  }
  size_t unknown = 0, errors = 0, backwards = 0;
  int first_backwards_line = 0;
  for (size_t i = 1; i < records.size(); ++i) {
    if (records[i].frame.t_s < records[i - 1].frame.t_s && backwards++ == 0) first_backwards_line = records[i].line;
  }
  RequireFramesOnTheLayout(records, buses, any_iface, origin);
  for (const auto& r : records) {
    BusTrack* b = nullptr;
    for (auto& t : buses) {
      if (any_iface || r.iface == t.entry->interface) b = &t;
    }
    const FrameUse use = b ? DecodeFrame(*b, r, opt, out) : FrameUse::kUnknown;
    if (use == FrameUse::kUnknown) ++unknown;
    if (use == FrameUse::kError) ++errors;
  }
  for (const auto& b : buses) {
    for (const auto& s : b.sensors) AddForceRows(s, opt, out);
  }
  std::stable_sort(out.forces.begin(), out.forces.end(),
                   [](const ForceRow& a, const ForceRow& b) { return a.t_s < b.t_s; });
  if (unknown) out.notes.push_back(std::to_string(unknown) + " frames of no known node skipped");
  if (errors) out.notes.push_back(std::to_string(errors) + " error frames skipped");
  if (backwards)
    out.notes.push_back("timestamps go backwards " + std::to_string(backwards) + " time(s), first at " + origin + ":" +
                        std::to_string(first_backwards_line) +
                        ": drive rows kept in capture order, force rows sorted by time");
  return out;
}

void WriteForcesCsv(const DecodeResult& r, std::ostream& out) {
  out << "t_s,foot,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,status\n";
  for (const auto& f : r.forces) {
    const ati::Wrench& w = f.wrench;
    out << Format("%.6f,%s,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,0x%04X\n", f.t_s, FootName(f.foot), w.fx_N, w.fy_N, w.fz_N,
                  w.tx_Nm, w.ty_Nm, w.tz_Nm, unsigned(f.status));
  }
}

void WriteDrivesCsv(const DecodeResult& r, std::ostream& out) {
  out << "t_s,drive,foot,axis,statusword,state,position_m,velocity_mps,digital_inputs,event\n";
  for (const auto& d : r.drives) {
    out << Format("%.6f,%s,%s,%s,0x%04X,%s,%.7f,%.6f,0x%08X,%s\n", d.t_s, d.drive.c_str(), FootName(d.foot),
                  AxisName(d.axis), unsigned(d.statusword), cia402::DriveStateName(d.state), d.position_m,
                  d.velocity_mps, unsigned(d.digital_inputs), d.event.c_str());
  }
}

}  // namespace forcebot::can
