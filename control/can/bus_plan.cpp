// Bus-load planning (see bus_plan.hpp for the frame-length law).
#include "control/can/bus_plan.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "control/common/input_error.hpp"

namespace forcebot::can {

int WorstCaseFrameBits(int dlc) {
  const int n = dlc < 0 ? 0 : (dlc > 8 ? 8 : dlc);
  // bits(n) = 8 n + 47 + floor((34 + 8 n - 1) / 4)
  return 8 * n + 47 + (34 + 8 * n - 1) / 4;
}

namespace {

PlannedFrame Frame(std::string name, std::string owner, uint32_t id, int dlc, double per_cycle) {
  PlannedFrame f;
  f.name = std::move(name);
  f.owner = std::move(owner);
  f.id = id;
  f.dlc = dlc;
  f.per_cycle = per_cycle;
  f.worst_bits = WorstCaseFrameBits(dlc);
  return f;
}

BusPlanEntry PlanBus(const BusLayout& L, const BusEntry& b) {
  BusPlanEntry e;
  e.name = b.name;
  e.interface = b.interface;
  e.bitrate_bps = b.bitrate_bps;
  e.cycle_s = b.cycle_s;
  const double c = b.cycle_s;
  if (b.sync) e.frames.push_back(Frame("sync", "sync", b.sync_id, 0, 1.0 / b.sync_every_cycles));
  e.frames.push_back(Frame("host heartbeat", "host", 0x700 + uint32_t(L.host_node_id), 1,
                           c / L.host_heartbeat_period_s));
  if (b.estop.present) e.frames.push_back(Frame("estop heartbeat", "estop", b.estop.id, b.estop.dlc, c / b.estop.period_s));
  for (const auto& d : b.drives) {
    const uint32_t n = uint32_t(d.node_id);
    for (const auto& p : d.rpdo) {
      e.frames.push_back(Frame(d.name + " rpdo" + std::to_string(p.number), d.name,
                               0x200 + 0x100 * uint32_t(p.number - 1) + n, p.Bytes(), 1.0 / p.every_cycles));
    }
    for (const auto& p : d.tpdo) {
      // A TPDO of transmission type n answers every n-th SYNC.
      const double syncs_per_cycle = b.sync ? 1.0 / b.sync_every_cycles : 1.0;
      e.frames.push_back(Frame(d.name + " tpdo" + std::to_string(p.number), d.name,
                               0x180 + 0x100 * uint32_t(p.number - 1) + n, p.Bytes(),
                               syncs_per_cycle / p.every_cycles));
    }
    e.frames.push_back(Frame(d.name + " heartbeat", d.name, 0x700 + n, 1, c / d.heartbeat_period_s));
    if (d.emcy_budget_hz > 0) e.frames.push_back(Frame(d.name + " emcy", d.name, 0x080 + n, 8, c * d.emcy_budget_hz));
  }
  for (const auto& a : b.ati) {
    const double k = 1.0 / a.poll_every_cycles;
    const uint32_t base = uint32_t(a.base_id) << 4;
    e.frames.push_back(Frame(a.name + " read_sg request", a.name, base | 0x0, 0, k));
    e.frames.push_back(Frame(a.name + " read_sg reply A", a.name, base | 0x0, 8, k));
    e.frames.push_back(Frame(a.name + " read_sg reply B", a.name, base | 0x1, 6, k));
  }
  for (const auto& f : e.frames) e.worst_bits_per_cycle += f.BitsPerCycle();
  e.load = e.worst_bits_per_cycle / (b.bitrate_bps * b.cycle_s);
  return e;
}

std::string Pct(double load) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * load);
  return buf;
}

}  // namespace

BusPlan PlanBuses(const BusLayout& layout) {
  BusPlan plan;
  plan.load_limit = layout.load_limit;
  for (const auto& b : layout.buses) plan.buses.push_back(PlanBus(layout, b));
  return plan;
}

namespace {

double LoadOf(const BusLayout& L, size_t k) { return PlanBus(L, L.buses[k]).load; }

// 1. Move a node (sensor or drive) of bus i to another bus, if both stay under the limit.
void SuggestMoves(const BusLayout& layout, size_t i, const BusPlanEntry& pb, double limit, PlanCheck& out) {
  const BusEntry& b = layout.buses[i];
  auto suggest = [&](const char* what, const std::string& name, size_t j, double li, double lj) {
    if (li <= limit && lj <= limit) {
      out.suggestions.push_back(std::string("move ") + what + " " + name + " to " + layout.buses[j].interface + " (" +
                                pb.name + ": " + Pct(pb.load) + " -> " + Pct(li) + ", " + layout.buses[j].name +
                                " -> " + Pct(lj) + ")");
    }
  };
  for (size_t j = 0; j < layout.buses.size(); ++j) {
    if (j == i) continue;
    for (size_t a = 0; a < b.ati.size(); ++a) {
      BusLayout L = layout;
      L.buses[j].ati.push_back(L.buses[i].ati[a]);
      L.buses[i].ati.erase(L.buses[i].ati.begin() + long(a));
      suggest("ATI", b.ati[a].name, j, LoadOf(L, i), LoadOf(L, j));
    }
    for (size_t d = 0; d < b.drives.size(); ++d) {
      BusLayout L = layout;
      L.buses[j].drives.push_back(L.buses[i].drives[d]);
      L.buses[i].drives.erase(L.buses[i].drives.begin() + long(d));
      suggest("drive", b.drives[d].name, j, LoadOf(L, i), LoadOf(L, j));
    }
  }
}

// 2. Poll a sensor of bus i less often: the smallest divisor that fits.
void SuggestSlowerPolls(const BusLayout& layout, size_t i, const BusPlanEntry& pb, double limit, PlanCheck& out) {
  const BusEntry& b = layout.buses[i];
  for (size_t a = 0; a < b.ati.size(); ++a) {
    for (int n = b.ati[a].poll_every_cycles + 1; n <= 10; ++n) {
      BusLayout L = layout;
      L.buses[i].ati[a].poll_every_cycles = n;
      const double li = LoadOf(L, i);
      if (li <= limit) {
        out.suggestions.push_back("poll ATI " + b.ati[a].name + " every " + std::to_string(n) + " cycles (" +
                                  pb.name + ": " + Pct(pb.load) + " -> " + Pct(li) + ")");
        break;
      }
    }
  }
}

// 3. Send a PDO of bus i less often: the first of 2, 5, 10, 20 cycles that fits.
void SuggestSlowerPdos(const BusLayout& layout, size_t i, const BusPlanEntry& pb, double limit, PlanCheck& out) {
  const BusEntry& b = layout.buses[i];
  for (size_t d = 0; d < b.drives.size(); ++d) {
    for (int dir = 0; dir < 2; ++dir) {
      const auto& pdos = dir == 0 ? b.drives[d].tpdo : b.drives[d].rpdo;
      for (size_t p = 0; p < pdos.size(); ++p) {
        for (int n : {2, 5, 10, 20}) {
          if (n <= pdos[p].every_cycles) continue;
          BusLayout L = layout;
          auto& lp = dir == 0 ? L.buses[i].drives[d].tpdo[p] : L.buses[i].drives[d].rpdo[p];
          lp.every_cycles = n;
          const double li = LoadOf(L, i);
          if (li <= limit) {
            out.suggestions.push_back("send " + b.drives[d].name + (dir == 0 ? " tpdo" : " rpdo") +
                                      std::to_string(pdos[p].number) + " every " + std::to_string(n) + " cycles (" +
                                      pb.name + ": " + Pct(pb.load) + " -> " + Pct(li) + ")");
            break;
          }
        }
      }
    }
  }
}

}  // namespace

PlanCheck CheckPlan(const BusLayout& layout, double limit) {
  if (limit <= 0) limit = layout.load_limit;
  PlanCheck out;
  const BusPlan plan = PlanBuses(layout);
  for (size_t i = 0; i < plan.buses.size(); ++i) {
    const auto& pb = plan.buses[i];
    if (pb.load <= limit) continue;
    out.ok = false;
    out.problems.push_back("bus " + pb.name + " (" + pb.interface + "): worst-case load " + Pct(pb.load) +
                           " is over the " + Pct(limit) + " limit (" +
                           std::to_string(int(std::lround(pb.worst_bits_per_cycle))) + " bits per " +
                           std::to_string(pb.cycle_s * 1e3).substr(0, 5) + " ms cycle at " +
                           std::to_string(int(pb.bitrate_bps / 1000)) + " kbit/s)");
    SuggestMoves(layout, i, pb, limit, out);
    SuggestSlowerPolls(layout, i, pb, limit, out);
    SuggestSlowerPdos(layout, i, pb, limit, out);
    if (out.suggestions.empty()) {
      out.suggestions.push_back("no single change brings bus " + pb.name +
                                " under the limit: split its nodes over more buses, lengthen cycle_s, "
                                "or slow several frames");
    }
  }
  return out;
}

void RequireWithinBudget(const BusLayout& layout) {
  const PlanCheck check = CheckPlan(layout);
  if (check.ok) return;
  std::string m = layout.origin + ": the bus layout is over its load budget, the rig does not start:";
  for (const auto& p : check.problems) m += "\n  " + p;
  m += "\n  suggestions:";
  for (const auto& s : check.suggestions) m += "\n    " + s;
  throw InputError(m);
}

std::string PlanToText(const BusPlan& plan) {
  std::ostringstream o;
  char line[200];
  for (const auto& b : plan.buses) {
    std::snprintf(line, sizeof line, "bus %s (%s): %.0f kbit/s, cycle %.3f ms\n", b.name.c_str(),
                  b.interface.c_str(), b.bitrate_bps / 1e3, b.cycle_s * 1e3);
    o << line;
    std::snprintf(line, sizeof line, "  %-32s %6s %4s %10s %6s %10s\n", "frame", "id", "dlc", "per_cycle", "bits",
                  "bits/cycle");
    o << line;
    for (const auto& f : b.frames) {
      std::snprintf(line, sizeof line, "  %-32s 0x%03X %4d %10.4f %6d %10.2f\n", f.name.c_str(), f.id, f.dlc,
                    f.per_cycle, f.worst_bits, f.BitsPerCycle());
      o << line;
    }
    std::snprintf(line, sizeof line, "  worst case %.2f bits per cycle = %.1f %% load (limit %.0f %%)\n",
                  b.worst_bits_per_cycle, 100 * b.load, 100 * plan.load_limit);
    o << line;
  }
  return o.str();
}

}  // namespace forcebot::can
