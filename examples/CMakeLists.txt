# The examples (examples/README.md), numbered by use. This file builds them in the project's own
# build (MPCUE_BUILD_EXAMPLES) and, as a project of its own, against an installed mpcue:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
# (tests/install/ does that against a fresh install: docs/library.md).
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(mpcue_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(mpcue 0.1 REQUIRED)
  add_library(mpcue_warnings INTERFACE)
  target_compile_options(mpcue_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
  set(MPCUE_EXAMPLES_OUTPUT_DIR ${CMAKE_BINARY_DIR})
else()
  set(MPCUE_EXAMPLES_OUTPUT_DIR ${CMAKE_BINARY_DIR}/examples)
endif()

# Each example and the part of the library it needs (mpcue::mpcue would do for all of them).
foreach(pair IN ITEMS "01_simulator_loop|mpcue::mpcue"
                      "02_hexapod_kinematics|mpcue::platform"
                      "03_udp_client|mpcue::telemetry")
  string(REPLACE "|" ";" parts "${pair}")
  list(POP_FRONT parts example)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE ${parts} mpcue_warnings)
  set_target_properties(${example} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MPCUE_EXAMPLES_OUTPUT_DIR})
endforeach()
