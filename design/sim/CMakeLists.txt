# design/sim: the simulated rig backend (Simbody gantry plant, servo drives, force sensors, virtual user
# replaying a trial) behind control/runtime's RigBackend seam; its tests and benchmark.
add_library(forcebot_sim drive.cpp force_sensor.cpp user_motion.cpp gait_scaling.cpp virtual_user.cpp sim_rig.cpp)
forcebot_target(forcebot_sim)
target_link_libraries(forcebot_sim PUBLIC forcebot_common forcebot_gantry PRIVATE nlohmann_json::nlohmann_json)
# The CAN rehearsal (`rig --backend can-sim`): the simulated rig behind control/can's simulated devices, run by the
# real CAN backend.
add_library(forcebot_can_rehearsal can_rehearsal.cpp)
forcebot_target(forcebot_can_rehearsal)
target_link_libraries(forcebot_can_rehearsal PUBLIC forcebot_sim forcebot_can forcebot_can_json nlohmann_json::nlohmann_json
                      PRIVATE forcebot_can_sim)

forcebot_test(sim_test
  SOURCES drive_test.cpp force_sensor_test.cpp user_motion_test.cpp sim_rig_test.cpp test_fixtures.cpp
  LIBS forcebot_sim)
# Its own binary: it counts allocations (control/common/alloc_counter.hpp replaces the global operator new).
forcebot_test(sim_rig_alloc_test SOURCES sim_rig_alloc_test.cpp test_fixtures.cpp
  LIBS forcebot_sim forcebot_alloc_counter)
# The shipped trial through the ingest (design/mocap), once that library exists.
if(TARGET forcebot_mocap)
  forcebot_test(sim_trial_test SOURCES sim_trial_test.cpp test_fixtures.cpp LIBS forcebot_sim forcebot_mocap)
  forcebot_test(gait_scaling_test SOURCES gait_scaling_test.cpp test_fixtures.cpp LIBS forcebot_sim forcebot_mocap)
endif()
forcebot_bench(bench_sim_rig SOURCES sim_rig_bench.cpp test_fixtures.cpp LIBS forcebot_sim)
# Random fault schedules (`forcebot faults`): the real controller against the ideal-gantry rig, the simulated rig or
# the CAN rehearsal, with faults from the supervisor's catalog at random times; the property checker.
add_library(forcebot_fault_schedule ideal_rig.cpp fault_schedule.cpp)
forcebot_target(forcebot_fault_schedule)
target_link_libraries(forcebot_fault_schedule PUBLIC forcebot_sim forcebot_runtime PRIVATE forcebot_can_rehearsal)
forcebot_test(fault_schedule_test SOURCES fault_schedule_test.cpp test_fixtures.cpp LIBS forcebot_fault_schedule)
