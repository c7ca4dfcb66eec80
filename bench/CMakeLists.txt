find_package(benchmark REQUIRED)

# All benchmark programs at once: cmake --build build --target loopdyn_benchmarks (scripts/bench.sh
# builds it, then runs every build/bench/loopdyn_bench_*).
add_custom_target(loopdyn_benchmarks)

# Loop-closure kinematics timings per robot model: explicit solution (TE, DE) against the
# implicit one (Newton on h(q1, q2) = 0), and passive rates by jets against B = -J2^-1 J1.
# Run: ./build/bench/loopdyn_bench_kinematics (prints the usual table, then ratios).
add_executable(loopdyn_bench_kinematics kinematics_bench.cpp)
target_link_libraries(loopdyn_bench_kinematics PRIVATE loopdyn::loopdyn benchmark::benchmark)
target_compile_definitions(loopdyn_bench_kinematics PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_kinematics PRIVATE -Wall -Wextra)

# Closed-chain dynamics timings per robot model: inverse dynamics with W from the implicit form
# (IC) or from the explicit one (TE, DE), regressor, M/c/g, the open-tree RNEA alone and forward
# dynamics. Run: ./build/bench/loopdyn_bench_dynamics (prints the usual table, then ns/call and
# the ratios to the TE inverse dynamics).
add_executable(loopdyn_bench_dynamics dynamics_bench.cpp)
target_link_libraries(loopdyn_bench_dynamics PRIVATE loopdyn::loopdyn benchmark::benchmark)
target_compile_definitions(loopdyn_bench_dynamics PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_dynamics PRIVATE -Wall -Wextra)

# Base-parameter timings per robot model (offline computations, milliseconds, a few calls each):
# symbolic_base_parameters (tree and closed-loop rules with GiNaC, completed and checked numerically)
# and numeric_base_parameters (stacked regressor, SVD rank, greedy choice, K), with the file's gravity.
# Run: ./build/bench/loopdyn_bench_base_parameters (prints the usual table, then the ratios to Numeric).
add_executable(loopdyn_bench_base_parameters base_parameters_bench.cpp)
target_link_libraries(loopdyn_bench_base_parameters PRIVATE loopdyn::loopdyn benchmark::benchmark)
target_compile_definitions(loopdyn_bench_base_parameters PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_base_parameters PRIVATE -Wall -Wextra)

# Generated C (loopdyn codegen, compiled as strict C99) against the library's numeric path, per
# robot model: feedforward against closed_state(IC|TE|DE) + inverse_dynamics, the minimal
# regressor against closed_state(TE) + regressor + base_regressor, M and g alone, and the whole
# generation for the KR 700 PA. The C gets its own ids (*_bench), apart from the tests' library.
# Run: ./build/bench/loopdyn_bench_codegen (prints the usual table, then library / generated ratios).
loopdyn_generate_c(bench_kr700pa ROBOT robots/kr700pa.yaml ID kr700pa_bench)
loopdyn_generate_c(bench_mpl800 ROBOT robots/mpl800.yaml ID mpl800_bench)
add_library(loopdyn_bench_generated STATIC ${bench_kr700pa} ${bench_mpl800})
target_include_directories(loopdyn_bench_generated PUBLIC ${bench_kr700pa_DIR} ${bench_mpl800_DIR})
loopdyn_strict_c99(loopdyn_bench_generated)
add_executable(loopdyn_bench_codegen codegen_bench.cpp)
target_link_libraries(loopdyn_bench_codegen PRIVATE loopdyn::loopdyn loopdyn_bench_generated benchmark::benchmark)
target_compile_definitions(loopdyn_bench_codegen PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_codegen PRIVATE -Wall -Wextra)

# The generated C feedforward against MuJoCo's inverse dynamics (mj_inverse) on the model loopdyn
# exports (loopdyn export --format mjcf; Debian libmujoco-dev), per palletizer, at the same states.
# Run: ./build/bench/loopdyn_bench_mujoco (prints the usual table, then mj_inverse / generated ratios).
include(${PROJECT_SOURCE_DIR}/cmake/LoopdynMujoco.cmake)
add_executable(loopdyn_bench_mujoco mujoco_bench.cpp)
target_link_libraries(loopdyn_bench_mujoco PRIVATE loopdyn::loopdyn loopdyn_bench_generated benchmark::benchmark mujoco::mujoco)
target_compile_definitions(loopdyn_bench_mujoco PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_mujoco PRIVATE -Wall -Wextra)

# Growth with the robot's size, on the generated stack of N parallelograms (N loops, 3N base
# parameters; tests/support/parallelogram_stack.hpp): symbolic_base_parameters and generate_code
# (the CLI's search for the cheapest loop formulation, with and without the base parameters, and one
# fixed formulation) against N.
# Run: ./build/bench/loopdyn_bench_scaling (about two minutes; prints the usual table, then per
# benchmark and N the time per call with t(N)/t(N-1), t(N)/t(N/2) and log2 t(N)/t(N/2)).
add_executable(loopdyn_bench_scaling scaling_bench.cpp)
target_link_libraries(loopdyn_bench_scaling PRIVATE loopdyn::loopdyn benchmark::benchmark)
target_include_directories(loopdyn_bench_scaling PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(loopdyn_bench_scaling PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_scaling PRIVATE -Wall -Wextra)

# The commissioning loop on the KR 700 PA type: identify (wls, consistent) on 100 000 samples and
# the excitation design. Run: ./build/bench/loopdyn_bench_identification.
add_executable(loopdyn_bench_identification identification_bench.cpp)
target_link_libraries(loopdyn_bench_identification PRIVATE loopdyn::loopdyn benchmark::benchmark)
target_compile_definitions(loopdyn_bench_identification PRIVATE LOOPDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(loopdyn_bench_identification PRIVATE -Wall -Wextra)

# loopdyn_benchmarks builds every program of this directory (a new one needs no entry here).
get_property(bench_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(t IN LISTS bench_targets)
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "EXECUTABLE")
    add_dependencies(loopdyn_benchmarks ${t})
  endif()
endforeach()
