# Benchmarks print tables of time and memory; they are never timed assertions. One subfolder per
# module; run them with `cmake --build build --target bench` or the executables directly.
add_custom_target(bench)
foreach(module fluid particles coupler io stability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
