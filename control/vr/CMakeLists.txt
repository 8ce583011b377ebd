# control/vr: the VR link (forcebot-vr/1): protocol, the loop side (lock-free buffers, a runtime::CycleHook), the
# WebSocket server thread (Boost.Beast, header-only from Debian's libboost-dev) and the rig's URDF.
find_package(Boost 1.74 REQUIRED)
add_library(forcebot_vr link.cpp protocol.cpp urdf.cpp server.cpp token.cpp)
forcebot_target(forcebot_vr)
target_link_libraries(forcebot_vr PUBLIC forcebot_runtime forcebot_profile Boost::boost Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
# Asio's scheduler trips -Wnull-dereference when inlined into our code (a false positive inside Boost 1.74).
set_source_files_properties(server.cpp server_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

find_package(urdfdom REQUIRED)
forcebot_test(vr_protocol_test SOURCES protocol_test.cpp urdf_test.cpp LIBS forcebot_vr urdfdom::urdfdom_model)
# Its own binary: it counts allocations (control/common/alloc_counter.hpp replaces the global operator new).
forcebot_test(vr_link_test SOURCES link_test.cpp
  LIBS forcebot_vr nlohmann_json::nlohmann_json forcebot_alloc_counter)
forcebot_test(vr_server_test SOURCES server_test.cpp LIBS forcebot_vr nlohmann_json::nlohmann_json)
forcebot_test(vr_token_test SOURCES token_test.cpp LIBS forcebot_vr)
# The flood client for the flood figure (tools/vr-client/test/flood.sh); not a test.
add_executable(vr_flood vr_flood.cpp)
forcebot_target(vr_flood)
target_link_libraries(vr_flood PRIVATE Boost::boost Threads::Threads)
set_source_files_properties(vr_flood.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
