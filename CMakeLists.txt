# dlmfd: DLM/FD simulation of rigid particles in viscous fluids.
# One library target per module folder; arrows point down: fluid and particles know nothing of
# each other, coupler links both, io (formats) links the coupler, study links io, and the CLI
# (app/, the `dlmfd` executable) wires everything. The build enforces the graph (cmake/DlmModule.cmake).
cmake_minimum_required(VERSION 3.22)
project(dlmfd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DLMFD_WERROR "Treat warnings in dlmfd's own code as errors (on in CI)" OFF)
option(DLMFD_OPENMP "Use OpenMP threads where the code has parallel loops" ON)
option(DLMFD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DLMFD_BUILD_BENCH "Build the benchmarks in bench/" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)
# FFTW 3 (the fluid's fast pressure Poisson solver); Debian ships no CMake config, pkg-config it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# MPI (core/Parallel.hpp: runs of several processes) and PETSc 3.18 (the distributed velocity
# solver, fluid/PetscVelocityBlock.hpp); Debian's petsc-dev brings Open MPI and hypre.
find_package(MPI REQUIRED COMPONENTS C)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
if(DLMFD_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# Compile options shared by every target of ours (not by third-party headers).
add_library(dlm_warnings INTERFACE)
target_compile_options(dlm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(DLMFD_WERROR)
  target_compile_options(dlm_warnings INTERFACE -Werror)
endif()
if(DLMFD_OPENMP)
  target_link_libraries(dlm_warnings INTERFACE OpenMP::OpenMP_CXX)
endif()

# Version string for run.json: git describe at configure time.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE DLMFD_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT DLMFD_GIT_DESCRIBE)
  set(DLMFD_GIT_DESCRIBE "unknown")
endif()

# The module graph (DESIGN.md section 1): each module may link only its DEPS and sees only their
# headers (and, through their PUBLIC links, their dependencies'). scripts/check-deps reads these
# lines to check every #include. A folder that does not exist yet is skipped.
include(cmake/DlmModule.cmake)
dlm_module(NAME core)
dlm_module(NAME fluid DEPS core)
dlm_module(NAME particles DEPS core)
dlm_module(NAME coupler DEPS fluid particles)
dlm_module(NAME io DEPS coupler)
dlm_module(NAME study DEPS io)
dlm_module(NAME app TARGET dlmfd DEPS io study)

if(DLMFD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(DLMFD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
