# The forcebot command-line program: one binary, a subcommand per job.
add_executable(forcebot main.cpp cmd_size.cpp cmd_replay.cpp cmd_fit.cpp cmd_render.cpp cmd_can.cpp rig_can.cpp
  profile_checks.cpp cmd_vr.cpp vr_session.cpp cmd_faults.cpp cmd_validate.cpp)
forcebot_target(forcebot)
target_compile_definitions(forcebot PRIVATE FORCEBOT_SOURCE_DIR="${FORCEBOT_DATA_ROOT}")
target_link_libraries(forcebot PRIVATE CLI11::CLI11 forcebot_size_run forcebot_replay forcebot_fit forcebot_fit_job forcebot_report_jobs forcebot_can forcebot_can_json forcebot_candump
  forcebot_output forcebot_vr forcebot_fault_schedule)
set_target_properties(forcebot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Asio's scheduler trips -Wnull-dereference when inlined (a false positive inside Boost 1.74).
set_source_files_properties(vr_session.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
