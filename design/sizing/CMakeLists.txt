# forcebot_sizing: drivetrain maths, the motor/gearbox catalog, sizing rules and the candidate sweep.
# Uses only the rig profile's struct header (control/profile/rig_profile.hpp, via the repo root include).
add_library(forcebot_sizing catalog.cpp sizing.cpp sizing_json.cpp)
forcebot_target(forcebot_sizing)
target_link_libraries(forcebot_sizing PUBLIC forcebot_common nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

forcebot_test(drivetrain_test SOURCES drivetrain_test.cpp LIBS forcebot_sizing)
forcebot_test(catalog_test SOURCES catalog_test.cpp LIBS forcebot_sizing)
forcebot_test(sizing_test SOURCES sizing_test.cpp LIBS forcebot_sizing)
forcebot_test(sizing_stage_test SOURCES sizing_stage_test.cpp LIBS forcebot_sizing)
# The honest-flags test: reads data/rig and data/catalog itself (yaml-cpp), not through the loaders.
forcebot_test(provenance_flags_test SOURCES provenance_flags_test.cpp LIBS yaml-cpp)
