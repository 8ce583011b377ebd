// Simulated ATI NETCANOEM sensor (see sim_ati.hpp).
#include "control/can/sim_ati.hpp"

#include <cmath>
#include <cstring>
#include <utility>

namespace forcebot::can::ati {

Calibration MakeDemoCalibration(const char* serial, uint8_t force_unit, uint8_t torque_unit) {
  Calibration c;
  c.counts_per_force = 1000000;
  c.counts_per_torque = 1000000;
  c.force_unit = force_unit;
  c.torque_unit = torque_unit;
  // The matrix is given per unit of the sensor: ~0.1 force unit and ~4e-3 torque unit per gauge count.
  // C = S (I + 0.12 B), |B_ij| <= 1, so ||0.12 B||_2 <= 0.72 < 1: always invertible.
  for (int i = 0; i < 6; ++i) {
    const double s = (i < 3 ? 0.1 : 4e-3) * (i < 3 ? c.counts_per_force : c.counts_per_torque);
    for (int j = 0; j < 6; ++j) {
      const double b = std::sin(1.7 * i + 2.3 * j + 0.5);
      c.matrix[i][j] = float(s * ((i == j ? 1.0 : 0.0) + 0.12 * b));
    }
  }
  std::strncpy(c.serial, serial, 8);
  c.serial[8] = 0;
  c.fw_major = 2;
  c.fw_minor = 1;
  c.fw_build = 17;
  c.rows_received = 0x3F;
  c.counts_received = c.units_received = true;
  return c;
}

namespace {

// The sensor's side of the wire, written from the protocol table (ati_netcan.hpp) on its own, not with the
// host's codec: the simulated sensor and the host must agree because both follow the document, so a layout
// mistake in either shows as a wrong reading in the tests instead of cancelling out.
// A reply of `n` bytes to opcode `op`; Be16/Be32 append big-endian fields.
struct Reply {
  CanFrame f;
  Reply(int base_id, int op) { f.id = (uint32_t(base_id) << 4) | uint32_t(op); }
  Reply& Be16(uint16_t v) {
    f.data[f.dlc++] = uint8_t(v >> 8);
    f.data[f.dlc++] = uint8_t(v & 0xFF);
    return *this;
  }
  Reply& Be32(uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) f.data[f.dlc++] = uint8_t((v >> shift) & 0xFF);
    return *this;
  }
  Reply& Byte(uint8_t v) {
    f.data[f.dlc++] = v;
    return *this;
  }
};

uint32_t FloatBits(float x) {
  uint32_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

// Gauss-Jordan inverse with partial pivoting. Returns false if singular.
bool Invert6(const float a_in[6][6], double inv[6][6]) {
  double a[6][12];
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      a[i][j] = a_in[i][j];
      a[i][j + 6] = i == j ? 1.0 : 0.0;
    }
  }
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r) {
      if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
    }
    if (std::fabs(a[p][c]) < 1e-300) return false;
    if (p != c) {
      for (int j = 0; j < 12; ++j) std::swap(a[p][j], a[c][j]);
    }
    const double d = a[c][c];
    for (int j = 0; j < 12; ++j) a[c][j] /= d;
    for (int r = 0; r < 6; ++r) {
      if (r == c) continue;
      const double m = a[r][c];
      for (int j = 0; j < 12; ++j) a[r][j] -= m * a[c][j];
    }
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) inv[i][j] = a[i][j + 6];
  }
  return true;
}
}  // namespace

SimAti::SimAti(SimAtiConfig config) : config_(std::move(config)) {
  Invert6(config_.cal.matrix, inv_);
  SetWrench(Wrench{});
}

void SimAti::SetWrench(const Wrench& w_si) {
  const Calibration& c = config_.cal;
  double counts[6];
  for (int i = 0; i < 6; ++i) {
    const double u = i < 3 ? ForceUnitToN(c.force_unit) : TorqueUnitToNm(c.torque_unit);
    const double cp = i < 3 ? c.counts_per_force : c.counts_per_torque;
    counts[i] = u > 0 ? cp * w_si[i] / u : 0.0;
  }
  for (int j = 0; j < 6; ++j) {
    double s = 0;
    for (int i = 0; i < 6; ++i) s += inv_[j][i] * counts[i];
    s = std::round(s) + config_.sg_offset[j];
    sg_[j] = int16_t(std::fmax(-32768.0, std::fmin(32767.0, s)));
  }
}

void SimAti::OnFrame(const CanFrame& f, double, MemoryBus& bus) {
  if (silent_ || f.err || f.ext || BaseOf(f.id) != config_.base_id || (f.id >> 11) != 0) return;
  const int b = config_.base_id;
  const Calibration& c = config_.cal;
  switch (OpcodeOf(f.id)) {
    case kReadSg: {
      if (f.dlc != 0) return;
      ++sg_requests_;
      // Frame A: status, SG0, SG2, SG4; frame B: SG1, SG3, SG5 (each big-endian).
      const CanFrame a = Reply(b, 0x0).Be16(status_).Be16(uint16_t(sg_[0])).Be16(uint16_t(sg_[2])).Be16(uint16_t(sg_[4])).f;
      const CanFrame bb = Reply(b, 0x1).Be16(uint16_t(sg_[1])).Be16(uint16_t(sg_[3])).Be16(uint16_t(sg_[5])).f;
      const bool drop = drop_b_ > 0;
      if (drop) --drop_b_;
      if (swap_ > 0) {
        --swap_;
        if (!drop) bus.DeviceSend(bb);
        bus.DeviceSend(a);
      } else {
        bus.DeviceSend(a);
        if (!drop) bus.DeviceSend(bb);
      }
      return;
    }
    case kReadMatrix: {
      if (f.dlc != 1 || f.data[0] > 5) return;
      const int row = f.data[0];
      // Opcodes 2, 3, 4: (C[r][0], C[r][1]), (C[r][2], C[r][3]), (C[r][4], C[r][5]) as big-endian float32.
      for (int k = 0; k < 3; ++k) {
        bus.DeviceSend(Reply(b, 0x2 + k).Be32(FloatBits(c.matrix[row][2 * k])).Be32(FloatBits(c.matrix[row][2 * k + 1])).f);
      }
      return;
    }
    case kReadSerial: {  // 8 ASCII characters
      if (f.dlc != 0) return;
      Reply s(b, 0x5);
      for (int k = 0; k < 8; ++k) s.Byte(uint8_t(c.serial[k]));
      bus.DeviceSend(s.f);
      return;
    }
    case kSetCalibration:  // echo of the (now) active index
      if (f.dlc != 1) return;
      if (f.data[0] < config_.num_calibrations) config_.cal.index = f.data[0];
      bus.DeviceSend(Reply(b, 0x6).Byte(config_.cal.index).f);
      return;
    case kReadCounts:  // counts per force u32, counts per torque u32
      if (f.dlc != 0) return;
      bus.DeviceSend(Reply(b, 0x7).Be32(c.counts_per_force).Be32(c.counts_per_torque).f);
      return;
    case kReadUnits:  // force unit code, torque unit code
      if (f.dlc != 0) return;
      bus.DeviceSend(Reply(b, 0x8).Byte(c.force_unit).Byte(c.torque_unit).f);
      return;
    case kReadAdc:  // a diagnostic voltage, u16 (simulated: 2048 + index)
      if (f.dlc != 1) return;
      bus.DeviceSend(Reply(b, 0x9).Be16(uint16_t(2048 + f.data[0])).f);
      return;
    case kReadFirmware:  // major u8, minor u8, build u16
      if (f.dlc != 0) return;
      bus.DeviceSend(Reply(b, 0xF).Byte(c.fw_major).Byte(c.fw_minor).Be16(c.fw_build).f);
      return;
    default:
      return;  // reset, set base id, set baud: accepted silently
  }
}

}  // namespace forcebot::can::ati
