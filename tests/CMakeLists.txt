# One test executable per module folder; each folder's CMakeLists.txt calls dlm_add_tests().
# Labels: unit, convergence, regression, scene, stability. The whole suite runs in CI (README
# test command).

# Tests see the headers of the modules they link and tests/ (helpers such as tests/cli/Shell.hpp).
dlm_include_view(tests DLM_TESTS_VIEW)

# dlm_add_tests(NAME name SOURCES ... LIBS ... [LABELS ...])
function(dlm_add_tests)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main dlm_warnings)
  target_include_directories(${T_NAME} PRIVATE ${DLM_TESTS_VIEW})
  target_compile_definitions(${T_NAME} PRIVATE DLMFD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               DLMFD_BINARY="$<TARGET_FILE:dlmfd>")
  # Passive OpenMP waiting: spinning threads slow a shared 2-core machine badly.
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${T_LABELS}" TIMEOUT 600
                                  ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

foreach(module core fluid particles coupler io study cli stability deps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
