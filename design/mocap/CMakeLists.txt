# design/mocap: motion-capture trial ingest (TRC + MOT/STO -> treadmill-frame foot tracks at 1 kHz),
# its trial summary, and their tests (mocap_test).
add_library(forcebot_mocap
  text.cpp trc.cpp mot.cpp filter.cpp resample.cpp marker_set.cpp manifest.cpp grf.cpp gait_events.cpp
  gaps.cpp walk_path.cpp trial.cpp summary.cpp)
forcebot_target(forcebot_mocap)
target_link_libraries(forcebot_mocap PUBLIC forcebot_common PRIVATE yaml-cpp GSL::gsl)

forcebot_test(mocap_test
  SOURCES trc_test.cpp mot_test.cpp filter_test.cpp grf_test.cpp gait_events_test.cpp marker_set_test.cpp
          manifest_test.cpp trial_test.cpp summary_test.cpp walk_path_test.cpp gaps_test.cpp
  LIBS forcebot_mocap)
forcebot_test(mocap_threshold_test SOURCES gait_events_threshold_test.cpp LIBS forcebot_mocap)
