# End-to-end tests: whole jobs on the shipped real trials.
forcebot_test(size_e2e_test SOURCES size_e2e_test.cpp LIBS forcebot_size_run forcebot_report_jobs forcebot_profile
              nlohmann_json::nlohmann_json)
target_compile_definitions(size_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(size_e2e_test forcebot)
forcebot_test(replay_e2e_test SOURCES replay_e2e_test.cpp LIBS forcebot_replay forcebot_profile nlohmann_json::nlohmann_json)
forcebot_test(safety_e2e_test SOURCES safety_e2e_test.cpp LIBS forcebot_runtime forcebot_sim forcebot_mocap forcebot_profile)
forcebot_test(fit_e2e_test SOURCES fit_e2e_test.cpp LIBS forcebot_profile nlohmann_json::nlohmann_json)
target_compile_definitions(fit_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(fit_e2e_test forcebot)
forcebot_test(ingest_e2e_test SOURCES ingest_e2e_test.cpp LIBS forcebot_size_run forcebot_mocap)
forcebot_test(population_e2e_test SOURCES population_e2e_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(population_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(population_e2e_test forcebot)
