add_library(forcebot_common INTERFACE)
target_include_directories(forcebot_common INTERFACE ${PROJECT_SOURCE_DIR})

forcebot_test(rig_axes_test SOURCES rig_axes_test.cpp LIBS forcebot_common)
