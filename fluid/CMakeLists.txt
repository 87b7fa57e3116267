# dlm_fluid: incompressible flow on the structured triangular mesh. Knows no particle.
file(GLOB DLM_FLUID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dlm_fluid ${DLM_FLUID_SOURCES})
target_include_directories(dlm_fluid PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dlm_fluid PUBLIC dlm_core Eigen3::Eigen PRIVATE PkgConfig::FFTW3 PkgConfig::PETSC MPI::MPI_C dlm_warnings)
# PETSc's headers include mpi.h: the C API only (no deprecated C++ bindings).
target_compile_definitions(dlm_fluid PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
