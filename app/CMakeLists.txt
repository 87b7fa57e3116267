# dlmfd: the command-line program (run, check, keys, study): commands, the run driver on
# coupler::TimeLoop, signals, progress. Built as build/dlmfd.
file(GLOB DLM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dlmfd ${DLM_APP_SOURCES})
target_link_libraries(dlmfd PRIVATE dlm_io dlm_study CLI11::CLI11 dlm_warnings)
set_target_properties(dlmfd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
