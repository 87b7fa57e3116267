# The stability suite (issue 8, docs/stability.md): runs configs/stability/*.json through the
# dlmfd executable with a timeout and checks the outputs. `bench_stability` runs them all; the
# CI subset is tests/stability (label "stability").
add_executable(bench_stability stability_suite.cpp)
target_link_libraries(bench_stability PRIVATE dlm_io dlm_study dlm_warnings)
target_compile_definitions(bench_stability PRIVATE DLMFD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                   DLMFD_BINARY="$<TARGET_FILE:dlmfd>")
add_dependencies(bench_stability dlmfd)
add_dependencies(bench bench_stability)
