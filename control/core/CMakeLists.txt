# control/core: the controller's pure laws (admittance, gait phase, walking, speed, supervisor) and the combined
# 1 kHz step. No Simbody, no Ceres, no I/O, no clock; the step allocates nothing.
add_library(forcebot_control_core STATIC
  gait_phase.cpp
  walking.cpp
  speed_estimator.cpp
  supervisor.cpp
  controller.cpp)
forcebot_target(forcebot_control_core)
# forcebot_profile provides control/profile/rig_profile.hpp (struct only here); link it once it exists.
target_link_libraries(forcebot_control_core PUBLIC forcebot_common
  $<TARGET_NAME_IF_EXISTS:forcebot_profile>)

forcebot_test(admittance_test SOURCES admittance_test.cpp LIBS forcebot_control_core)
forcebot_test(gait_phase_test SOURCES gait_phase_test.cpp LIBS forcebot_control_core)
forcebot_test(walking_test SOURCES walking_test.cpp LIBS forcebot_control_core)
forcebot_test(speed_estimator_test SOURCES speed_estimator_test.cpp LIBS forcebot_control_core)
forcebot_test(supervisor_test SOURCES supervisor_test.cpp LIBS forcebot_control_core)
forcebot_test(supervisor_threshold_test SOURCES supervisor_threshold_test.cpp LIBS forcebot_control_core)
forcebot_test(controller_test SOURCES controller_test.cpp LIBS forcebot_control_core)
# Its own binary: it counts allocations (control/common/alloc_counter.hpp replaces the global operator new).
forcebot_test(controller_alloc_test SOURCES controller_alloc_test.cpp
  LIBS forcebot_control_core forcebot_alloc_counter)

forcebot_bench(bench_control_step SOURCES bench_control_step.cpp LIBS forcebot_control_core)
