# End-to-end tests: whole jobs on the shipped real trials.
forcebot_test(size_e2e_test SOURCES size_e2e_test.cpp LIBS forcebot_size_run forcebot_report_jobs forcebot_profile
              nlohmann_json::nlohmann_json)
target_compile_definitions(size_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(size_e2e_test forcebot)
forcebot_test(replay_e2e_test SOURCES replay_e2e_test.cpp LIBS forcebot_replay forcebot_profile nlohmann_json::nlohmann_json)
# A user who stops walking (issue 12): the belt to rest within the stop deceleration, both speed modes.
forcebot_test(user_stop_e2e_test SOURCES user_stop_e2e_test.cpp LIBS forcebot_replay forcebot_profile)
forcebot_test(safety_e2e_test SOURCES safety_e2e_test.cpp LIBS forcebot_runtime forcebot_sim forcebot_mocap forcebot_profile)
forcebot_test(fit_e2e_test SOURCES fit_e2e_test.cpp LIBS forcebot_profile nlohmann_json::nlohmann_json)
target_compile_definitions(fit_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(fit_e2e_test forcebot)
# Hardening (issue 11): output transactions, write failures, --version, flag and profile bounds, as a process.
forcebot_test(hardening_e2e_test SOURCES hardening_e2e_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(hardening_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(hardening_e2e_test forcebot)
forcebot_test(rig_signal_e2e_test SOURCES rig_signal_e2e_test.cpp LIBS forcebot_runtime nlohmann_json::nlohmann_json)
target_compile_definitions(rig_signal_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(rig_signal_e2e_test forcebot)
add_subdirectory(fuzz)
forcebot_test(ingest_e2e_test SOURCES ingest_e2e_test.cpp LIBS forcebot_size_run forcebot_mocap)
forcebot_test(population_e2e_test SOURCES population_e2e_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(population_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(population_e2e_test forcebot)
forcebot_test(can_rehearsal_e2e_test SOURCES can_rehearsal_e2e_test.cpp LIBS forcebot_replay nlohmann_json::nlohmann_json)
# Random fault schedules (`forcebot faults`): every safety property on a few hundred schedules, as a process.
forcebot_test(fault_schedule_e2e_test SOURCES fault_schedule_e2e_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(fault_schedule_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(fault_schedule_e2e_test forcebot)
# The bed against the paper's section-6 figures (issue 12): the walker's effort, the paper's configuration on it,
# `forcebot validate`'s table.
forcebot_test(paper_validation_e2e_test SOURCES paper_validation_e2e_test.cpp LIBS forcebot_replay forcebot_profile
              nlohmann_json::nlohmann_json)
target_compile_definitions(paper_validation_e2e_test PRIVATE FORCEBOT_CLI="$<TARGET_FILE:forcebot>")
add_dependencies(paper_validation_e2e_test forcebot)
