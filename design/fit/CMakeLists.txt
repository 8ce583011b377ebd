# design/fit: gain fitting with Ceres: velocity-loop identification from rig logs, the user's lumped mass from
# a quiet-standing stretch, admittance gains from a closed-loop model (pluggable effort evaluator), fit.json and
# the updated rig profile. Tests beside each part; bench_fit times the plant fit of one axis.
add_library(forcebot_fit plant_id.cpp user_mass.cpp axis_loop.cpp admittance_fit.cpp swing_reference.cpp fit_io.cpp)
forcebot_target(forcebot_fit)
target_link_libraries(forcebot_fit PUBLIC forcebot_profile forcebot_runtime forcebot_control_core forcebot_common
  Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json)

forcebot_test(fit_plant_test SOURCES plant_id_test.cpp LIBS forcebot_fit)
forcebot_test(fit_user_mass_test SOURCES user_mass_test.cpp LIBS forcebot_fit)
forcebot_test(fit_axis_loop_test SOURCES axis_loop_test.cpp LIBS forcebot_fit)
forcebot_test(fit_admittance_test SOURCES admittance_fit_test.cpp LIBS forcebot_fit)
forcebot_test(fit_admittance_jet_test SOURCES admittance_jet_test.cpp LIBS forcebot_control_core Ceres::ceres)
forcebot_test(fit_swing_reference_test SOURCES swing_reference_test.cpp LIBS forcebot_fit forcebot_mocap)
forcebot_test(fit_io_test SOURCES fit_io_test.cpp LIBS forcebot_fit)
forcebot_bench(bench_fit SOURCES bench_fit.cpp LIBS forcebot_fit)

# `fit admittance` as a job: the fit, then its closed-loop check with full replays (design/replay). Apart from
# forcebot_fit so the fitting library and its tests need no simulated rig.
add_library(forcebot_fit_job closed_loop_check.cpp admittance_job.cpp)
forcebot_target(forcebot_fit_job)
target_link_libraries(forcebot_fit_job PUBLIC forcebot_fit forcebot_replay forcebot_mocap nlohmann_json::nlohmann_json)
forcebot_test(fit_closed_loop_check_test SOURCES closed_loop_check_test.cpp LIBS forcebot_fit_job)
