# control/can: the CAN bus seam (SocketCAN), ATI NETCANOEM and CANopen / CiA 402 protocols, bus-load planning,
# and the runtime backend over them (CanRigBackend, the session that runs the controller on it): the rig's own
# library. Never includes design/ or Simbody.
add_library(forcebot_can
  bus_layout.cpp
  bus_plan.cpp
  io_faults.cpp
  canopen.cpp
  ati_netcan.cpp
  cia402.cpp
  rig_io.cpp
  socketcan_bus.cpp
  bus_clock.cpp
  can_backend.cpp
  can_sequence.cpp
  can_report.cpp
  can_session.cpp
)
forcebot_target(forcebot_can)
target_link_libraries(forcebot_can PUBLIC forcebot_common forcebot_runtime forcebot_profile yaml-cpp
  PRIVATE PkgConfig::SOCKETCAN)

# The JSON views of the CAN layer's typed results (bus plan, backend report): for the edges that write files, off
# the rig's real-time library.
add_library(forcebot_can_json can_json.cpp)
forcebot_target(forcebot_can_json)
target_link_libraries(forcebot_can_json PUBLIC forcebot_can nlohmann_json::nlohmann_json)

# The candump decoder (`forcebot can decode`, and the simulated devices' captures): offline, not in the rig's library.
add_library(forcebot_candump candump.cpp)
forcebot_target(forcebot_candump)
target_link_libraries(forcebot_candump PUBLIC forcebot_can)

# Simulated devices on the in-memory bus (ATI sensors, CiA 402 drives, E-stop, a whole rig's set of them): for the
# tests and the CAN rehearsal (design/sim/can_rehearsal), never in the rig's own library.
add_library(forcebot_can_sim memory_bus.cpp sim_ati.cpp sim_drive.cpp sim_can_devices.cpp)
forcebot_target(forcebot_can_sim)
target_link_libraries(forcebot_can_sim PUBLIC forcebot_can forcebot_candump)

forcebot_test(can_memory_bus_test SOURCES memory_bus_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_bus_plan_test SOURCES bus_plan_test.cpp LIBS forcebot_can_sim forcebot_can_json)
forcebot_test(can_ati_test SOURCES ati_netcan_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_ati_wire_test SOURCES ati_wire_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_canopen_test SOURCES canopen_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_cia402_test SOURCES cia402_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_rig_io_test SOURCES rig_io_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_socketcan_test SOURCES socketcan_bus_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_candump_test SOURCES candump_test.cpp LIBS forcebot_can_sim)
forcebot_test(can_backend_test SOURCES can_backend_test.cpp LIBS forcebot_can_sim forcebot_can_json)
# The test counts allocations with malloc-backed operator new (see control/runtime/CMakeLists.txt).
target_compile_options(can_backend_test PRIVATE -Wno-mismatched-new-delete)
# End-to-end: the forcebot program's `can plan`, `can decode` and `rig --backend can` (tools/cli), as a process.
forcebot_test(can_cli_test SOURCES can_cli_test.cpp LIBS forcebot_can_sim nlohmann_json::nlohmann_json)
target_compile_definitions(can_cli_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(can_cli_test forcebot)
