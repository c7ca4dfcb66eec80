find_package(benchmark REQUIRED)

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
