# The sizing job (`forcebot size`): trial -> Simbody replay -> drivetrain sweep -> outputs.
add_library(forcebot_size_run load_model.cpp size_job.cpp sensitivity.cpp population.cpp speed_scaling.cpp)
forcebot_target(forcebot_size_run)
target_link_libraries(forcebot_size_run PUBLIC forcebot_mocap forcebot_sizing forcebot_profile forcebot_common
                      nlohmann_json::nlohmann_json forcebot_sim PRIVATE forcebot_gantry yaml-cpp Threads::Threads)
forcebot_bench(bench_size SOURCES size_bench.cpp LIBS forcebot_size_run)
forcebot_test(size_run_test SOURCES population_test.cpp LIBS forcebot_size_run)
forcebot_test(speed_scaling_test SOURCES speed_scaling_test.cpp LIBS forcebot_size_run)
