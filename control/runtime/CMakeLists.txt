# The runtime: the hardware seam, the loop, the controller glue, the rig log.
add_library(forcebot_runtime loop.cpp rig_controller.cpp rig_log.cpp stop_signal.cpp)
forcebot_target(forcebot_runtime)
target_link_libraries(forcebot_runtime PUBLIC forcebot_control_core forcebot_common Threads::Threads)
# It counts allocations (control/common/alloc_counter.hpp replaces the global operator new).
forcebot_test(runtime_test SOURCES runtime_test.cpp LIBS forcebot_runtime forcebot_alloc_counter)
# The crash-safe rig log: streaming, SIGKILL (a forked child), torn lines, the run budget.
forcebot_test(rig_log_test SOURCES rig_log_test.cpp LIBS forcebot_runtime)
# The loop's wake-up latency beside cyclictest's (tools/bench wakeup): the real-time loop and controller step.
add_executable(wakeup_latency wakeup_latency.cpp)
forcebot_target(wakeup_latency)
target_link_libraries(wakeup_latency PRIVATE forcebot_runtime)
