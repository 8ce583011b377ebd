# ForceBot: design/sizing toolchain and runtime controller for a two-gantry locomotion interface.
cmake_minimum_required(VERSION 3.20)
project(forcebot VERSION 0.1.0 LANGUAGES C CXX)

# Simbody 3.7 does not compile as C++20.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(FORCEBOT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused
    -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2)

# FORCEBOT_SANITIZE (tools/test --sanitize): sanitizers for every target, e.g. "address,undefined". A finding
# aborts the process (no recovery), so it fails the test that found it. -O1 -g1 (after the build type's flags):
# quicker to build than -O2 -g, still line numbers in every report.
set(FORCEBOT_SANITIZE "" CACHE STRING "sanitizers for every target, e.g. address,undefined")
if(FORCEBOT_SANITIZE)
  add_compile_options(-fsanitize=${FORCEBOT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  # GCC 12 at -O1 with ASan instrumentation reports -Wmaybe-uninitialized inside libstdc++'s std::regex and
  # std::function (86 of them, none in our code); the Release build keeps the warning on for everything.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=${FORCEBOT_SANITIZE})
endif()
# FORCEBOT_FUZZ (tools/fuzz, clang only): libFuzzer targets under tests/fuzz; the libraries they use are built
# with coverage instrumentation, ASan and UBSan.
option(FORCEBOT_FUZZ "build the libFuzzer targets (clang)" OFF)
if(FORCEBOT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
find_package(MathGL2 QUIET)
find_package(GSL REQUIRED)

# Simbody's headers are third-party: include them as system headers so -Wall stays about our code.
add_library(forcebot_simbody INTERFACE)
target_include_directories(forcebot_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(forcebot_simbody INTERFACE ${Simbody_LIBRARIES})

# Every project target gets the same warnings and the repository root on its include path
# (includes read "control/core/admittance.hpp", "design/mocap/trc.hpp", ...).
function(forcebot_target tgt)
  target_compile_options(${tgt} PRIVATE ${FORCEBOT_WARNINGS})
  target_include_directories(${tgt} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

enable_testing()
include(GoogleTest)
# forcebot_test(name SOURCES a.cpp b.cpp LIBS lib1 lib2): a GoogleTest executable registered with ctest.
# Where tests read the shipped data (data/) from; tools/mutate points its scratch copy's tests at the original
# tree so their objects match the shared compiler cache.
set(FORCEBOT_DATA_ROOT "${PROJECT_SOURCE_DIR}" CACHE PATH "root of the data/ folder the tests read")
function(forcebot_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  forcebot_target(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE FORCEBOT_SOURCE_DIR="${FORCEBOT_DATA_ROOT}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
# forcebot_bench(name SOURCES ... LIBS ...): a Google Benchmark executable (run by tools/bench, not by ctest).
function(forcebot_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  forcebot_target(${name})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE FORCEBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_property(GLOBAL APPEND PROPERTY FORCEBOT_BENCHMARKS ${name})
endfunction()

# Each part is a folder of folders; a folder with a CMakeLists.txt is a library (and its tests).
# FORCEBOT_SKIP_DIRS (developer aid): folders to leave out, relative to the root, e.g. "control/can;reports".
set(FORCEBOT_SKIP_DIRS "" CACHE STRING "folders to leave out of the build (developer aid)")
function(forcebot_add_children)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(c ${children})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${c})
    if(rel IN_LIST FORCEBOT_SKIP_DIRS)
      message(STATUS "forcebot: leaving out ${rel} (FORCEBOT_SKIP_DIRS)")
    elseif(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${c} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${c}/CMakeLists.txt)
      add_subdirectory(${c})
    endif()
  endforeach()
endfunction()

add_subdirectory(control)
add_subdirectory(design)
add_subdirectory(reports)
add_subdirectory(tools)
add_subdirectory(tests)
