// CANopen (CiA 301) building blocks for the host: COB-IDs of the predefined connection set, NMT commands,
// heartbeat producer/consumer, SYNC, EMCY decoding, SDO abort codes by name, and a non-blocking SDO client
// (expedited and segmented upload/download, timeouts).
// Rate: called from the 1 kHz loop with the time as an argument; no clock, no blocking, no allocation after
// construction, no exceptions. Byte order on the wire: little-endian.
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/can/can_bus.hpp"

namespace forcebot::can::canopen {

// ---- COB-IDs (predefined connection set) ----
constexpr uint32_t kNmtId = 0x000;
constexpr uint32_t kSyncId = 0x080;
constexpr uint32_t EmcyId(int node) { return 0x080 + uint32_t(node); }
constexpr uint32_t TpdoId(int number, int node) { return 0x180 + 0x100 * uint32_t(number - 1) + uint32_t(node); }
constexpr uint32_t RpdoId(int number, int node) { return 0x200 + 0x100 * uint32_t(number - 1) + uint32_t(node); }
constexpr uint32_t SdoServerToClientId(int node) { return 0x580 + uint32_t(node); }
constexpr uint32_t SdoClientToServerId(int node) { return 0x600 + uint32_t(node); }
constexpr uint32_t HeartbeatId(int node) { return 0x700 + uint32_t(node); }

// ---- NMT ----
enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
CanFrame NmtFrame(NmtCommand cmd, int node /* 0 = all nodes */);

// NMT state as carried by the heartbeat (byte 0, bit 7 masked).
enum class NmtState : uint8_t { kBootUp = 0x00, kStopped = 0x04, kOperational = 0x05, kPreOperational = 0x7F };
const char* NmtStateName(uint8_t state);
CanFrame HeartbeatFrame(int node, NmtState state);
CanFrame SyncFrame(uint32_t id = kSyncId);

// Host-side heartbeat consumer for one node: the newest heartbeat's state and time, loss detection.
class HeartbeatConsumer {
 public:
  void Configure(int node, double timeout_s) { node_ = node; timeout_s_ = timeout_s; }
  // Start watching at now_s (a node that never sends is lost timeout_s later).
  void Arm(double now_s) { armed_ = true; last_t_s_ = now_s; lost_ = false; }
  void Disarm() { armed_ = false; }
  // true if `f` is this node's heartbeat.
  bool OnFrame(const CanFrame& f);
  // true the first time the heartbeat is found lost (edge).
  bool Process(double now_s);
  bool Lost() const { return lost_; }
  bool Seen() const { return seen_; }
  uint8_t State() const { return state_; }
  double LastTime() const { return last_t_s_; }
  uint32_t BootUps() const { return boot_ups_; }

 private:
  int node_ = 0;
  double timeout_s_ = 0.25;
  bool armed_ = false, lost_ = false, seen_ = false;
  double last_t_s_ = 0.0;
  uint8_t state_ = 0xFF;
  uint32_t boot_ups_ = 0;
};

// ---- EMCY ----
struct Emcy {
  uint16_t code = 0;         // 0x0000: error reset / no error
  uint8_t error_register = 0;// object 0x1001
  uint8_t vendor[5] = {};
};
bool DecodeEmcy(const CanFrame& f, Emcy& out);
CanFrame EncodeEmcy(int node, const Emcy& e);
// snake_case name of an EMCY error code (CiA 301 classes, CiA 402 drive codes); the most specific known.
const char* EmcyCodeName(uint16_t code);
// Names of the set bits of the error register, e.g. "generic,current".
void ErrorRegisterText(uint8_t reg, char* out, size_t n);

// ---- SDO ----
// snake_case name of a CiA 301 SDO abort code ("object_does_not_exist"), "unknown_abort_code" otherwise.
const char* SdoAbortName(uint32_t code);
// Its CiA 301 description ("Object does not exist in the object dictionary.").
const char* SdoAbortText(uint32_t code);
namespace abort {
constexpr uint32_t kToggleBit = 0x05030000;
constexpr uint32_t kTimeout = 0x05040000;
constexpr uint32_t kCommandSpecifier = 0x05040001;
constexpr uint32_t kOutOfMemory = 0x05040005;
constexpr uint32_t kUnsupportedAccess = 0x06010000;
constexpr uint32_t kWriteOnly = 0x06010001;
constexpr uint32_t kReadOnly = 0x06010002;
constexpr uint32_t kNoObject = 0x06020000;
constexpr uint32_t kNotMappable = 0x06040041;
constexpr uint32_t kPdoLength = 0x06040042;
constexpr uint32_t kGeneralIncompatibility = 0x06040043;
constexpr uint32_t kHardware = 0x06060000;
constexpr uint32_t kLengthMismatch = 0x06070010;
constexpr uint32_t kLengthTooHigh = 0x06070012;
constexpr uint32_t kLengthTooLow = 0x06070013;
constexpr uint32_t kNoSubIndex = 0x06090011;
constexpr uint32_t kValueRange = 0x06090030;
constexpr uint32_t kValueTooHigh = 0x06090031;
constexpr uint32_t kValueTooLow = 0x06090032;
constexpr uint32_t kGeneral = 0x08000000;
constexpr uint32_t kDeviceState = 0x08000022;
}  // namespace abort

enum class SdoStatus : uint8_t {
  kIdle,      // nothing started
  kBusy,      // a transfer is under way
  kDone,      // the last transfer succeeded (upload data in Data())
  kAborted,   // the server aborted (AbortCode())
  kTimeout,   // no answer within the timeout (we sent abort 0x05040000)
  kError,     // a reply that does not fit the transfer (we sent an abort, AbortCode() says which)
};
const char* SdoStatusName(SdoStatus s);

// One SDO client channel to one server node. One transfer at a time.
class SdoClient {
 public:
  static constexpr size_t kMaxBytes = 64;

  void Configure(int node, double timeout_s) { node_ = node; timeout_s_ = timeout_s; }
  // Start a write of n bytes (n <= kMaxBytes; 1..4: expedited, more: segmented). false if busy or too big.
  bool StartDownload(uint16_t index, uint8_t sub, const uint8_t* data, size_t n, double now_s);
  bool StartDownloadU32(uint16_t index, uint8_t sub, uint32_t v, size_t n, double now_s);
  // Start a read (expedited or segmented, whichever the server chooses).
  bool StartUpload(uint16_t index, uint8_t sub, double now_s);
  // Give it every received frame; true if it was this server's SDO answer.
  bool OnFrame(const CanFrame& f, double now_s);
  // Sends what is due and checks the timeout. Call every cycle.
  void Process(double now_s, CanBus& bus);

  SdoStatus Status() const { return status_; }
  bool Busy() const { return status_ == SdoStatus::kBusy; }
  uint32_t AbortCode() const { return abort_code_; }
  const uint8_t* Data() const { return buf_; }
  size_t Size() const { return size_; }
  uint32_t DataU32() const;  // the first (up to) 4 uploaded bytes, little-endian
  uint16_t Index() const { return index_; }
  uint8_t Sub() const { return sub_; }
  int Node() const { return node_; }

 private:
  enum class Phase : uint8_t { kNone, kDownloadInit, kDownloadSeg, kUploadInit, kUploadSeg };
  void Queue(const CanFrame& f);
  void Abort(uint32_t code, SdoStatus status);
  void QueueNextDownloadSegment();
  void Finish();
  // OnFrame's steps, one per transfer phase: false if the reply does not fit it.
  bool OnDownloadInitReply();
  bool OnDownloadSegmentReply(uint8_t cmd);
  bool OnUploadInitReply(const CanFrame& f);
  bool OnUploadSegment(const CanFrame& f);

  int node_ = 1;
  double timeout_s_ = 0.05;
  SdoStatus status_ = SdoStatus::kIdle;
  Phase phase_ = Phase::kNone;
  uint16_t index_ = 0;
  uint8_t sub_ = 0;
  uint8_t buf_[kMaxBytes] = {};
  size_t size_ = 0;        // download: bytes to send; upload: bytes received
  size_t offset_ = 0;      // download: bytes sent so far
  size_t expected_ = 0;    // upload: size indicated by the server (0 if none)
  bool toggle_ = false;
  bool last_segment_sent_ = false;
  uint32_t abort_code_ = 0;
  double t_last_s_ = 0.0;  // last request sent / answer received
  CanFrame out_;
  bool out_pending_ = false;
};

}  // namespace forcebot::can::canopen
