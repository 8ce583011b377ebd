// libFuzzer target: the CAN frame decoders on arbitrary frame sequences: ATI NETCANOEM replies (start-up
// calibration, READ_SG halves), the CANopen SDO client (segmented and expedited upload/download answers), EMCY,
// heartbeat, and a CiA 402 drive's TPDOs (through the shipped layout's PDO maps). Each 13 input bytes are one
// frame: id (4 bytes, little-endian), flags (dlc in the low nibble, 0x10 rtr, 0x20 err, 0x40 29-bit id), 8 data
// bytes. Time advances 1 ms per frame; Process runs every frame so the state machines see timeouts as well.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "control/can/ati_netcan.hpp"
#include "control/can/bus_layout.hpp"
#include "control/can/canopen.hpp"
#include "control/can/cia402.hpp"
#include "control/can/memory_bus.hpp"

namespace fc = forcebot::can;

namespace {

const fc::BusLayout& Layout() {
  static const fc::BusLayout layout = fc::LoadBusLayout(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
  return layout;
}

fc::CanFrame FrameOf(const uint8_t* p) {
  fc::CanFrame f;
  f.id = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
  const uint8_t flags = p[4];
  f.ext = flags & 0x40;
  f.id &= f.ext ? 0x1FFFFFFFu : 0x7FFu;
  f.dlc = uint8_t(flags & 0x0F);
  f.rtr = flags & 0x10;
  f.err = flags & 0x20;
  for (int i = 0; i < 8; ++i) f.data[i] = p[5 + i];
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const fc::BusEntry& bus_entry = Layout().buses.front();
  fc::RigIoFaults faults;
  fc::MemoryBus bus;

  fc::ati::AtiConfig ati_config;
  ati_config.base_id = bus_entry.ati.empty() ? 0x11 : bus_entry.ati.front().base_id;
  fc::ati::AtiSensor ati(ati_config, &faults);
  ati.BeginStartup(0.0);
  fc::ati::Calibration cal;

  fc::canopen::SdoClient sdo;
  const int node = bus_entry.drives.empty() ? 1 : bus_entry.drives.front().node_id;
  sdo.Configure(node, 0.005);
  const uint8_t payload[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  // The first byte picks the SDO transfer the answers are checked against.
  switch (data[0] % 3) {
    case 0: sdo.StartUpload(0x1008, 0, 0.0); break;
    case 1: sdo.StartDownload(0x2000, 1, payload, sizeof payload, 0.0); break;
    default: sdo.StartDownloadU32(0x6060, 0, 9, 1, 0.0); break;
  }
  fc::canopen::HeartbeatConsumer hb;
  hb.Configure(node, 0.25);
  hb.Arm(0.0);

  fc::cia402::DriveConfig dc;
  if (!bus_entry.drives.empty()) dc.layout = bus_entry.drives.front();
  fc::cia402::Cia402Drive drive(dc, &faults);
  drive.BeginConfigure(0.0);

  double t_s = 0.0;
  for (std::size_t i = 1; i + 13 <= size; i += 13) {
    fc::CanFrame f = FrameOf(data + i);
    t_s += 0.001;
    f.t_s = t_s;
    ati.OnFrame(f);
    ati.Process(t_s, bus);
    (void)fc::ati::ApplyMatrixReply(f, int(f.data[7] % 8) - 1, cal);
    (void)fc::ati::ApplyInfoReply(f, cal);
    uint16_t status = 0;
    int16_t sg[6] = {};
    (void)fc::ati::DecodeSgA(f, status, sg);
    (void)fc::ati::DecodeSgB(f, sg);
    if (cal.Complete()) {
      const double bias[6] = {};
      const fc::ati::Wrench w = fc::ati::ComputeWrench(cal, sg, bias);
      (void)w;
    }
    sdo.OnFrame(f, t_s);
    sdo.Process(t_s, bus);
    (void)fc::canopen::SdoStatusName(sdo.Status());
    (void)fc::canopen::SdoAbortText(sdo.AbortCode());
    hb.OnFrame(f);
    hb.Process(t_s);
    (void)fc::canopen::NmtStateName(hb.State());
    fc::canopen::Emcy e;
    if (fc::canopen::DecodeEmcy(f, e)) {
      (void)fc::canopen::EmcyCodeName(e.code);
      char text[64];
      fc::canopen::ErrorRegisterText(e.error_register, text, sizeof text);
    }
    drive.OnFrame(f);
    drive.Process(t_s, bus);
    (void)fc::cia402::DriveStateName(fc::cia402::DecodeStatusword(uint16_t(f.data[0] | f.data[1] << 8)));
    fc::CanFrame sent;
    while (bus.TryRead(sent)) {
    }
  }
  if (faults.size < 0 || faults.size > fc::RigIoFaults::kCapacity) std::abort();
  return 0;
}
