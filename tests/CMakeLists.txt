find_package(GTest REQUIRED)
include(GoogleTest)

# The optimisation of the test code itself (the library keeps its build type's): -O1 in a Release
# build compiles the test sources (half of the whole build) about 40 % faster than -O3 and runs them
# as fast, since the work is in the library; scripts/sanitize.sh gives -O0.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(LOOPDYN_TEST_OPT_FLAGS "-O1" CACHE STRING "Optimisation flags of the test sources")
else()
  set(LOOPDYN_TEST_OPT_FLAGS "" CACHE STRING "Optimisation flags of the test sources")
endif()
separate_arguments(loopdyn_test_opt UNIX_COMMAND "${LOOPDYN_TEST_OPT_FLAGS}")

# The test binaries a sanitized build (LOOPDYN_SANITIZE, scripts/sanitize.sh) builds and runs: the
# description loader and model build, the code generation and the whole command line (every command
# on the shipped robots: kinematics, dynamics, base parameters, code generation, the study and the
# identification, their files and their errors, under ASan and UBSan). Compiling and running all of
# them a second time with the sanitizers would take CI's 2 cores another 30 minutes; the others
# (kinematics, dynamics, identification, the readers of the generated code, ...) run in the Release
# build, and the inputs are fuzzed (tests/fuzz).
set(loopdyn_sanitized_tests build_test codegen_test cli_test)

# One test binary per area (conventions: no giant test binary).
function(loopdyn_test name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${loopdyn_test_opt})
  if(LOOPDYN_SANITIZE)
    target_compile_definitions(${name} PRIVATE LOOPDYN_SANITIZED)
  endif()
  if(LOOPDYN_SANITIZE AND NOT name IN_LIST loopdyn_sanitized_tests)
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    target_link_libraries(${name} PRIVATE loopdyn::loopdyn GTest::gtest_main)
    return()
  endif()
  target_link_libraries(${name} PRIVATE loopdyn::loopdyn GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # tests/support/*.hpp
  target_compile_definitions(${name} PRIVATE
    LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LOOPDYN_CLI="$<TARGET_FILE:loopdyn_cli>")
  if(loopdyn_test_label)  # set around the call for a binary whose tests all carry a label
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${loopdyn_test_label})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  endif()
endfunction()

loopdyn_test(architecture_test architecture/layers_test.cpp architecture/checked_entries_test.cpp)
loopdyn_test(kinematics_test
  kinematics/forward_kinematics_test.cpp
  kinematics/implicit_constraints_test.cpp
  kinematics/assembly_test.cpp
  kinematics/explicit_constraints_test.cpp
  kinematics/solve_point_test.cpp
  kinematics/workspace_test.cpp
  kinematics/robots_crosscheck_test.cpp)
# 10 000 random moves per shipped robot (label long: a few minutes; ctest -L long)
set(loopdyn_test_label long)
loopdyn_test(long_run_test kinematics/long_run_test.cpp)
unset(loopdyn_test_label)
loopdyn_test(build_test build/load_model_test.cpp build/build_model_test.cpp build/springs_test.cpp
           model/expression_text_test.cpp)
loopdyn_test(dynamics_test dynamics/rnea_test.cpp dynamics/closed_chain_test.cpp dynamics/springs_test.cpp)
loopdyn_test(regressor_test regressor/base_parameters_test.cpp regressor/parallelogram_stack_test.cpp)
loopdyn_test(codegen_test codegen/expr_test.cpp codegen/generate_test.cpp codegen/payload_test.cpp
             codegen/springs_codegen_test.cpp)
# The readers of the emitted Structured Text and Octave text (tests/support/*_reader.*), compiled
# once for the text tests of both languages.
add_library(loopdyn_test_readers STATIC support/code_reader.cpp support/st_reader.cpp support/octave_reader.cpp)
if(LOOPDYN_SANITIZE)
  set_target_properties(loopdyn_test_readers PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
target_link_libraries(loopdyn_test_readers PUBLIC loopdyn::loopdyn)
target_include_directories(loopdyn_test_readers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(loopdyn_test_readers PRIVATE -Wall -Wextra)
# Pages loaded in headless Chromium (tests/support/browser.*): console messages, DOM, screenshot
# pixels (libpng); used by the tests of loopdyn view and of the report pages.
find_package(PNG REQUIRED)
add_library(loopdyn_test_browser STATIC support/browser.cpp)
if(LOOPDYN_SANITIZE)
  set_target_properties(loopdyn_test_browser PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
target_link_libraries(loopdyn_test_browser PUBLIC PNG::PNG fmt::fmt GTest::gtest)
target_include_directories(loopdyn_test_browser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(loopdyn_test_browser PRIVATE -Wall -Wextra)
loopdyn_test(st_text_test codegen/st_text_test.cpp)
target_link_libraries(st_text_test PRIVATE loopdyn_test_readers)
loopdyn_test(octave_text_test codegen/octave_text_test.cpp)
target_link_libraries(octave_text_test PRIVATE loopdyn_test_readers)
# PLCopen XML: schema validation by xmllint (libxml2-utils), the ST rebuilt from the XML interpreted.
loopdyn_test(plcopen_test codegen/plcopen_test.cpp)
target_link_libraries(plcopen_test PRIVATE loopdyn_test_readers)
# The generated C of every shipped robot (and the KR 700 PA in single precision), compiled as
# strict C99 and checked against the library (tests/codegen/generated_c_test.cpp).
set(generated_sources)
set(generated_dirs)
set(generated_list "")
foreach(robot fourbar fourbar_rotating_base kr700pa kr700pa_balanced kr700pa_table lifting_fourbar mpl800 parallelogram)
  loopdyn_generate_c(gen ROBOT robots/${robot}.yaml ID ${robot})
  list(APPEND generated_sources ${gen})
  list(APPEND generated_dirs ${gen_DIR})
  string(APPEND generated_list " X(${robot}, \"robots/${robot}.yaml\")")
  foreach(fn feedforward regressor mass coriolis gravity passive base_parameters)
    string(APPEND generated_includes "#include \"${robot}_${fn}.h\"\n")
  endforeach()
endforeach()
string(APPEND generated_includes "#include \"kr700pa_f32_feedforward.h\"\n")
# a loop that cannot close inside the q2 range and has a dead point (the status codes)
string(APPEND generated_includes "#include \"mpl800dc_feedforward.h\"\n#include \"mpl800dc_f32_feedforward.h\"\n")
# the payload as a run-time input
string(APPEND generated_includes "#include \"kr700pa_pl_feedforward.h\"\n#include \"kr700pa_pl_payload_box.h\"\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/all_headers.h.in "// all generated headers (tests/CMakeLists.txt)\n${generated_includes}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/all_headers.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/all_headers.h COPYONLY)
loopdyn_generate_c(gen32 ROBOT robots/kr700pa.yaml ID kr700pa_f32 REAL32)
list(APPEND generated_sources ${gen32})
list(APPEND generated_dirs ${gen32_DIR})
loopdyn_generate_c(gendc ROBOT tests/data/mpl800_dc_domain.yaml ID mpl800dc)
loopdyn_generate_c(gendc32 ROBOT tests/data/mpl800_dc_domain.yaml ID mpl800dc_f32 REAL32)
list(APPEND generated_sources ${gendc} ${gendc32})
list(APPEND generated_dirs ${gendc_DIR} ${gendc32_DIR})
loopdyn_generate_c(genpl ROBOT robots/kr700pa.yaml ID kr700pa_pl PAYLOAD)
list(APPEND generated_sources ${genpl})
list(APPEND generated_dirs ${genpl_DIR})
add_library(generated_robots STATIC ${generated_sources})
if(LOOPDYN_SANITIZE)
  set_target_properties(generated_robots PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
target_include_directories(generated_robots PUBLIC ${generated_dirs})
loopdyn_strict_c99(generated_robots)
loopdyn_test(generated_c_test codegen/generated_c_test.cpp)
# identify --out, then codegen of the identified description (tests/codegen/identified_codegen_test.cpp)
loopdyn_test(identified_codegen_test codegen/identified_codegen_test.cpp)
add_dependencies(identified_codegen_test loopdyn_cli)
# codegen --motor-torques in every language, the C compiled by the build's C compiler
loopdyn_test(motor_torques_test codegen/motor_torques_test.cpp)
target_link_libraries(motor_torques_test PRIVATE loopdyn_test_readers)
target_compile_definitions(motor_torques_test PRIVATE LOOPDYN_TEST_CC="${CMAKE_C_COMPILER}")
target_link_libraries(generated_c_test PRIVATE generated_robots)
target_include_directories(generated_c_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(generated_c_test PRIVATE "LOOPDYN_GENERATED_ROBOTS=${generated_list}")

loopdyn_test(study_test study/trajectories_test.cpp study/compare_test.cpp)

# Identification: measurement files (libmatio for the .mat test files), preprocessing, the
# parametrization, the SDP, estimators, excitation design.
loopdyn_test(identification_test identification/recording_test.cpp identification/filter_test.cpp
  identification/parametrization_test.cpp identification/sdp_test.cpp identification/identify_test.cpp
  identification/excitation_test.cpp identification/coupled_drive_test.cpp)
target_link_libraries(identification_test PRIVATE PkgConfig::MATIO)

# The report pages of `loopdyn compare --report` and `loopdyn identify --report` (tools/): their
# data, and the pages in headless Chromium (the identify page made by the command-line tool).
loopdyn_test(html_report_test study/html_report_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/html_report.cpp ${PROJECT_SOURCE_DIR}/tools/chart_page.cpp
  ${PROJECT_SOURCE_DIR}/tools/owned_files.cpp)
target_include_directories(html_report_test PRIVATE ${PROJECT_SOURCE_DIR}/tools)
if(NOT LOOPDYN_SANITIZE)
  target_link_libraries(html_report_test PRIVATE nlohmann_json::nlohmann_json loopdyn_test_browser)
  add_dependencies(html_report_test loopdyn_cli)
endif()

# loopdyn view (tools/view_*): the scene against an independent MDH product, the page and the
# sketch in headless Chromium, the command line.
loopdyn_test(view_test view/view_test.cpp)
if(TARGET view_test AND NOT LOOPDYN_SANITIZE)
  target_link_libraries(view_test PRIVATE loopdyn_cli_lib loopdyn_test_browser)
  target_include_directories(view_test PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_compile_definitions(view_test PRIVATE LOOPDYN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(view_test loopdyn_cli)
endif()

# The MuJoCo export (export/mjcf.hpp) loaded and checked by MuJoCo itself (Debian libmujoco-dev, a
# test dependency only): kinematics, inertias, inverse dynamics and the palletizers' open-loop cycle.
include(${PROJECT_SOURCE_DIR}/cmake/LoopdynMujoco.cmake)
loopdyn_test(export_test export/mjcf_test.cpp)
target_link_libraries(export_test PRIVATE mujoco::mujoco)
# The MuJoCo settings (integrator, timestep, softness) compared on both palletizers' cycle: label long.
set(loopdyn_test_label long)
loopdyn_test(export_settings_test export/mjcf_settings_test.cpp)
unset(loopdyn_test_label)
target_link_libraries(export_settings_test PRIVATE mujoco::mujoco)

loopdyn_test(cli_test cli/cli_test.cpp cli/identify_robustness_test.cpp cli/io_robustness_test.cpp
             cli/model_robustness_test.cpp cli/motor_side_test.cpp cli/ux_test.cpp cli/docs_test.cpp)
add_dependencies(cli_test loopdyn_cli)
target_link_libraries(cli_test PRIVATE util)  # forkpty: the progress line on a pseudo-terminal (tests/cli/ux_test.cpp)

# The whole study of docs/simplifications.md on both palletizers (about a minute): label long,
# skipped by scripts/test.sh and CI; run with ctest -L long.
add_test(NAME study_both_palletizers
  COMMAND sh -c "'$<TARGET_FILE:loopdyn_cli>' compare robots/kr700pa.yaml --payload-mass 630 --samples 1000 --json >/dev/null && '$<TARGET_FILE:loopdyn_cli>' compare robots/mpl800.yaml --payload-mass 720 --samples 1000 --json >/dev/null"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(study_both_palletizers PROPERTIES LABELS long)

# The installed package (find_package(loopdyn), loopdyn::loopdyn) in a user's project.
if(NOT LOOPDYN_SANITIZE)  # installs and builds a user's project: the Release build's test
  add_test(NAME installed_package_consumer
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()


# Fuzz targets (tests/fuzz/fuzz_*.cpp, LLVMFuzzerTestOneInput): in every build a replay program runs
# each over its seed corpus (a test); with LOOPDYN_FUZZ=ON also a libFuzzer program fuzz_NAME
# (scripts/sanitize.sh runs them for a fixed time, scripts/fuzz.sh longer).
set(fuzz_corpus_description ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/description ${PROJECT_SOURCE_DIR}/robots
    ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_SOURCE_DIR}/data/bad)
set(fuzz_corpus_recording ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/recording)
set(fuzz_corpus_cli ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/cli)
set(fuzz_corpus_identify ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/identify)
set(fuzz_corpus_mat ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/mat)
foreach(target description recording mat cli identify)
  set(libs loopdyn::loopdyn)
  if(target STREQUAL "cli")
    set(libs loopdyn_cli_lib)
  endif()
  add_executable(fuzz_${target}_replay fuzz/fuzz_${target}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_${target}_replay PRIVATE ${libs})
  target_include_directories(fuzz_${target}_replay PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_compile_definitions(fuzz_${target}_replay PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          LOOPDYN_FUZZ_REPLAY)
  target_compile_options(fuzz_${target}_replay PRIVATE -Wall -Wextra)
  add_test(NAME fuzz_${target}_corpus COMMAND fuzz_${target}_replay ${fuzz_corpus_${target}}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_${target}_corpus PROPERTIES LABELS fuzz)
  if(LOOPDYN_FUZZ)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${libs})
    target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
    target_compile_definitions(fuzz_${target} PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
