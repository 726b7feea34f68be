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
# Sweeps and tuning on Dask (python/mpcue/sweep.py, tune.py; docs/scale-out.md, docs/tuning.md):
# pytest against a real `dask scheduler` and two `dask worker` processes on loopback, a tiny
# Optuna tuning, and the Slurm array recipe (skips, saying what is missing, without Slurm). The
# package is imported from <build>/python when staged there with these modules, else python/.
foreach(pytest_case IN ITEMS "PythonSweep.Dask:test_sweep_dask.py" "PythonTune.Tiny:test_tune.py"
                             "PythonSweep.SlurmRecipe:test_slurm_recipe.py")
  string(REPLACE ":" ";" pytest_case "${pytest_case}")
  list(GET pytest_case 0 pytest_name)
  list(GET pytest_case 1 pytest_file)
  add_test(NAME ${pytest_name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/${pytest_file})
  set_tests_properties(${pytest_name} PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIPPED \\[.*Slurm"
    ENVIRONMENT "MPCUE_EXE=$<TARGET_FILE:mpcue>;MPCUE_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()
