# The Python package mpcue (docs/python.md): its pure-Python modules (python/mpcue/, every file
# of it, whoever wrote it: picked up by glob) and, with MPCUE_BUILD_PYTHON, the extension
# mpcue._mpcue (python/bindings/*.cpp). Staged into <build>/python/mpcue/ so that
# PYTHONPATH=<build>/python imports it; installed into MPCUE_PYTHON_INSTALL_DIR.
# Debian's Python searches <prefix>/lib/python3/dist-packages for prefix /usr: lib/, not
# CMAKE_INSTALL_LIBDIR (lib/x86_64-linux-gnu there), which Python does not search.
set(MPCUE_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
    CACHE PATH "Where `cmake --install` puts the Python package mpcue (relative: to the prefix)")
if(IS_ABSOLUTE "${MPCUE_PYTHON_INSTALL_DIR}")
  set(MPCUE_PYTHON_INSTALL_PATH "${MPCUE_PYTHON_INSTALL_DIR}")
else()
  set(MPCUE_PYTHON_INSTALL_PATH "${CMAKE_INSTALL_PREFIX}/${MPCUE_PYTHON_INSTALL_DIR}")
endif()
# The installed CLI finds the installed package (the report) there.
target_compile_definitions(mpcue_app PRIVATE
                           MPCUE_INSTALLED_PYTHON_DIR="${MPCUE_PYTHON_INSTALL_PATH}")

set(MPCUE_PYTHON_STAGE_DIR ${CMAKE_BINARY_DIR}/python/mpcue)
file(GLOB_RECURSE MPCUE_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/mpcue
     ${CMAKE_CURRENT_SOURCE_DIR}/mpcue/*)
list(FILTER MPCUE_PYTHON_FILES EXCLUDE REGEX "(^|/)__pycache__/|\\.py[co]$")
set(staged "")
foreach(file IN LISTS MPCUE_PYTHON_FILES)
  add_custom_command(
    OUTPUT ${MPCUE_PYTHON_STAGE_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/mpcue/${file}
            ${MPCUE_PYTHON_STAGE_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpcue/${file}
    COMMENT "" VERBATIM)
  list(APPEND staged ${MPCUE_PYTHON_STAGE_DIR}/${file})
endforeach()
add_custom_target(mpcue_python_files ALL DEPENDS ${staged})
# `mpcue run` draws its figures with the staged package (<dir of mpcue>/python).
add_dependencies(mpcue mpcue_python_files)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/mpcue DESTINATION ${MPCUE_PYTHON_INSTALL_DIR}
        COMPONENT python PATTERN "__pycache__" EXCLUDE PATTERN "*.py[co]" EXCLUDE)

if(MPCUE_WITH_PYTHON)
  if(NOT Python3_Development_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "MPCUE_BUILD_PYTHON needs python3-dev and pybind11-dev "
                        "(scripts/install-deps.sh), or -DMPCUE_BUILD_PYTHON=OFF")
  endif()
  file(GLOB MPCUE_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
  # NO_EXTRAS: no link-time optimisation of the extension alone (the stages are not LTO objects).
  pybind11_add_module(mpcue_python MODULE NO_EXTRAS ${MPCUE_BINDING_SOURCES})
  target_link_libraries(mpcue_python PRIVATE mpcue_report mpcue_run mpcue_config mpcue_warnings)
  set_target_properties(mpcue_python PROPERTIES OUTPUT_NAME _mpcue
                        LIBRARY_OUTPUT_DIRECTORY ${MPCUE_PYTHON_STAGE_DIR})
  add_dependencies(mpcue_python mpcue_python_files)
  install(TARGETS mpcue_python LIBRARY DESTINATION ${MPCUE_PYTHON_INSTALL_DIR}/mpcue
          COMPONENT python)
endif()
