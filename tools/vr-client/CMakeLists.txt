# The VR reference clients' tests (ctest): the JSON Schemas under ajv, the browser client in Chromium against a
# real rig run, the C# client under Mono against a real rig run. npm packages come from `npm ci` here (tools/setup).
find_program(NODE node REQUIRED)
find_program(MCS mcs REQUIRED)
add_test(NAME vr_schema_test COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/schema.test.mjs)
add_test(NAME vr_browser_e2e COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/e2e.test.mjs)
set_tests_properties(vr_browser_e2e PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
  ENVIRONMENT "FORCEBOT=$<TARGET_FILE:forcebot>;OUT=${PROJECT_BINARY_DIR}/test-out/vr_browser_e2e")
add_test(NAME vr_csharp_e2e COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/csharp_e2e.sh $<TARGET_FILE:forcebot>
  ${PROJECT_BINARY_DIR}/test-out/vr_csharp_e2e)
set_tests_properties(vr_csharp_e2e PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
