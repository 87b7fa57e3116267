# The module graph and its enforcement (DESIGN.md section 1: a target exposes only its own
# folder's headers).
#
# Every module folder is included as `#include "folder/Header.hpp"`. Instead of the source root
# (which would let any file include any header), each module target gets an include "view": a
# folder in the build tree holding a single symlink named after the module,
#   <build>/include_views/fluid/fluid -> <source>/fluid
# as its include directory (PUBLIC for libraries). A target therefore sees the headers of its
# own folder and of the modules it links (transitively, through their PUBLIC links), and no
# others: `#include "particles/..."` in fluid/ fails to compile with "No such file". Quoted
# includes are first looked up beside the including file, which never holds another module's
# folder.
#
# dlm_module(NAME <folder> [TARGET <target>] [DEPS <module>...])
#   Adds <folder> (if it exists and its target is not defined yet), replaces the source root in
#   the target's include directories by the view, and checks that the target links no dlm_*
#   module outside DEPS (a configure error names it). TARGET defaults to dlm_<folder>. A folder
#   that does not exist (yet) is skipped, so the table can name modules before they land.
#   scripts/check-deps reads the same calls to check every #include of the sources.
#
# dlm_include_view(<folder> <out-var>)
#   Creates the view of any source folder (tests/ use it for their shared helpers) and returns
#   its path.

set(DLM_INCLUDE_VIEWS ${CMAKE_BINARY_DIR}/include_views)

function(dlm_include_view folder out_var)
  set(view ${DLM_INCLUDE_VIEWS}/${folder})
  file(MAKE_DIRECTORY ${view})
  file(REMOVE ${view}/${folder})
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${folder} ${view}/${folder} SYMBOLIC)
  set(${out_var} ${view} PARENT_SCOPE)
endfunction()

# Drops every entry of the target's list property that names the source root.
function(_dlm_drop_source_root target property)
  get_target_property(dirs ${target} ${property})
  if(NOT dirs)
    return()
  endif()
  get_filename_component(root ${CMAKE_SOURCE_DIR} REALPATH)
  set(kept)
  foreach(d IN LISTS dirs)
    get_filename_component(real ${d} REALPATH)
    if(NOT real STREQUAL root)
      list(APPEND kept ${d})
    endif()
  endforeach()
  set_property(TARGET ${target} PROPERTY ${property} ${kept})
endfunction()

function(dlm_module)
  cmake_parse_arguments(M "" "NAME;TARGET" "DEPS" ${ARGN})
  if(NOT M_TARGET)
    set(M_TARGET dlm_${M_NAME})
  endif()
  if(NOT EXISTS ${CMAKE_SOURCE_DIR}/${M_NAME}/CMakeLists.txt)
    return()
  endif()
  if(NOT TARGET ${M_TARGET})
    add_subdirectory(${CMAKE_SOURCE_DIR}/${M_NAME} ${CMAKE_BINARY_DIR}/${M_NAME})
  endif()
  if(NOT TARGET ${M_TARGET})
    message(FATAL_ERROR "${M_NAME}/CMakeLists.txt defines no target ${M_TARGET}")
  endif()

  dlm_include_view(${M_NAME} view)
  get_target_property(type ${M_TARGET} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    _dlm_drop_source_root(${M_TARGET} INCLUDE_DIRECTORIES)
    set_property(TARGET ${M_TARGET} APPEND PROPERTY INCLUDE_DIRECTORIES ${view})
  endif()
  if(NOT type STREQUAL "EXECUTABLE")
    _dlm_drop_source_root(${M_TARGET} INTERFACE_INCLUDE_DIRECTORIES)
    set_property(TARGET ${M_TARGET} APPEND PROPERTY INTERFACE_INCLUDE_DIRECTORIES ${view})
  endif()

  # Every dlm_* module the target links must be declared.
  set(links)
  foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(l ${M_TARGET} ${property})
    if(l)
      list(APPEND links ${l})
    endif()
  endforeach()
  string(REGEX MATCHALL "dlm_[a-z_]+" linked "${links}")
  list(REMOVE_DUPLICATES linked)
  foreach(target IN LISTS linked)
    string(REGEX REPLACE "^dlm_" "" module ${target})
    if(NOT target STREQUAL "dlm_warnings" AND NOT module IN_LIST M_DEPS)
      message(FATAL_ERROR "${M_NAME}/ links ${target}, but the module graph (CMakeLists.txt) "
                          "gives ${M_NAME} only DEPS: ${M_DEPS}")
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY DLM_MODULES ${M_NAME})
endfunction()
