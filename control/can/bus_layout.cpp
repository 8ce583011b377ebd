// Parsing and validation of the `bus:` section of the rig profile (see bus_layout.hpp, default_bus.yaml).
#include "control/can/bus_layout.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "control/common/input_error.hpp"

namespace forcebot::can {


namespace {

constexpr PdoObjectInfo kObjects[] = {
    {"controlword", 0x6040, 0, 16},     {"statusword", 0x6041, 0, 16},
    {"target_velocity", 0x60FF, 0, 32}, {"velocity_actual", 0x606C, 0, 32},
    {"position_actual", 0x6064, 0, 32}, {"digital_inputs", 0x60FD, 0, 32},
    {"mode_display", 0x6061, 0, 8},
};

// Where a YAML node sits, as "file:line:column".
std::string Where(const std::string& origin, const YAML::Node& n) {
  std::ostringstream o;
  o << origin;
  if (n.Mark().line >= 0) o << ":" << n.Mark().line + 1 << ":" << n.Mark().column + 1;
  return o.str();
}

class Reader {
 public:
  Reader(const std::string& origin, YAML::Node node, std::string path)
      : origin_(origin), node_(std::move(node)), path_(std::move(path)) {
    if (!node_.IsMap()) Fail(node_, path_, "expected a mapping");
  }
  ~Reader() noexcept(false) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& why) const {
    throw InputError(Where(origin_, at) + ": " + key + ": " + why);
  }
  std::string Key(const std::string& k) const { return path_ + "." + k; }
  bool Has(const std::string& k) const { return bool(node_[k]); }
  YAML::Node Get(const std::string& k) const {
    used_.insert(k);
    YAML::Node n = node_[k];
    if (!n) Fail(node_, Key(k), "missing");
    return n;
  }
  double Number(const std::string& k, double lo, double hi) const {
    YAML::Node n = Get(k);
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, Key(k), "expected a number, got '" + Scalar(n) + "'");
    }
    if (!(v >= lo && v <= hi)) {
      std::ostringstream o;
      o << "value " << v << " outside [" << lo << ", " << hi << "]";
      Fail(n, Key(k), o.str());
    }
    return v;
  }
  double Number(const std::string& k, double lo, double hi, double dflt) const {
    return Has(k) ? Number(k, lo, hi) : dflt;
  }
  long Integer(const std::string& k, long lo, long hi) const {
    YAML::Node n = Get(k);
    long v = 0;
    try {
      v = n.as<long>();
    } catch (const YAML::Exception&) {
      Fail(n, Key(k), "expected an integer (decimal or 0x hex), got '" + Scalar(n) + "'");
    }
    if (v < lo || v > hi) {
      std::ostringstream o;
      o << "value " << v << " outside [" << lo << ", " << hi << "]";
      Fail(n, Key(k), o.str());
    }
    return v;
  }
  long Integer(const std::string& k, long lo, long hi, long dflt) const {
    return Has(k) ? Integer(k, lo, hi) : dflt;
  }
  std::string String(const std::string& k) const {
    YAML::Node n = Get(k);
    if (!n.IsScalar() || n.Scalar().empty()) Fail(n, Key(k), "expected a non-empty string");
    return n.Scalar();
  }
  bool Bool(const std::string& k, bool dflt) const {
    if (!Has(k)) return dflt;
    YAML::Node n = Get(k);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(n, Key(k), "expected true or false, got '" + Scalar(n) + "'");
    }
  }
  // Every key must have been read: a typo is an error, not a silent default.
  void CheckNoUnknownKeys() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k)) Fail(kv.first, Key(k), "unknown key");
    }
  }
  const YAML::Node& node() const { return node_; }
  const std::string& origin() const { return origin_; }
  const std::string& path() const { return path_; }

 private:
  static std::string Scalar(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : "<not a scalar>"; }
  std::string origin_;
  YAML::Node node_;
  std::string path_;
  mutable std::set<std::string> used_;
};

Foot ParseFoot(const Reader& r) {
  const std::string s = r.String("foot");
  if (s == "right") return Foot::kRight;
  if (s == "left") return Foot::kLeft;
  r.Fail(r.Get("foot"), r.Key("foot"), "expected 'right' or 'left', got '" + s + "'");
}

std::vector<PdoLayout> ParsePdos(const Reader& parent, const std::string& key, bool tpdo) {
  std::vector<PdoLayout> out;
  if (!parent.Has(key)) return out;
  YAML::Node list = parent.Get(key);
  if (!list.IsSequence()) parent.Fail(list, parent.Key(key), "expected a list of PDOs");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string path = parent.Key(key) + "[" + std::to_string(i) + "]";
    Reader r(parent.origin(), list[i], path);
    PdoLayout p;
    p.number = int(r.Integer("number", 1, 4));
    p.every_cycles = int(r.Integer("every_cycles", 1, 240, 1));
    YAML::Node objs = r.Get("objects");
    if (!objs.IsSequence() || objs.size() == 0) r.Fail(objs, r.Key("objects"), "expected a non-empty list");
    for (size_t j = 0; j < objs.size(); ++j) {
      const std::string name = objs[j].IsScalar() ? objs[j].Scalar() : "";
      const PdoObjectInfo* info = FindPdoObject(name);
      if (!info) {
        r.Fail(objs[j], r.Key("objects") + "[" + std::to_string(j) + "]",
               "unknown object '" + name +
                   "' (known: controlword, target_velocity, statusword, position_actual, velocity_actual, "
                   "digital_inputs, mode_display)");
      }
      p.objects.push_back(info);
    }
    if (p.Bytes() > 8) {
      r.Fail(objs, r.Key("objects"), "maps " + std::to_string(p.Bytes()) + " bytes, a classic CAN PDO holds 8");
    }
    (void)tpdo;
    r.CheckNoUnknownKeys();
    out.push_back(p);
  }
  return out;
}

DriveLayout ParseDrive(const Reader& r) {
  DriveLayout d;
  d.name = r.String("name");
  d.node_id = int(r.Integer("node_id", 1, 127));
  d.foot = ParseFoot(r);
  const std::string axis = r.String("axis");
  if (axis == "x") {
    d.axis = Axis::kX;
  } else if (axis == "z") {
    d.axis = Axis::kZ;
  } else {
    r.Fail(r.Get("axis"), r.Key("axis"), "expected 'x' or 'z', got '" + axis + "'");
  }
  d.rpdo = ParsePdos(r, "rpdo", false);
  d.tpdo = ParsePdos(r, "tpdo", true);
  d.heartbeat_period_s = r.Number("heartbeat_period_s", 0.001, 65.535, d.heartbeat_period_s);
  d.heartbeat_timeout_s = r.Number("heartbeat_timeout_s", 0.001, 65.535, 2.5 * d.heartbeat_period_s);
  if (d.heartbeat_timeout_s <= d.heartbeat_period_s) {
    r.Fail(r.node(), r.Key("heartbeat_timeout_s"), "must be longer than heartbeat_period_s");
  }
  d.emcy_budget_hz = r.Number("emcy_budget_hz", 0.0, 1000.0, d.emcy_budget_hz);
  d.quick_stop_option = int(r.Integer("quick_stop_option", -32768, 32767, d.quick_stop_option));
  d.abort_connection_option = int(r.Integer("abort_connection_option", -32768, 32767, d.abort_connection_option));
  d.pdo_timeout_cycles = int(r.Integer("pdo_timeout_cycles", 1, 1000, d.pdo_timeout_cycles));
  d.direction = int(r.Integer("direction", -1, 1, d.direction));
  if (d.direction == 0) r.Fail(r.Get("direction"), r.Key("direction"), "expected 1 or -1");
  d.position_offset_m = r.Number("position_offset_m", -10.0, 10.0, d.position_offset_m);
  r.CheckNoUnknownKeys();
  auto need = [&](const PdoLayout* p, const char* obj, const char* where) {
    if (!p) r.Fail(r.node(), r.path(), std::string("no ") + where + " maps " + obj + " (the host needs it)");
  };
  need(d.RpdoWith(0x6040), "controlword", "rpdo");
  need(d.RpdoWith(0x60FF), "target_velocity", "rpdo");
  need(d.TpdoWith(0x6041), "statusword", "tpdo");
  need(d.TpdoWith(0x6064), "position_actual", "tpdo");
  std::set<int> nums;
  for (const auto& p : d.rpdo) {
    if (!nums.insert(p.number).second) r.Fail(r.node(), r.Key("rpdo"), "PDO number used twice");
  }
  nums.clear();
  for (const auto& p : d.tpdo) {
    if (!nums.insert(p.number).second) r.Fail(r.node(), r.Key("tpdo"), "PDO number used twice");
  }
  return d;
}

// rig_axes: [+x, +y, +z]: for rig x, y, z the signed sensor axis along it; a proper rotation.
void ParseRigAxes(const Reader& r, AtiLayout& a) {
  YAML::Node list = r.Get("rig_axes");
  const std::string key = r.Key("rig_axes");
  if (!list.IsSequence() || list.size() != 3) r.Fail(list, key, "expected three signed sensor axes, e.g. [+x, +y, +z]");
  bool used[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const std::string s = list[size_t(i)].IsScalar() ? list[size_t(i)].Scalar() : "";
    const int axis = s.size() == 2 ? int(std::string("xyz").find(s[1])) : -1;
    if ((s.size() != 2 || (s[0] != '+' && s[0] != '-')) || axis < 0 || axis > 2) {
      r.Fail(list[size_t(i)], key + "[" + std::to_string(i) + "]",
             "expected a signed sensor axis +x, -x, +y, -y, +z or -z, got '" + s + "'");
    }
    if (used[axis]) r.Fail(list[size_t(i)], key, "sensor axis " + s.substr(1) + " used twice");
    used[axis] = true;
    a.rig_from[i] = axis;
    a.rig_sign[i] = s[0] == '+' ? 1 : -1;
  }
  // Determinant of the signed permutation: sign of the permutation times the product of the signs.
  const int* p = a.rig_from;
  const int inversions = (p[0] > p[1]) + (p[0] > p[2]) + (p[1] > p[2]);
  const int det = (inversions % 2 ? -1 : 1) * a.rig_sign[0] * a.rig_sign[1] * a.rig_sign[2];
  if (det != 1) {
    r.Fail(list, key, "is a reflection (determinant -1), not a mounting: flip the sign of one axis");
  }
}

AtiLayout ParseAti(const Reader& r) {
  AtiLayout a;
  a.name = r.String("name");
  a.base_id = int(r.Integer("base_id", 0, 0x7F));
  a.foot = ParseFoot(r);
  a.poll_every_cycles = int(r.Integer("poll_every_cycles", 1, 1000, 1));
  a.calibration = int(r.Integer("calibration", 0, 15, 0));
  if (r.Has("rig_axes")) ParseRigAxes(r, a);
  r.CheckNoUnknownKeys();
  return a;
}

BusEntry ParseBus(const Reader& r) {
  BusEntry b;
  b.line = r.node().Mark().line + 1;
  b.name = r.String("name");
  b.interface = r.String("interface");
  b.bitrate_bps = r.Number("bitrate_bps", 10e3, 1e6);
  if (b.bitrate_bps != std::floor(b.bitrate_bps)) r.Fail(r.Get("bitrate_bps"), r.Key("bitrate_bps"), "not an integer");
  b.cycle_s = r.Number("cycle_s", 1e-4, 1.0);
  if (r.Has("sync")) {
    Reader s(r.origin(), r.Get("sync"), r.Key("sync"));
    b.sync = s.Bool("enabled", true);
    b.sync_id = uint32_t(s.Integer("id", 1, 0x7FF, 0x080));
    b.sync_every_cycles = int(s.Integer("every_cycles", 1, 1000, 1));
    s.CheckNoUnknownKeys();
  }
  if (r.Has("estop")) {
    Reader e(r.origin(), r.Get("estop"), r.Key("estop"));
    b.estop.present = true;
    b.estop.id = uint32_t(e.Integer("id", 1, 0x7FF));
    b.estop.dlc = int(e.Integer("dlc", 1, 8, 1));
    b.estop.period_s = e.Number("period_s", 0.001, 10.0, 0.1);
    b.estop.missed_periods = int(e.Integer("missed_periods", 1, 100, 2));
    e.CheckNoUnknownKeys();
  }
  if (r.Has("drives")) {
    YAML::Node list = r.Get("drives");
    if (!list.IsSequence()) r.Fail(list, r.Key("drives"), "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      b.drives.push_back(ParseDrive(Reader(r.origin(), list[i], r.Key("drives") + "[" + std::to_string(i) + "]")));
    }
  }
  if (r.Has("ati")) {
    YAML::Node list = r.Get("ati");
    if (!list.IsSequence()) r.Fail(list, r.Key("ati"), "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      b.ati.push_back(ParseAti(Reader(r.origin(), list[i], r.Key("ati") + "[" + std::to_string(i) + "]")));
    }
  }
  r.CheckNoUnknownKeys();
  return b;
}

}  // namespace

int PdoLayout::Bytes() const {
  int bits = 0;
  for (const auto* o : objects) bits += o->bits;
  return (bits + 7) / 8;
}

const PdoObjectInfo* FindPdoObject(const std::string& name) {
  for (const auto& o : kObjects) {
    if (name == o.name) return &o;
  }
  return nullptr;
}
const PdoObjectInfo* FindPdoObject(uint16_t index, uint8_t sub) {
  for (const auto& o : kObjects) {
    if (o.index == index && o.sub == sub) return &o;
  }
  return nullptr;
}

const PdoLayout* DriveLayout::TpdoWith(uint16_t index) const {
  for (const auto& p : tpdo) {
    for (const auto* o : p.objects) {
      if (o->index == index) return &p;
    }
  }
  return nullptr;
}
const PdoLayout* DriveLayout::RpdoWith(uint16_t index) const {
  for (const auto& p : rpdo) {
    for (const auto* o : p.objects) {
      if (o->index == index) return &p;
    }
  }
  return nullptr;
}

void AtiLayout::SensorToRig(const double s[6], double r[6]) const {
  for (int i = 0; i < 3; ++i) {
    r[i] = rig_sign[i] * s[rig_from[i]];
    r[3 + i] = rig_sign[i] * s[3 + rig_from[i]];
  }
}

void AtiLayout::RigToSensor(const double r[6], double s[6]) const {
  for (int i = 0; i < 3; ++i) {
    s[rig_from[i]] = rig_sign[i] * r[i];
    s[3 + rig_from[i]] = rig_sign[i] * r[3 + i];
  }
}

const BusEntry* BusLayout::FindBus(const std::string& name_or_interface) const {
  for (const auto& b : buses) {
    if (b.name == name_or_interface || b.interface == name_or_interface) return &b;
  }
  return nullptr;
}

BusLayout ParseBusLayout(const YAML::Node& bus_section, const std::string& origin) {
  Reader r(origin, bus_section, "bus");
  BusLayout L;
  L.origin = origin;
  L.load_limit = r.Number("load_limit", 0.05, 1.0, L.load_limit);
  L.host_node_id = int(r.Integer("host_node_id", 1, 127, L.host_node_id));
  L.host_heartbeat_period_s = r.Number("host_heartbeat_period_s", 0.001, 65.535, L.host_heartbeat_period_s);
  L.host_heartbeat_timeout_s =
      r.Number("host_heartbeat_timeout_s", 0.001, 65.535, 3.0 * L.host_heartbeat_period_s);
  if (L.host_heartbeat_timeout_s <= L.host_heartbeat_period_s) {
    r.Fail(r.node(), r.Key("host_heartbeat_timeout_s"), "must be longer than host_heartbeat_period_s");
  }
  YAML::Node list = r.Get("buses");
  if (!list.IsSequence() || list.size() == 0) r.Fail(list, r.Key("buses"), "expected a non-empty list");
  for (size_t i = 0; i < list.size(); ++i) {
    L.buses.push_back(ParseBus(Reader(origin, list[i], r.Key("buses") + "[" + std::to_string(i) + "]")));
  }
  r.CheckNoUnknownKeys();
  const auto problems = ValidateBusLayout(L);
  if (!problems.empty()) {
    std::string msg = origin + ": bus layout:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw InputError(msg);
  }
  return L;
}

BusLayout ParseBusLayoutText(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(origin + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax: " + e.msg);
  }
  if (!root.IsMap() || !root["bus"]) throw InputError(origin + ": no top-level 'bus:' section");
  return ParseBusLayout(root["bus"], origin);
}

BusLayout LoadBusLayout(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseBusLayoutText(ss.str(), path);
}

std::vector<std::string> ValidateBusLayout(const BusLayout& L) {
  std::vector<std::string> problems;
  std::set<std::string> names;
  std::map<std::pair<Foot, Axis>, std::string> drive_of;  // (foot, axis) -> drive
  std::map<Foot, std::string> ati_of;                     // foot -> sensor
  std::set<std::string> bus_names, interfaces;
  int estops = 0;
  for (const auto& b : L.buses) {
    if (!bus_names.insert(b.name).second) problems.push_back("bus name '" + b.name + "' used twice");
    if (!interfaces.insert(b.interface).second) problems.push_back("interface '" + b.interface + "' used twice");
    // id -> owner, for collision checks on this bus
    std::map<uint32_t, std::string> ids;
    auto claim = [&](uint32_t id, const std::string& who) {
      auto it = ids.find(id);
      if (it != ids.end() && it->second != who) {
        std::ostringstream o;
        o << "bus " << b.name << ": frame id 0x" << std::hex << id << std::dec << " used by both " << it->second
          << " and " << who;
        problems.push_back(o.str());
      } else {
        ids[id] = who;
      }
    };
    if (b.sync) claim(b.sync_id, "sync");
    claim(0x000, "nmt");
    claim(0x700 + uint32_t(L.host_node_id), "host heartbeat");
    if (b.estop.present) {
      ++estops;
      claim(b.estop.id, "estop");
    }
    std::set<int> nodes;
    for (const auto& d : b.drives) {
      if (!names.insert(d.name).second) problems.push_back("device name '" + d.name + "' used twice");
      if (!nodes.insert(d.node_id).second) {
        problems.push_back("bus " + b.name + ": node id " + std::to_string(d.node_id) + " used twice");
      }
      if (d.node_id == L.host_node_id) {
        problems.push_back("drive " + d.name + ": node id " + std::to_string(d.node_id) + " is the host's");
      }
      const auto key = std::make_pair(d.foot, d.axis);
      if (drive_of.count(key)) {
        problems.push_back(std::string("foot ") + FootName(d.foot) + " axis " + AxisName(d.axis) +
                           " driven by both " + drive_of[key] + " and " + d.name);
      }
      drive_of[key] = d.name;
      const uint32_t n = uint32_t(d.node_id);
      claim(0x080 + n, d.name + " emcy");
      claim(0x580 + n, d.name + " sdo");
      claim(0x600 + n, d.name + " sdo");
      claim(0x700 + n, d.name + " heartbeat");
      for (const auto& p : d.tpdo) claim(0x180 + 0x100 * uint32_t(p.number - 1) + n, d.name + " tpdo");
      for (const auto& p : d.rpdo) claim(0x200 + 0x100 * uint32_t(p.number - 1) + n, d.name + " rpdo");
    }
    for (const auto& a : b.ati) {
      if (!names.insert(a.name).second) problems.push_back("device name '" + a.name + "' used twice");
      if (ati_of.count(a.foot)) {
        problems.push_back(std::string("foot ") + FootName(a.foot) + " has two ATI sensors: " + ati_of[a.foot] +
                           " and " + a.name);
      }
      ati_of[a.foot] = a.name;
      for (uint32_t op = 0; op < 16; ++op) claim((uint32_t(a.base_id) << 4) | op, a.name);
    }
  }
  if (estops > 1) problems.push_back("more than one E-stop receiver");
  return problems;
}

}  // namespace forcebot::can
