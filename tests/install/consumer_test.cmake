# The installed library as a consumer sees it (docs/library.md): installs the build into a fresh
# prefix, configures the examples (examples/CMakeLists.txt) as a project of their own against it
# with find_package(mpcue 0.1 REQUIRED), builds and runs them, and checks that
#   - the files are where the package says (headers with the generated version.hpp, the stage
#     libraries, the CLI, the CMake package with its version file);
#   - the package was the installed one, and it refuses an incompatible version;
#   - the consumer was compiled with the library's -march (Eigen's alignment; version.hpp would
#     also stop the build otherwise) and its examples print what the in-tree ones print.
# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#       -DLAUNCHER=... -DNATIVE_ARCH=ON|OFF -DVERSION=... -P consumer_test.cmake
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  file(GLOB found "${PREFIX}/${path}")
  if(NOT found)
    message(FATAL_ERROR "not installed: ${PREFIX}/${path}")
  endif()
endfunction()

set(PREFIX ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# 1. Install.
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
foreach(path IN ITEMS include/mpcue/mpcue.hpp include/mpcue/version.hpp
                      include/mpcue/cueing/motion_cueing_chain.hpp lib*/libmpcue_cueing.a
                      lib*/libmpcue_server.a lib*/cmake/mpcue/mpcueConfig.cmake
                      lib*/cmake/mpcue/mpcueConfigVersion.cmake lib*/cmake/mpcue/mpcueTargets.cmake
                      bin/mpcue share/doc/mpcue/LICENSE)
  expect_file(${path})
endforeach()
file(GLOB_RECURSE private_headers ${PREFIX}/include/app/* ${PREFIX}/include/mpcue/app/*)
if(private_headers)
  message(FATAL_ERROR "the CLI's private headers were installed: ${private_headers}")
endif()
run(${PREFIX}/bin/mpcue --version)
if(NOT out STREQUAL "mpcue ${VERSION}\n")
  message(FATAL_ERROR "installed mpcue --version: '${out}', want 'mpcue ${VERSION}'")
endif()

# 2. The version file: 0.1 is this package, 0.2 and 1.0 are not (0.x: minor versions differ).
file(WRITE ${WORK_DIR}/version-check/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.25)
project(version_check LANGUAGES NONE)
foreach(v IN ITEMS 0.2 1.0)
  find_package(mpcue ${v} QUIET)
  if(mpcue_FOUND)
    message(FATAL_ERROR "find_package(mpcue ${v}) accepted version ${mpcue_VERSION}")
  endif()
endforeach()
]=])
run(${CMAKE_COMMAND} -S ${WORK_DIR}/version-check -B ${WORK_DIR}/version-check/build
    -DCMAKE_PREFIX_PATH=${PREFIX})

# 3. The examples as a consumer project, built against the prefix only.
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher}
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
file(STRINGS ${WORK_DIR}/build/CMakeCache.txt mpcue_dir REGEX "^mpcue_DIR:")
file(REAL_PATH ${PREFIX} real_prefix)
string(FIND "${mpcue_dir}" "${real_prefix}/" at)
if(at EQUAL -1)
  string(FIND "${mpcue_dir}" "${PREFIX}/" at)
endif()
if(at EQUAL -1)
  message(FATAL_ERROR "the consumer found another mpcue: ${mpcue_dir}")
endif()
# One job: ctest runs other tests beside this one, some of them timing a real-time loop.
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --parallel 1)

# Eigen's alignment: the consumer's compile has the library's -march (the exported targets
# carry it).
file(READ ${WORK_DIR}/build/compile_commands.json commands)
string(FIND "${commands}" "-march=x86-64-v3" march)
if(NATIVE_ARCH AND march EQUAL -1)
  message(FATAL_ERROR "the library is x86-64-v3 but the consumer was not compiled for it")
elseif(NOT NATIVE_ARCH AND NOT march EQUAL -1)
  message(FATAL_ERROR "the library is portable but the consumer got -march=x86-64-v3")
endif()

# 4. Run them: the same output as the examples built in the project (the tick-time line aside),
# and what that output must say.
foreach(example IN ITEMS 01_simulator_loop 02_hexapod_kinematics)
  run(${WORK_DIR}/build/${example})
  string(REGEX REPLACE "tick time:[^\n]*" "" installed "${out}")
  run(${BUILD_DIR}/examples/${example})
  string(REGEX REPLACE "tick time:[^\n]*" "" in_tree "${out}")
  if(NOT installed STREQUAL in_tree)
    message(FATAL_ERROR "${example} against the installed mpcue printed\n${installed}\n"
                        "but the one built in the project\n${in_tree}")
  endif()
  set(out_${example} "${installed}")
endforeach()
if(NOT out_01_simulator_loop MATCHES "^mpcue ${VERSION}, mpc on generic-mid"
   OR NOT out_01_simulator_loop MATCHES "ticks: 1000, commands inside the limits: 1000\n"
   OR NOT out_01_simulator_loop MATCHES "limit hits: 0\n")
  message(FATAL_ERROR "01_simulator_loop:\n${out_01_simulator_loop}")
endif()
if(out_02_hexapod_kinematics MATCHES "NOT converged"
   OR NOT out_02_hexapod_kinematics MATCHES "worst round-trip pose error: [0-9.]+e-(1[0-9]|0?9)\n")
  message(FATAL_ERROR "02_hexapod_kinematics:\n${out_02_hexapod_kinematics}")
endif()
run(${WORK_DIR}/build/03_udp_client --seconds 0)
if(NOT out MATCHES "input to 127.0.0.1:5601, output expected on 127.0.0.1:5602")
  message(FATAL_ERROR "03_udp_client:\n${out}")
endif()
message(STATUS "the installed mpcue ${VERSION} builds and runs the examples (${PREFIX})")
