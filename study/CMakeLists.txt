# dlm_study: `dlmfd study` (ladders of child runs, metrics against exact values or the finest
# run, reports) and the child-process and CSV helpers it shares with bench/stability. STUDY.json
# is read with io's schema-driven JsonReader, hence the private nlohmann-json.
file(GLOB DLM_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dlm_study ${DLM_STUDY_SOURCES})
target_link_libraries(dlm_study PUBLIC dlm_io PRIVATE nlohmann_json::nlohmann_json dlm_warnings)
