# The CI subset of the stability suite (docs/stability.md): a few of the cheapest cases of
# configs/stability/, each run through bench_stability, which fails if any check fails.
if(DLMFD_BUILD_BENCH)
  dlm_add_tests(NAME stability_tests SOURCES test_stability.cpp LABELS stability)
  target_compile_definitions(stability_tests
                             PRIVATE DLMFD_STABILITY_SUITE="$<TARGET_FILE:bench_stability>")
  add_dependencies(stability_tests bench_stability dlmfd)
endif()
