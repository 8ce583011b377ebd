// forcebot-vr/1 encode / decode against texts written from the protocol's description (control/vr/schema/ and
// README): accepted messages decode to the documented values, refused ones name the field; the limits come from
// the profile's travel; the state encoding carries the snapshot and only the events since the last message.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "control/profile/profile_io.hpp"
#include "control/vr/protocol.hpp"

namespace forcebot::vr {
namespace {

using nlohmann::json;

profile::RigProfile Profile() {
  return profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
}

TEST(VrLimits, FromTheProfilesTravelAndWorkspace) {
  const profile::RigProfile p = Profile();
  const VrLimits l = LimitsFromProfile(p);
  // Hand calculation: soft Z travel [min + soft, max - soft] shrunk by the workspace margin, minus the ground.
  EXPECT_NEAR(l.step_height_max_m,
              p.z.limits.max_m - p.z.limits.soft_margin_m - p.workspace.margin_m - p.workspace.ground_z_m, 1e-12);
  EXPECT_NEAR(l.step_height_min_m,
              p.z.limits.min_m + p.z.limits.soft_margin_m + p.workspace.margin_m - p.workspace.ground_z_m, 1e-12);
  EXPECT_NEAR(l.slope_max_deg, std::atan(0.5 / 1.0) * 180 / M_PI, 1e-9);  // 26.57 deg for the paper's 1 m x 0.5 m
}

TEST(VrDecode, AcceptedMessages) {
  const VrLimits l = LimitsFromProfile(Profile());
  ClientMessage m;
  ASSERT_EQ(DecodeClientMessage(R"({"type":"terrain","foot":"left","step_height_m":0.12})", l, m), "");
  EXPECT_EQ(m.kind, ClientKind::kTerrainStep);
  EXPECT_EQ(m.foot, 1);
  EXPECT_DOUBLE_EQ(m.value, 0.12);
  ASSERT_EQ(DecodeClientMessage(R"({"type":"terrain","slope_deg":-8.5})", l, m), "");
  EXPECT_EQ(m.kind, ClientKind::kTerrainSlope);
  EXPECT_DOUBLE_EQ(m.value, -8.5);
  ASSERT_EQ(DecodeClientMessage(R"({"type":"contact","foot":"right","contact":false,"t_s":12.5})", l, m), "");
  EXPECT_EQ(m.kind, ClientKind::kContact);
  EXPECT_FALSE(m.contact);
  EXPECT_DOUBLE_EQ(m.t_s, 12.5);
  ASSERT_EQ(DecodeClientMessage(R"({"type":"heartbeat"})", l, m), "");
  EXPECT_EQ(m.kind, ClientKind::kHeartbeat);
  ASSERT_EQ(DecodeClientMessage(R"({"type":"stop","reason":"user pressed stop"})", l, m), "");
  EXPECT_EQ(m.kind, ClientKind::kStop);
  ASSERT_EQ(DecodeClientMessage(R"({"type":"ping","id":3,"client_t_ms":1234.5})", l, m), "");
  EXPECT_DOUBLE_EQ(m.client_t_ms, 1234.5);
  const VrInput in = ToInput(ClientMessage{ClientKind::kTerrainStep, 1, 0.12, false, 0, 0, 0});
  EXPECT_EQ(in.kind, InputKind::kStepHeight);
  EXPECT_EQ(in.foot, 1);
}

TEST(VrDecode, RefusedMessagesNameWhy) {
  const VrLimits l = LimitsFromProfile(Profile());
  ClientMessage m;
  EXPECT_EQ(DecodeClientMessage("", l, m), "malformed JSON");
  EXPECT_EQ(DecodeClientMessage("\"x\"", l, m), "a message must be a JSON object");
  EXPECT_EQ(DecodeClientMessage(R"({"type":3})", l, m), "missing string field 'type'");
  EXPECT_EQ(DecodeClientMessage(R"({"type":"terrain","foot":"right"})", l, m), "terrain: missing field 'step_height_m'");
  EXPECT_EQ(DecodeClientMessage(R"({"type":"terrain","foot":"right","step_height_m":1e400})", l, m),
            "malformed JSON");  // not a finite number
  EXPECT_NE(DecodeClientMessage(R"({"type":"terrain","foot":"right","step_height_m":0.5})", l, m).find("outside"),
            std::string::npos);
  EXPECT_NE(DecodeClientMessage(R"({"type":"terrain","slope_deg":27})", l, m).find("outside"), std::string::npos);
  EXPECT_EQ(DecodeClientMessage(R"({"type":"stop","reason":5})", l, m), "stop: 'reason' must be a string");
  EXPECT_EQ(DecodeClientMessage(R"({"type":"heartbeat","speed":1})", l, m), "heartbeat: unknown field 'speed'");
  EXPECT_EQ(DecodeClientMessage(R"({"type":"move","vx":1})", l, m), "unknown message type 'move'");
}

TEST(VrEncode, StateCarriesTheSnapshotAndNewEventsOnly) {
  VrSnapshot s;
  s.seq = 42;
  s.t_s = 1.5;
  s.feet[0].x_m = 0.25;
  s.feet[1].stance = false;
  s.feet[1].fz_N = std::nan("");
  s.walk_speed_mps = 0.4;
  s.fault = static_cast<std::uint8_t>(control::FaultCode::kVrLinkLost);
  s.event_count = 3;
  s.events[0] = {0, EventKind::kHeelStrike, 1.1};
  s.events[1] = {1, EventKind::kToeOff, 1.2};
  s.events[2] = {0, EventKind::kToeOff, 1.3};
  std::uint64_t next = 1;
  const json j = json::parse(EncodeState(s, &next));
  EXPECT_EQ(next, 3u);
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["seq"], 42);
  EXPECT_EQ(j["feet"]["right"]["x_m"], 0.25);
  EXPECT_EQ(j["feet"]["left"]["phase"], "swing");
  EXPECT_EQ(j["feet"]["left"]["fz_N"], nullptr);  // NaN has no JSON: null
  EXPECT_EQ(j["fault"], "vr_link_lost");
  ASSERT_EQ(j["events"].size(), 2u);
  EXPECT_EQ(j["events"][0]["foot"], "left");
  EXPECT_EQ(j["events"][0]["kind"], "toe_off");
  EXPECT_EQ(j["events"][1]["t_s"], 1.3);
  EXPECT_TRUE(json::parse(EncodeState(s, &next))["events"].empty());
}

TEST(VrEncode, HelloErrorPong) {
  HelloInfo h;
  h.rate_hz = 120;
  h.controller = false;
  h.rig_json = RigDescriptionJson(Profile());
  h.urdf = "<robot/>";
  const json j = json::parse(EncodeHello(h));
  EXPECT_EQ(j["protocol"], "forcebot-vr/1");
  EXPECT_EQ(j["role"], "viewer");
  EXPECT_EQ(j["rig"]["workspace"]["x_range_m"], 1.0);
  EXPECT_EQ(json::parse(EncodeError("bad \"thing\""))["message"], "bad \"thing\"");
  EXPECT_EQ(json::parse(EncodePong(7, 100, 2.5))["server_mono_s"], 2.5);
}

}  // namespace
}  // namespace forcebot::vr

namespace forcebot::vr {
namespace {

// The shared examples (control/vr/schema/examples.json): the decoder accepts exactly the ones the JSON Schemas
// accept (tools/vr-client/test/schema.test.mjs checks the same file with ajv).
TEST(VrDecode, AgreesWithTheSchemaExamples) {
  std::ifstream in(std::string(FORCEBOT_SOURCE_DIR) + "/control/vr/schema/examples.json");
  ASSERT_TRUE(in);
  const json ex = json::parse(in);
  const VrLimits l = LimitsFromProfile(Profile());
  int n = 0;
  for (const json& e : ex["client"]) {
    ClientMessage m;
    const std::string why = DecodeClientMessage(e["message"].dump(), l, m);
    EXPECT_EQ(why.empty(), e["valid"].get<bool>()) << e["message"].dump() << ": " << why;
    ++n;
  }
  EXPECT_GE(n, 20);
}

}  // namespace
}  // namespace forcebot::vr
