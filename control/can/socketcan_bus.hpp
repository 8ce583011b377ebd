// SocketCAN implementation of the CAN bus seam: a raw CAN socket (AF_CAN / CAN_RAW) on one interface with
// per-id receive filters (CAN_RAW_FILTER), error frames (CAN_RAW_ERR_FILTER), the kernel's drop counter
// (SO_RXQ_OVFL), receive timestamps (SO_TIMESTAMP), non-blocking I/O (recvmsg/send with MSG_DONTWAIT),
// bus-off detection from error frames and the interface state, restart, and the interface's bitrate /
// state / error counters through libsocketcan (netlink).
//
// Clock: the kernel stamps frames with CLOCK_REALTIME; the protocol layer compares receive times with the
// loop's own time. Each timestamp is therefore mapped as t_s = realtime_s + clock_offset_s, where the
// owner sets clock_offset_s = loop clock - realtime once at start-up (RealtimeToMonotonicOffset() does it
// for a CLOCK_MONOTONIC loop). A frame without a kernel stamp gets the time last given to SetUnstampedTime().
//
// TryRead/TryWrite never block and never allocate. Open/QueryInterface allocate and may be slow (not in
// the loop). On this machine's kernel AF_CAN does not exist: Open fails with EAFNOSUPPORT.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/can/can_bus.hpp"

namespace forcebot::can {

struct SocketCanOptions {
  std::string interface = "can0";
  std::vector<uint32_t> rx_ids;   // accept only these 11-bit ids (empty: everything)
  bool error_frames = true;       // receive every error class
  bool timestamps = true;         // SO_TIMESTAMP
  double clock_offset_s = 0.0;    // added to kernel timestamps (see the header comment)
};

class SocketCanBus : public CanBus {
 public:
  // nullptr on failure, with *error naming the call, errno and what it means here.
  static std::unique_ptr<SocketCanBus> Open(const SocketCanOptions& options, std::string* error);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  bool TryRead(CanFrame& out) override;
  bool TryWrite(const CanFrame& frame) override;
  BusState State() const override { return state_; }
  BusStats Stats() const override { return stats_; }
  bool Restart() override;  // can_do_restart (needs CAP_NET_ADMIN)
  const char* Name() const override { return options_.interface.c_str(); }

  void SetUnstampedTime(double now_s) noexcept override { now_s_ = now_s; }
  bool HasInterface() const noexcept override { return true; }
  // Netlink queries (bitrate, state, error counters); slow: call at start-up or a few times a second.
  bool QueryInterface(InterfaceInfo* info, std::string* error) const override;
  // Update State() from the interface's netlink state (error frames update it on every read anyway).
  void RefreshState() override;

 private:
  SocketCanBus(int fd, SocketCanOptions options) : fd_(fd), options_(std::move(options)) {}
  int fd_ = -1;
  SocketCanOptions options_;
  BusState state_ = BusState::kErrorActive;
  BusStats stats_;
  double now_s_ = 0.0;
};

// ---- pure conversions (tested without a socket) ----
void ToLinuxFrame(const CanFrame& in, struct can_frame* out);
CanFrame FromLinuxFrame(const struct can_frame& in, double t_s);
// The bus state an error frame implies, given the current one.
BusState StateAfterErrorFrame(const CanFrame& err, BusState current);
// CAN_STATE_* (netlink) -> BusState.
BusState StateFromNetlink(int can_state);
const char* NetlinkStateName(int can_state);
// Exact-match standard-id filters for CAN_RAW_FILTER.
std::vector<struct can_filter> MakeFilters(const std::vector<uint32_t>& ids);
// errno -> "EAFNOSUPPORT"; the explanation for the ones that matter here.
const char* ErrnoName(int err);
// CLOCK_MONOTONIC - CLOCK_REALTIME now, in s (reads both clocks: for start-up, not for the loop).
double RealtimeToMonotonicOffset();

}  // namespace forcebot::can
