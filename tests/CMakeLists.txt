find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per area (conventions: no giant test binary).
function(loopdyn_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE loopdyn::loopdyn GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # tests/support/*.hpp
  target_compile_definitions(${name} PRIVATE
    LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LOOPDYN_CLI="$<TARGET_FILE:loopdyn_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endfunction()

loopdyn_test(kinematics_test
  kinematics/forward_kinematics_test.cpp
  kinematics/implicit_constraints_test.cpp
  kinematics/assembly_test.cpp
  kinematics/explicit_constraints_test.cpp
  kinematics/robots_crosscheck_test.cpp)
loopdyn_test(io_test io/load_model_test.cpp model/build_model_test.cpp)
loopdyn_test(dynamics_test dynamics/rnea_test.cpp dynamics/closed_chain_test.cpp)
loopdyn_test(regressor_test regressor/base_parameters_test.cpp)
loopdyn_test(cli_test cli/cli_test.cpp)
add_dependencies(cli_test loopdyn_cli)
