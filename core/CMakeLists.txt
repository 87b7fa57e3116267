# dlm_core: foundations shared by every module (the model registry, the declarations of model
# parameters, the processes of a run). Depends on nothing of ours; links MPI (Parallel.cpp).
add_library(dlm_core STATIC Parallel.cpp)
target_include_directories(dlm_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dlm_core PRIVATE MPI::MPI_C dlm_warnings)
# The C API only: mpi.h would otherwise pull in Open MPI's deprecated C++ bindings.
target_compile_definitions(dlm_core PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
