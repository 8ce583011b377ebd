# The closed-loop mocap replay job (`forcebot replay`, `forcebot rig --backend sim`) and its typed figures.
add_library(forcebot_replay replay_job.cpp replay_metrics.cpp paper_controller.cpp paper_validation.cpp tracking_delay.cpp)
forcebot_target(forcebot_replay)
target_compile_definitions(forcebot_replay PRIVATE FORCEBOT_VERSION="${PROJECT_VERSION}")
target_link_libraries(forcebot_replay PUBLIC forcebot_runtime forcebot_mocap forcebot_profile forcebot_sim
                      nlohmann_json::nlohmann_json PRIVATE forcebot_can_rehearsal forcebot_control_core)
forcebot_bench(bench_replay SOURCES replay_bench.cpp LIBS forcebot_replay)
forcebot_test(paper_controller_test SOURCES paper_controller_test.cpp LIBS forcebot_replay)
forcebot_test(paper_validation_test SOURCES paper_validation_test.cpp LIBS forcebot_replay)
forcebot_test(tracking_delay_test SOURCES tracking_delay_test.cpp LIBS forcebot_replay)
forcebot_test(replay_metrics_test SOURCES replay_metrics_test.cpp LIBS forcebot_replay)
