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
      # Numerical checks that take minutes and find nothing memory-related skip here (the
      # Release pass runs them).
      target_compile_definitions(test_${stage} PRIVATE MPCUE_SANITIZED=1)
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
    add_dependencies(test_app 01_simulator_loop 02_hexapod_kinematics 03_udp_client)
    target_compile_definitions(test_app PRIVATE
      MPCUE_EXAMPLES_BIN_DIR="${CMAKE_BINARY_DIR}/examples"
      MPCUE_UDP_CLIENT_PATH="${CMAKE_BINARY_DIR}/examples/03_udp_client")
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
# The installed library (tests/install/consumer_test.cmake): install into a fresh prefix, build
# the examples against it with find_package(mpcue), run them. It needs the whole build (ctest
# after `cmake --build`). Skipped under the sanitizers: their flags are this build's own
# (add_compile_options), not part of the installed package, so a consumer cannot link them; the
# Release pass of scripts/test.sh runs it.
if(MPCUE_SANITIZE OR NOT MPCUE_BUILD_EXAMPLES)
  add_test(NAME Install.ConsumerBuildsAndRunsTheExamples
           COMMAND sh -c "echo 'SKIPPED: the install test runs without MPCUE_SANITIZE and with MPCUE_BUILD_EXAMPLES (the Release pass)'; exit 77")
else()
  find_program(MPCUE_CCACHE ccache)
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    set(MPCUE_CONSUMER_LAUNCHER ${CMAKE_CXX_COMPILER_LAUNCHER})
  elseif(MPCUE_CCACHE)
    set(MPCUE_CONSUMER_LAUNCHER ${MPCUE_CCACHE})
  else()
    set(MPCUE_CONSUMER_LAUNCHER "")
  endif()
  add_test(NAME Install.ConsumerBuildsAndRunsTheExamples
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test "-DGENERATOR=${CMAKE_GENERATOR}"
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DLAUNCHER=${MPCUE_CONSUMER_LAUNCHER}"
                   -DNATIVE_ARCH=${MPCUE_NATIVE_ARCH} -DVERSION=${PROJECT_VERSION}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
endif()
set_tests_properties(Install.ConsumerBuildsAndRunsTheExamples PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS install)
# The Python package's tests (tests/python/test_*.py, pytest from Debian's python3-pytest): one
# ctest per file, Python.<file>, on the package staged into <build>/python (python/CMakeLists.txt)
# with the CLI they compare against. Without pytest they skip, saying so. Files are picked up by
# glob (re-run cmake after adding one). Not in the sanitizer build: it has no extension, and the
# C++ these tests drive runs under the sanitizers in its own tests (ReportCli.*, Cli.*).
if(MPCUE_SANITIZE)
  set(MPCUE_PYTHON_TESTS "")
else()
  file(GLOB MPCUE_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE MPCUE_NO_PYTEST
                OUTPUT_QUIET ERROR_QUIET)
foreach(file IN LISTS MPCUE_PYTHON_TESTS)
  get_filename_component(name ${file} NAME_WE)
  if(MPCUE_NO_PYTEST)
    add_test(NAME Python.${name}
             COMMAND sh -c "echo 'SKIPPED: no pytest (apt-get install python3-pytest)'; exit 77")
  else()
    # -p no:cacheprovider: no .pytest_cache written into the source tree.
    # -rs: a skipped case says why in the ctest log.
    add_test(NAME Python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  # Without the extension the binding tests skip at import (pytest then exits 5, "no tests
  # ran"): shown as skipped, saying why. With it, a failed import fails them.
  if(name MATCHES "^test_binding" AND NOT MPCUE_WITH_PYTHON)
    set_tests_properties(Python.${name} PROPERTIES
                         SKIP_REGULAR_EXPRESSION "mpcue._mpcue not built")
  endif()
  set_tests_properties(Python.${name} PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPCUE_CLI=$<TARGET_FILE:mpcue>;MPCUE_EXE=$<TARGET_FILE:mpcue>;MPCUE_BUILD_DIR=${CMAKE_BINARY_DIR};MPCUE_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
# The Slurm recipe's test runs it by hand everywhere, and on Slurm where one answers: without
# Slurm it shows as skipped, saying what is missing.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_slurm_recipe.py AND MPCUE_PYTHON_TESTS)
  set_tests_properties(Python.test_slurm_recipe PROPERTIES
                       SKIP_REGULAR_EXPRESSION "SKIPPED \\[.*Slurm")
endif()
# The installed package: `cmake --install --component python` into a fresh prefix, imported and
# run from there (not from the build tree).
if(NOT MPCUE_NO_PYTEST AND MPCUE_WITH_PYTHON AND NOT MPCUE_SANITIZE)
  set(prefix ${CMAKE_CURRENT_BINARY_DIR}/python-install)
  add_test(NAME Python.installed_package
           COMMAND sh -c "rm -rf '${prefix}' && '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --component python --prefix '${prefix}' >/dev/null && cd / && PYTHONPATH='${prefix}/${MPCUE_PYTHON_INSTALL_DIR}' '${Python3_EXECUTABLE}' -c \"import mpcue, sys; assert mpcue.__file__.startswith('${prefix}/'), mpcue.__file__; r = mpcue.run(algorithm='washout', scenario='braking'); assert r.metrics['limit_violations'] == 0 and len(r['t']) == r.metrics['samples']; print(mpcue.__file__)\"")
  set_tests_properties(Python.installed_package PROPERTIES TIMEOUT 120 LABELS python
                       ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endif()
