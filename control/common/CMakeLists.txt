add_library(forcebot_common INTERFACE)
target_include_directories(forcebot_common INTERFACE ${PROJECT_SOURCE_DIR})

forcebot_test(rig_axes_test SOURCES rig_axes_test.cpp LIBS forcebot_common)

# The allocation counter of the zero-allocation tests (alloc_counter.hpp): an object library, so that its
# replacement of the global operator new / delete is linked into every test binary that links it.
add_library(forcebot_alloc_counter OBJECT alloc_counter.cpp)
forcebot_target(forcebot_alloc_counter)
forcebot_test(alloc_counter_test SOURCES alloc_counter_test.cpp LIBS forcebot_alloc_counter)
