# dlm_io: formats only. JSON scenes -> option structs with validation (the only reader of
# scenes; nlohmann-json), HDF5 fields + XDMF, CSV trajectories and probes, checkpoint/restart,
# the run record. Its include directory is set by dlm_module (cmake/DlmModule.cmake).
file(GLOB DLM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dlm_io ${DLM_IO_SOURCES})
target_link_libraries(dlm_io PUBLIC dlm_coupler PRIVATE nlohmann_json::nlohmann_json HDF5::HDF5 dlm_warnings)
target_compile_definitions(dlm_io PRIVATE DLMFD_VERSION="${PROJECT_VERSION}"
                                          DLMFD_GIT_DESCRIBE="${DLMFD_GIT_DESCRIBE}")
