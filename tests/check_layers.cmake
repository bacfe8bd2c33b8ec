# ctest layers.includes_follow_design: every project #include follows the arrows of
# DESIGN.md ("Layers") and of hifi/CMakeLists.txt (hifi's parts). A folder may include itself
# and the folders listed after its colon; app/, bench/, tests/ and studies/ may include anything.
#   cmake -DSOURCE_DIR=<repo> -P tests/check_layers.cmake
cmake_minimum_required(VERSION 3.20)
set(rules
  "core:core"
  "pcs:core"
  "rom:pcs,core"
  "fit:rom,hifi/run,pcs,core"
  "design:pcs,core"
  "render:core"
  "hifi/grid:core"
  "hifi/linalg:hifi/grid,core"
  "hifi/overset:hifi/linalg,hifi/grid,core"
  "hifi/flow:hifi/overset,hifi/linalg,hifi/grid,core"
  "hifi/coupling:pcs,core"
  "hifi/run:hifi/coupling,hifi/flow,hifi/overset,hifi/linalg,hifi/grid,pcs,core")
set(project_folders core pcs rom fit render hifi design app)

set(violations "")
set(checked 0)
foreach(rule IN LISTS rules)
  string(REPLACE ":" ";" parts "${rule}")
  string(REPLACE "," ";" parts "${parts}")
  list(GET parts 0 folder)
  list(SUBLIST parts 1 -1 allowed)
  list(REMOVE_ITEM allowed "")
  list(APPEND allowed ${folder})
  file(GLOB_RECURSE sources "${SOURCE_DIR}/${folder}/*.h" "${SOURCE_DIR}/${folder}/*.cpp")
  foreach(source IN LISTS sources)
    math(EXPR checked "${checked} + 1")
    file(STRINGS ${source} includes REGEX "^#include \"")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" target "${line}")
      string(REGEX MATCH "^[a-z_]+" top "${target}")
      if(NOT top IN_LIST project_folders)
        continue()  # a header of a library (e.g. "toml++/toml.hpp"), not ours
      endif()
      set(ok FALSE)
      foreach(a IN LISTS allowed)
        string(FIND "${target}" "${a}/" at)
        if(at EQUAL 0)
          set(ok TRUE)
        endif()
      endforeach()
      if(top STREQUAL "hifi" AND NOT target MATCHES "^hifi/[a-z_]+/")
        set(ok FALSE)  # hifi's headers live in its parts' folders
      endif()
      if(NOT ok)
        file(RELATIVE_PATH rel ${SOURCE_DIR} ${source})
        string(APPEND violations "\n  ${rel}: #include \"${target}\" (${folder}/ may include: ${allowed})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(checked EQUAL 0)
  message(FATAL_ERROR "check_layers: no sources found under ${SOURCE_DIR}")
endif()
if(violations)
  message(FATAL_ERROR "includes against the layer arrows:${violations}")
endif()
message(STATUS "check_layers: ${checked} files follow the arrows")
