# The dependency rule is enforced by the build (cmake/DlmModule.cmake): a target sees only the
# headers of the modules it links. Each probe is one source compiled with a module's view of
# the tree, outside the normal build (EXCLUDE_FROM_ALL); the tests build it and read the
# compiler's answer:
#   fluid including a particles header (and particles a fluid header), io including a study
#   header: "No such file";
#   a coupler source including fluid/ and particles/ headers (its declared dependencies): builds.
add_library(deps_probe_fluid_sees_no_particles OBJECT EXCLUDE_FROM_ALL fluid_includes_particles.cpp)
target_link_libraries(deps_probe_fluid_sees_no_particles PRIVATE dlm_fluid)
add_library(deps_probe_particles_sees_no_fluid OBJECT EXCLUDE_FROM_ALL particles_includes_fluid.cpp)
target_link_libraries(deps_probe_particles_sees_no_fluid PRIVATE dlm_particles)
add_library(deps_probe_io_sees_no_study OBJECT EXCLUDE_FROM_ALL io_includes_study.cpp)
target_link_libraries(deps_probe_io_sees_no_study PRIVATE dlm_io)
add_library(deps_probe_coupler_sees_its_deps OBJECT EXCLUDE_FROM_ALL coupler_includes_deps.cpp)
target_link_libraries(deps_probe_coupler_sees_its_deps PRIVATE dlm_coupler)

foreach(probe fluid_sees_no_particles particles_sees_no_fluid io_sees_no_study
              coupler_sees_its_deps)
  add_test(NAME deps.${probe}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target deps_probe_${probe})
  set_tests_properties(deps.${probe} PROPERTIES LABELS unit RUN_SERIAL ON)
endforeach()
set_tests_properties(deps.fluid_sees_no_particles PROPERTIES
                     PASS_REGULAR_EXPRESSION "particles/ParticleSystem.hpp: No such file")
set_tests_properties(deps.particles_sees_no_fluid PROPERTIES
                     PASS_REGULAR_EXPRESSION "fluid/FluidSolver.hpp: No such file")
set_tests_properties(deps.io_sees_no_study PROPERTIES
                     PASS_REGULAR_EXPRESSION "study/StudyConfig.hpp: No such file")
