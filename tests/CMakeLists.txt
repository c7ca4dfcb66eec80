find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per area (conventions: no giant test binary).
function(loopdyn_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE loopdyn::loopdyn GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LOOPDYN_CLI="$<TARGET_FILE:loopdyn_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
