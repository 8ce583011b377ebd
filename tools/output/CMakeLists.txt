# tools/output: output transactions for every forcebot command (lock on --out, work folder, manifest.json with
# the version, git describe, command line and sha256 of inputs and outputs, atomic swap into place).
find_package(OpenSSL REQUIRED)
set(version_cpp ${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp)
add_custom_target(forcebot_build_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${version_cpp} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_version.cmake
  BYPRODUCTS ${version_cpp}
  COMMENT "forcebot: git describe for the manifest")
add_library(forcebot_output output_dir.cpp ${version_cpp})
add_dependencies(forcebot_output forcebot_build_version)
forcebot_target(forcebot_output)
target_link_libraries(forcebot_output PUBLIC forcebot_common PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)

forcebot_test(output_dir_test SOURCES output_dir_test.cpp LIBS forcebot_output nlohmann_json::nlohmann_json)
