# One GoogleTest program per stage of the chain: tests/<stage>/*.cpp -> test_<stage>.
find_package(GTest REQUIRED)
include(GoogleTest)

# The QP oracle (tests/solver/oracle_qp.py) needs numpy and scipy, which Debian's /usr/bin/python3
# has; the first python3 on PATH may be another interpreter without them (pyenv), so Debian's is
# the default when it exists. -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED CACHE{Python3_EXECUTABLE} AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 for the oracle tests (numpy, scipy)")
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "No Python 3 interpreter found: the oracle tests need one")
  set(Python3_EXECUTABLE python3)
endif()

# Shared test support (allocation counter), linked into every test program.
add_library(mpcue_test_support STATIC support/allocation_counter.cpp)
target_include_directories(mpcue_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpcue_test_support PRIVATE mpcue_warnings)

foreach(stage IN LISTS MPCUE_STAGES)
  file(GLOB STAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(STAGE_TESTS)
    add_executable(test_${stage} ${STAGE_TESTS})
    target_link_libraries(test_${stage} PRIVATE mpcue_${stage} mpcue_test_support mpcue_warnings GTest::gtest GTest::gtest_main
                                                tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
    target_include_directories(test_${stage} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # The allocation-counting tests replace global operator new/delete with malloc/free; GCC 12
    # flags the inlined pair as mismatched in optimised builds, which is a false positive here.
    target_compile_options(test_${stage} PRIVATE -Wno-mismatched-new-delete)
    # GCC 12 with -fsanitize=address at -O2 reports libstdc++'s own std::regex automaton
    # (std::function moved in _State) as maybe-uninitialized: a known false positive, in
    # the tests' use of std::regex only (the library does not use it).
    if(MPCUE_SANITIZE)
      target_compile_options(test_${stage} PRIVATE -Wno-maybe-uninitialized)
    endif()
    target_compile_definitions(test_${stage} PRIVATE
      MPCUE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      MPCUE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      MPCUE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
      MPCUE_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools"
      MPCUE_CLI_PATH="${CMAKE_BINARY_DIR}/mpcue"
      MPCUE_PYTHON="${Python3_EXECUTABLE}")
    if(stage STREQUAL "app")
      # The live TORCS test (tests/app/test_live_torcs.cpp) keeps real time for a whole lap: it
      # runs alone (RUN_SERIAL), so that the other tests' load does not count as its jitter.
      gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60 TEST_FILTER "-LiveTorcs.*" PROPERTIES TIMEOUT 600)
      add_test(NAME LiveTorcs.ServesAWholeLapInsideTheLimits
               COMMAND test_app --gtest_filter=LiveTorcs.ServesAWholeLapInsideTheLimits)
      set_tests_properties(LiveTorcs.ServesAWholeLapInsideTheLimits PROPERTIES
        RUN_SERIAL TRUE TIMEOUT 900 LABELS live SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
    else()
      gtest_discover_tests(test_${stage} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

# The app tests run the CLI itself, and the example client against `mpcue serve`.
if(TARGET test_app)
  add_dependencies(test_app mpcue)
  # app/'s headers are private (src/app/*.hpp): "app/serve.hpp".
  target_include_directories(test_app PRIVATE ${CMAKE_SOURCE_DIR}/src)
  if(MPCUE_BUILD_EXAMPLES)
    add_dependencies(test_app udp_client)
    target_compile_definitions(test_app PRIVATE
      MPCUE_UDP_CLIENT_PATH="${CMAKE_BINARY_DIR}/examples/udp_client")
  endif()
endif()
# The live view's tests are cpp-httplib clients of it.
foreach(t IN ITEMS test_server test_app)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE PkgConfig::HTTPLIB)
  endif()
endforeach()
# The live view in a real browser (tests/browser/live_view.test.mjs): Debian's chromium driven by
# playwright-core (`npm ci` in tests/browser, which scripts/test.sh runs). It skips (exit 77),
# saying why, without node, chromium or playwright-core; its screenshot is build/browser/.
find_program(MPCUE_NODE node)
if(MPCUE_NODE)
  add_test(NAME LiveViewBrowser.PoseAndTracesMoveAndParkParks
           COMMAND ${MPCUE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/live_view.test.mjs
                   $<TARGET_FILE:mpcue> ${CMAKE_BINARY_DIR}/browser)
else()
  add_test(NAME LiveViewBrowser.PoseAndTracesMoveAndParkParks
           COMMAND sh -c "echo 'SKIPPED: no node (apt-get install nodejs)'; exit 77")
endif()
set_tests_properties(LiveViewBrowser.PoseAndTracesMoveAndParkParks PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS browser)
# tests/run/test_drive.cpp runs the CLI once too.
if(TARGET test_run)
  add_dependencies(test_run mpcue)
endif()
# The MPC model is checked against the evaluation chain's kinematics (independent code).
if(TARGET test_cueing)
  target_link_libraries(test_cueing PRIVATE mpcue_evaluation mpcue_logs)
endif()
# The report package's pytest tests (tests/python/test_report*.py, mpcue.report, matplotlib).
# PYTHONPATH: the build tree's staged package (<build>/python, with the compiled extension) when
# there is one, else the source python/ (mpcue is then a namespace package; the report needs no
# extension). MPCUE_CLI lets one test run the real CLI. Exit 77 (skipped) without pytest. Not in
# the sanitizer build: the Python code does not change with it (ReportCli.* runs there).
if(NOT MPCUE_SANITIZE)
  add_test(NAME PythonReport.Pytest
           COMMAND sh -c "if [ -d \"$1/python/mpcue\" ]; then p=\"$1/python\"; else p=\"$2/python\"; fi
                          \"$4\" -c 'import pytest' 2>/dev/null || { echo 'SKIPPED: no pytest (apt-get install python3-pytest)'; exit 77; }
                          PYTHONPATH=\"$p\" MPCUE_CLI=\"$3\" exec \"$4\" -m pytest -q -p no:cacheprovider \"$2\"/tests/python/test_report*.py"
                   sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} $<TARGET_FILE:mpcue> ${Python3_EXECUTABLE})
  set_tests_properties(PythonReport.Pytest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS python)
endif()
