add_executable(bench_particles ParticleBench.cpp)
target_link_libraries(bench_particles PRIVATE dlm_particles dlm_warnings)
add_dependencies(bench bench_particles)

# Siconos Numerics (Debian libsiconos-numerics-dev), optional: the contact solver comparison
# of issue 14 (ContactSiconosBench.cpp). Not a dependency of dlmfd.
find_path(SICONOS_NUMERICS_INCLUDE siconos/numerics/FrictionContactProblem.h)
find_library(SICONOS_NUMERICS_LIB siconos_numerics)
if(SICONOS_NUMERICS_INCLUDE AND SICONOS_NUMERICS_LIB)
  add_executable(bench_contact_siconos ContactSiconosBench.cpp)
  target_include_directories(bench_contact_siconos SYSTEM PRIVATE
                             ${SICONOS_NUMERICS_INCLUDE}/siconos
                             ${SICONOS_NUMERICS_INCLUDE}/siconos/numerics)
  target_link_libraries(bench_contact_siconos PRIVATE dlm_particles dlm_warnings
                        ${SICONOS_NUMERICS_LIB})
  add_dependencies(bench bench_contact_siconos)
endif()
