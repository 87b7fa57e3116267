# dlm_core: header-only foundations shared by every module (the model registry and the
# declarations of model parameters). Depends on nothing of ours.
add_library(dlm_core INTERFACE)
target_include_directories(dlm_core INTERFACE ${CMAKE_SOURCE_DIR})
