cmake_minimum_required(VERSION 3.20)
project(loopdyn VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LOOPDYN_BUILD_TESTS "Build the GoogleTest suite" ON)
include(cmake/LoopdynCodegen.cmake)

# Off by default: scripts/bench.sh turns it on to run them, scripts/test.sh to check that they compile.
option(LOOPDYN_BUILD_BENCH "Build the Google Benchmark programs (bench/)" OFF)

# Off by default; scripts/sanitize.sh turns both on (with clang) for the CI's second build.
option(LOOPDYN_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOOPDYN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(LOOPDYN_SANITIZE)
  # -fno-sanitize-recover: undefined behaviour stops the test (and fails it) instead of printing on
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LOOPDYN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LOOPDYN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang, as scripts/sanitize.sh does")
  endif()
  # coverage feedback for the fuzzers in every object; the fuzz programs link libFuzzer itself
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)  # MATLAB .mat recordings (identification/recording)
find_package(ZLIB REQUIRED)  # the headers of compressed .mat variables, checked before libmatio reads them
# The SDP solvers of the identification (cmake/FindSDPA.cmake, cmake/FindDSDP.cmake: SDPA::SDPA
# with MUMPS, LAPACK, BLAS and pthreads; DSDP::DSDP).
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(SDPA REQUIRED)
find_package(DSDP REQUIRED)
# NLopt (Debian libnlopt-dev): the excitation design's optimiser (src/identification/excitation.cpp,
# C API). Its CMake package defines NLopt::nlopt (libnlopt-cxx-dev installs a second one with
# NLopt::nlopt_cxx); whichever is found, the installed package config finds it again.
find_package(NLopt 2.7 REQUIRED)
if(TARGET NLopt::nlopt)
  set(LOOPDYN_NLOPT NLopt::nlopt)
else()
  set(LOOPDYN_NLOPT NLopt::nlopt_cxx)
endif()

# The library, area by area in layer order (tests/architecture/layers_test.cpp checks that no area
# includes a later one; README.md "Architecture").
add_library(loopdyn
  src/model/model.cpp
  src/model/errors.cpp
  src/model/parameters.cpp
  src/model/spring_law.cpp
  src/model/symbolic_geometry.cpp
  src/model/expression_text.cpp
  src/model/version.cpp
  src/model/markup.cpp
  src/description/parse.cpp
  src/kinematics/implicit_constraints.cpp
  src/kinematics/assembly.cpp
  src/kinematics/explicit_constraints.cpp
  src/kinematics/solve_point.cpp
  src/kinematics/workspace.cpp
  src/kinematics/spring_geometry.cpp
  src/build/build_model.cpp
  src/build/topology.cpp
  src/build/reference.cpp
  src/build/loop_plans.cpp
  src/build/load_model.cpp
  src/build/springs.cpp
  src/dynamics/closed_chain.cpp
  src/dynamics/drive_train.cpp
  src/dynamics/springs.cpp
  src/regressor/numeric_base.cpp
  src/regressor/symbolic_base.cpp
  src/codegen/expr.cpp
  src/codegen/emit.cpp
  src/codegen/tracer.cpp
  src/codegen/programs.cpp
  src/codegen/generate.cpp
  src/assumptions/assumptions.cpp
  src/study/trajectories.cpp
  src/study/compare.cpp
  src/study/variant_base.cpp
  src/identification/parametrization.cpp
  src/identification/recording.cpp
  src/identification/filter.cpp
  src/identification/sdp.cpp
  src/identification/sdp_sdpa.cpp
  src/identification/sdp_dsdp.cpp
  src/identification/excitation.cpp
  src/identification/identify.cpp
  src/identification/simulate.cpp
  src/export/mjcf.cpp
)
add_library(loopdyn::loopdyn ALIAS loopdyn)
target_include_directories(loopdyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loopdyn PUBLIC Eigen3::Eigen PkgConfig::GINAC fmt::fmt PRIVATE yaml-cpp PkgConfig::MATIO ZLIB::ZLIB SDPA::SDPA DSDP::DSDP ${LOOPDYN_NLOPT})
target_compile_options(loopdyn PRIVATE -Wall -Wextra)
target_compile_definitions(loopdyn PRIVATE LOOPDYN_VERSION_STRING="${PROJECT_VERSION}")

# The command line (tools/cli_main.hpp: run_cli) as a library, for the tool and the command-line fuzz target.
add_library(loopdyn_cli_lib STATIC tools/cli_main.cpp tools/cli_common.cpp tools/report.cpp
  tools/check_command.cpp tools/kinematics_command.cpp tools/trajectory_command.cpp tools/invdyn_command.cpp
  tools/regressor_command.cpp tools/base_params_command.cpp tools/codegen_command.cpp tools/compare_command.cpp
  tools/excite_command.cpp tools/identify_command.cpp tools/identified_files.cpp tools/simulate_command.cpp tools/export_command.cpp
  tools/assume_option.cpp tools/parameter_set.cpp tools/compiled_timer.cpp tools/html_report.cpp tools/chart_page.cpp tools/owned_files.cpp
  tools/view_command.cpp tools/view_scene.cpp tools/view_page.cpp tools/view_svg.cpp tools/progress.cpp tools/identify_report.cpp)
target_link_libraries(loopdyn_cli_lib PUBLIC loopdyn nlohmann_json::nlohmann_json CLI11::CLI11 yaml-cpp ${CMAKE_DL_LIBS})
target_compile_options(loopdyn_cli_lib PRIVATE -Wall -Wextra)
add_executable(loopdyn_cli tools/loopdyn.cpp)
set_target_properties(loopdyn_cli PROPERTIES OUTPUT_NAME loopdyn)
target_link_libraries(loopdyn_cli PRIVATE loopdyn_cli_lib)
target_compile_options(loopdyn_cli PRIVATE -Wall -Wextra)

# Installed package: find_package(loopdyn) gives loopdyn::loopdyn (tests/consumer checks it)
include(CMakePackageConfigHelpers)
install(TARGETS loopdyn EXPORT loopdynTargets
  ARCHIVE DESTINATION lib LIBRARY DESTINATION lib RUNTIME DESTINATION bin INCLUDES DESTINATION include)
install(TARGETS loopdyn_cli RUNTIME DESTINATION bin)
install(DIRECTORY include/ DESTINATION include)
install(EXPORT loopdynTargets NAMESPACE loopdyn:: DESTINATION lib/cmake/loopdyn)
configure_package_config_file(cmake/loopdynConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/loopdynConfig.cmake
  INSTALL_DESTINATION lib/cmake/loopdyn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/loopdynConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/loopdynConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/loopdynConfigVersion.cmake
  cmake/LoopdynCodegen.cmake cmake/FindSDPA.cmake cmake/FindDSDP.cmake DESTINATION lib/cmake/loopdyn)

if(LOOPDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LOOPDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
