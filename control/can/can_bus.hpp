// The CAN bus seam: one non-blocking interface through which every CAN protocol of the rig talks
// (ATI NETCANOEM sensors, CiA 402 drives, SYNC, heartbeats, the E-stop receiver).
// Two implementations: MemoryBus (simulated devices, fault injection) and SocketCanBus (Linux raw socket).
// Called from the 1 kHz loop: TryRead/TryWrite never block, never allocate, never throw.
// Units: t_s is the receive timestamp in seconds on the caller's clock (the bus's own clock for MemoryBus,
// the kernel's SO_TIMESTAMP wall clock for SocketCAN); ids are 11-bit (or 29-bit with ext=true).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>

namespace forcebot::can {

// One classic CAN frame (0..8 data bytes).
struct CanFrame {
  uint32_t id = 0;        // 11-bit identifier (29-bit if ext)
  uint8_t dlc = 0;        // data length code, 0..8
  uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  bool rtr = false;       // remote transmission request (no data)
  bool err = false;       // an error frame (id holds the CAN_ERR_* class bits, data the details)
  bool ext = false;       // 29-bit identifier
  double t_s = 0.0;       // receive timestamp (set by the bus on read; by the sender on write is ignored)
};

// Build a data frame from an id and bytes (at most 8 are used).
inline CanFrame MakeFrame(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (uint8_t b : bytes) {
    if (f.dlc == 8) break;
    f.data[f.dlc++] = b;
  }
  return f;
}

// Error-confinement state of the controller (ISO 11898-1), plus "down" (interface not up / not open).
enum class BusState { kErrorActive, kErrorWarning, kErrorPassive, kBusOff, kDown };

inline const char* BusStateName(BusState s) {
  switch (s) {
    case BusState::kErrorActive: return "error_active";
    case BusState::kErrorWarning: return "error_warning";
    case BusState::kErrorPassive: return "error_passive";
    case BusState::kBusOff: return "bus_off";
    case BusState::kDown: return "down";
  }
  return "unknown";
}

// Counters kept by every bus (monotonic since open).
struct BusStats {
  uint64_t rx_frames = 0;      // data/remote frames handed to TryRead callers
  uint64_t tx_frames = 0;      // frames accepted by TryWrite
  uint64_t tx_refused = 0;     // TryWrite returned false (queue full, bus off, down)
  uint64_t rx_dropped = 0;     // frames lost before TryRead (kernel SO_RXQ_OVFL counter, or injected drops)
  uint64_t error_frames = 0;   // error frames seen
  uint64_t bus_off_events = 0; // transitions into bus-off
  uint64_t restarts = 0;       // successful Restart() calls
};

// What the interface under a bus reports (SocketCAN: netlink), for the start-up's interface checks.
struct InterfaceInfo {
  uint32_t bitrate_bps = 0;
  int netlink_state = -1;         // CAN_STATE_* from linux/can/netlink.h
  const char* state_name = "unknown";
  uint16_t tx_errors = 0, rx_errors = 0;
  uint32_t restart_ms = 0;        // 0: no automatic restart after bus-off
};

// The seam. Implementations are single-threaded: call from the loop thread only. Everything the backend needs of a
// bus is here (no cast to an implementation): the interface queries default to "no interface" (the in-memory bus).
class CanBus {
 public:
  virtual ~CanBus() = default;
  // Next received frame (data, remote or error frame) into `out`, with out.t_s set. false: nothing waiting.
  virtual bool TryRead(CanFrame& out) = 0;
  // Queue a frame for transmission. false: not accepted (tx queue full, bus off, interface down).
  virtual bool TryWrite(const CanFrame& frame) = 0;
  virtual BusState State() const = 0;
  virtual BusStats Stats() const = 0;
  // Try to leave bus-off (controller restart). true if the bus is error-active afterwards.
  virtual bool Restart() = 0;
  // Interface name for messages ("can0", "memory:right").
  virtual const char* Name() const = 0;
  // The bus time of the current cycle, for frames the interface does not stamp itself. Never blocks or allocates.
  virtual void SetUnstampedTime(double /*now_s*/) noexcept {}
  // Slow path (start-up): whether there is an interface to query, its bitrate / state / error counters (false with
  // *error when the query fails), and State() refreshed from it.
  virtual bool HasInterface() const noexcept { return false; }
  virtual bool QueryInterface(InterfaceInfo* /*info*/, std::string* error) const {
    if (error) *error = "no interface to query";
    return false;
  }
  virtual void RefreshState() {}
};

// Error-frame classes (the same bit values as linux/can/error.h, so SocketCAN error frames pass through
// unchanged): frame.err == true, frame.id holds these bits, data[1] the controller detail.
constexpr uint32_t kErrTxTimeout = 0x001;
constexpr uint32_t kErrLostArbitration = 0x002;
constexpr uint32_t kErrController = 0x004;   // data[1]: kErrCtrl* bits
constexpr uint32_t kErrProtocol = 0x008;
constexpr uint32_t kErrTransceiver = 0x010;
constexpr uint32_t kErrNoAck = 0x020;
constexpr uint32_t kErrBusOff = 0x040;
constexpr uint32_t kErrBusError = 0x080;
constexpr uint32_t kErrRestarted = 0x100;
constexpr uint8_t kErrCtrlRxOverflow = 0x01;
constexpr uint8_t kErrCtrlTxOverflow = 0x02;
constexpr uint8_t kErrCtrlRxWarning = 0x04;
constexpr uint8_t kErrCtrlTxWarning = 0x08;
constexpr uint8_t kErrCtrlRxPassive = 0x10;
constexpr uint8_t kErrCtrlTxPassive = 0x20;
constexpr uint8_t kErrCtrlActive = 0x40;

// ---- Byte packing (CANopen is little-endian, ATI NETCANOEM big-endian). ----
inline void PutU16LE(uint8_t* p, uint16_t v) { p[0] = uint8_t(v); p[1] = uint8_t(v >> 8); }
inline void PutU32LE(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v); p[1] = uint8_t(v >> 8); p[2] = uint8_t(v >> 16); p[3] = uint8_t(v >> 24);
}
inline uint16_t GetU16LE(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
inline uint32_t GetU32LE(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
inline void PutU16BE(uint8_t* p, uint16_t v) { p[0] = uint8_t(v >> 8); p[1] = uint8_t(v); }
inline void PutU32BE(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v >> 24); p[1] = uint8_t(v >> 16); p[2] = uint8_t(v >> 8); p[3] = uint8_t(v);
}
inline uint16_t GetU16BE(const uint8_t* p) { return uint16_t((p[0] << 8) | p[1]); }
inline uint32_t GetU32BE(const uint8_t* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}
inline int16_t GetI16BE(const uint8_t* p) { return int16_t(GetU16BE(p)); }
inline void PutF32BE(uint8_t* p, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  PutU32BE(p, u);
}
inline float GetF32BE(const uint8_t* p) {
  uint32_t u = GetU32BE(p);
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}

}  // namespace forcebot::can
