# control/can: the CAN bus seam (in-memory + SocketCAN), ATI NETCANOEM and CANopen / CiA 402 protocols,
# simulated devices, bus-load planning, candump decoding, and the runtime backend over them (CanRigBackend, the
# session that runs the controller on it). Never includes design/ or Simbody.
add_library(forcebot_can
  memory_bus.cpp
  bus_layout.cpp
  bus_plan.cpp
  io_faults.cpp
  canopen.cpp
  ati_netcan.cpp
  sim_ati.cpp
  cia402.cpp
  sim_drive.cpp
  rig_io.cpp
  socketcan_bus.cpp
  sim_rig.cpp
  candump.cpp
  bus_clock.cpp
  can_backend.cpp
  can_session.cpp
)
forcebot_target(forcebot_can)
target_link_libraries(forcebot_can PUBLIC forcebot_common forcebot_runtime forcebot_profile yaml-cpp
  nlohmann_json::nlohmann_json PRIVATE PkgConfig::SOCKETCAN)

forcebot_test(can_memory_bus_test SOURCES memory_bus_test.cpp LIBS forcebot_can)
forcebot_test(can_bus_plan_test SOURCES bus_plan_test.cpp LIBS forcebot_can)
forcebot_test(can_ati_test SOURCES ati_netcan_test.cpp LIBS forcebot_can)
forcebot_test(can_ati_wire_test SOURCES ati_wire_test.cpp LIBS forcebot_can)
forcebot_test(can_canopen_test SOURCES canopen_test.cpp LIBS forcebot_can)
forcebot_test(can_cia402_test SOURCES cia402_test.cpp LIBS forcebot_can)
forcebot_test(can_rig_io_test SOURCES rig_io_test.cpp LIBS forcebot_can)
forcebot_test(can_socketcan_test SOURCES socketcan_bus_test.cpp LIBS forcebot_can)
forcebot_test(can_candump_test SOURCES candump_test.cpp LIBS forcebot_can)
forcebot_test(can_backend_test SOURCES can_backend_test.cpp LIBS forcebot_can)
# The test counts allocations with malloc-backed operator new (see control/runtime/CMakeLists.txt).
target_compile_options(can_backend_test PRIVATE -Wno-mismatched-new-delete)
# End-to-end: the forcebot program's `can plan`, `can decode` and `rig --backend can` (tools/cli), as a process.
forcebot_test(can_cli_test SOURCES can_cli_test.cpp LIBS forcebot_can nlohmann_json::nlohmann_json)
target_compile_definitions(can_cli_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(can_cli_test forcebot)
