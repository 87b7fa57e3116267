# dlm_particles: rigid bodies, particle meshes, collisions, integrators. Knows no fluid.
file(GLOB DLM_PARTICLES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dlm_particles ${DLM_PARTICLES_SOURCES})
target_include_directories(dlm_particles PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dlm_particles PUBLIC dlm_core Eigen3::Eigen
                      PRIVATE SUNDIALS::cvode_shared SUNDIALS::sunlinsoldense_shared
                              SUNDIALS::sunmatrixdense_shared SUNDIALS::nvecserial_shared dlm_warnings)
