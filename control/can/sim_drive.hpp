// Simulated CiA 402 servo drive on the MemoryBus: NMT slave, SDO server (expedited and segmented, with
// CiA 301 abort codes), object dictionary for the objects this project configures, PDO mapping by SDO,
// synchronous TPDOs / RPDOs, the CiA 402 state machine, cyclic synchronous velocity following, heartbeat
// producer and consumer (0x1017 / 0x1016 with the 0x6007 abort-connection reaction and the default 0x1029
// error behaviour: operational -> pre-operational), EMCY on faults.
// Velocity law (first-order lag toward the command, exact discretisation over the tick dt):
//     v(t+dt) = v_cmd + (v(t) - v_cmd) e^(-dt/tau),   x(t+dt) = x(t) + v(t+dt) dt      [counts, counts/s]
// where v_cmd = target velocity in Operation enabled, a ramp to 0 at 0x6085 in Quick stop active, 0 else.
// Injectable faults: silence (node missing), heartbeat off, SDO aborts on an object, a drive fault
// (EMCY + Fault state), limit-switch inputs, reboot. Not real-time code (it uses std::map).
// With FollowPlant(true) the velocity law above is off: the drive is the protocol front of an external plant
// (design/sim's gantry in the CAN rehearsal), which reads CommandedVelocityCountsPerS() and sets the encoder
// with SetFeedback().
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "control/can/canopen.hpp"
#include "control/can/cia402.hpp"
#include "control/can/memory_bus.hpp"

namespace forcebot::can::cia402 {

struct SimDriveConfig {
  int node_id = 1;
  uint32_t serial = 1000;
  std::string device_name = "SimDrive CSV";
  double tau_s = 0.005;                 // velocity-loop time constant
  double quick_stop_decel_counts_per_s2 = 4.0e9;  // 0x6085
  double boot_time_s = 0.0;             // boot-up message this long after the first tick
};

class SimDrive : public SimDevice {
 public:
  explicit SimDrive(SimDriveConfig config);

  // ---- fault injection ----
  void SetSilent(bool silent) { silent_ = silent; }             // answers nothing, sends nothing
  void SetHeartbeatEnabled(bool on) { heartbeat_on_ = on; }     // stop producing heartbeats
  void InjectSdoAbort(uint16_t index, uint8_t sub, uint32_t code) { sdo_aborts_[Key(index, sub)] = code; }
  void InjectFault(uint16_t emcy_code, uint8_t error_register = 0x01);
  void SetDigitalInputs(uint32_t di) { digital_inputs_ = di; }
  void Reboot();                                                // boot-up again, comm. parameters reset
  void SetPositionCounts(double counts) { x_ = counts; }       // where the (absolute) encoder reads now

  // ---- an external plant behind the drive (see the header comment) ----
  void FollowPlant(bool on) { follow_plant_ = on; }
  void SetFeedback(double position_counts, double velocity_counts_per_s) {
    x_ = position_counts;
    v_ = velocity_counts_per_s;
  }
  // The velocity the drive's state machine asks of the motor now: the target in Operation enabled, the quick-stop
  // ramp in Quick stop active, 0 otherwise (counts/s).
  double CommandedVelocityCountsPerS() const { return v_cmd_; }

  // ---- observation ----
  DriveState State() const { return state_; }
  uint8_t NmtState() const { return nmt_; }
  double VelocityCountsPerS() const { return v_; }
  double TargetVelocityCountsPerS() const;
  double PositionCounts() const { return x_; }
  uint16_t Statusword() const;
  int8_t Mode() const;
  uint32_t ObjectValue(uint16_t index, uint8_t sub) const;
  uint64_t SyncsSeen() const { return syncs_; }
  bool HostHeartbeatLost() const { return host_hb_lost_; }

  void OnFrame(const CanFrame& frame, double t_s, MemoryBus& bus) override;
  void Tick(double t_s, MemoryBus& bus) override;

 private:
  enum class Access : uint8_t { kRo, kRw, kWo };
  struct Entry {
    uint32_t value = 0;
    uint8_t size = 4;       // bytes (0: string)
    Access access = Access::kRw;
    bool mappable = false;
    std::string text;       // size == 0
  };
  static uint32_t Key(uint16_t index, uint8_t sub) { return (uint32_t(index) << 8) | sub; }
  void BuildDictionary();
  void ResetCommunication();
  void Send(MemoryBus& bus, const CanFrame& f) { bus.DeviceSend(f); }
  void SdoAbort(MemoryBus& bus, uint16_t index, uint8_t sub, uint32_t code);
  enum class Seg : uint8_t { kNone, kDownload, kUpload };
  bool SegmentInOrder(MemoryBus& bus, Seg expected, bool toggle);
  void OnSdo(const CanFrame& f, MemoryBus& bus);
  // OnSdo's steps, one per client command.
  void OnSdoInitiateDownload(const CanFrame& f, CanFrame& r, MemoryBus& bus);
  void OnSdoDownloadSegment(const CanFrame& f, CanFrame& r, MemoryBus& bus);
  void OnSdoInitiateUpload(const CanFrame& f, CanFrame& r, MemoryBus& bus);
  void OnSdoUploadSegment(const CanFrame& f, CanFrame& r, MemoryBus& bus);
  // Validate and perform an SDO write of `n` bytes. Returns 0 or an abort code.
  uint32_t Write(uint16_t index, uint8_t sub, const uint8_t* data, size_t n);
  uint32_t CheckRead(uint16_t index, uint8_t sub) const;
  void OnSync(double t_s, MemoryBus& bus);
  void ApplyRpdos();
  void SendTpdos(MemoryBus& bus);
  void ApplyControlword(uint16_t cw);
  void EnterFault(uint16_t code, uint8_t reg, MemoryBus* bus);
  void SendEmcy(MemoryBus& bus, uint16_t code, uint8_t reg);
  bool PdoValid(uint16_t comm_index) const;

  SimDriveConfig config_;
  std::map<uint32_t, Entry> od_;
  std::map<uint32_t, uint32_t> sdo_aborts_;
  uint8_t nmt_ = uint8_t(canopen::NmtState::kBootUp);
  bool booted_ = false;
  bool silent_ = false, heartbeat_on_ = true;
  double first_tick_s_ = -1.0, last_tick_s_ = 0.0, last_hb_s_ = -1e9;
  // SDO server state (segmented transfers)
  Seg seg_ = Seg::kNone;
  uint16_t seg_index_ = 0;
  uint8_t seg_sub_ = 0;
  std::string seg_buf_;
  size_t seg_off_ = 0;
  bool seg_toggle_ = false;
  // PDO / drive
  CanFrame rpdo_frames_[4];
  bool rpdo_have_[4] = {false, false, false, false};
  uint64_t syncs_ = 0;
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  uint16_t last_cw_ = 0;
  bool fault_pending_emcy_ = false;
  uint16_t fault_code_ = 0;
  uint8_t fault_reg_ = 0;
  double v_ = 0.0, x_ = 0.0, v_qs_ = 0.0, v_cmd_ = 0.0;
  bool follow_plant_ = false;
  uint32_t digital_inputs_ = 0;
  // host heartbeat consumer
  double host_hb_last_s_ = -1.0;
  bool host_hb_lost_ = false;
};

}  // namespace forcebot::can::cia402
