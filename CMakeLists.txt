cmake_minimum_required(VERSION 3.25)
project(mpcue VERSION 0.1.0 LANGUAGES CXX)

# mpcue: real-time MPC motion cueing with side-slip dynamics (Bruschetta et al., DSC 2018).
# Layout: one folder per stage of the chain under src/, include/mpcue/ and tests/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MPCUE_BUILD_TESTS "Build the unit tests" ON)
option(MPCUE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MPCUE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MPCUE_BUILD_EXAMPLES "Build the examples (examples/)" ON)
# libFuzzer needs clang; scripts/fuzz.sh makes a clang build of them (build-fuzz).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(MPCUE_FUZZERS_DEFAULT ON)
else()
  set(MPCUE_FUZZERS_DEFAULT OFF)
endif()
option(MPCUE_BUILD_FUZZERS "Build the libFuzzer targets (fuzz/, clang only)" ${MPCUE_FUZZERS_DEFAULT})

# The Python package (python/, docs/python.md): the extension mpcue._mpcue needs Debian's
# python3-dev and pybind11-dev, and a shared object cannot hold non-PIC static libraries, so
# with it every stage is built position independent (-fno-semantic-interposition keeps GCC
# inlining across the stages' global functions as without PIC; executables get -fPIE, GCC's
# default on Debian, where the option changes nothing). Not in the sanitizer build: an ASan
# extension would need libasan preloaded into a non-ASan python.
if(NOT DEFINED CACHE{Python3_EXECUTABLE} AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 (Debian's: numpy, pytest)")
endif()
find_package(Python3 COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG QUIET)
if(Python3_Development_FOUND AND pybind11_FOUND AND NOT MPCUE_SANITIZE)
  set(MPCUE_PYTHON_DEFAULT ON)
else()
  set(MPCUE_PYTHON_DEFAULT OFF)
endif()
# AUTO (the default) decides at every configure, not once: a build directory configured before
# scripts/install-deps.sh installed pybind11 gets the extension when configured again.
set(MPCUE_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python extension mpcue._mpcue (pybind11): AUTO (when python3-dev and pybind11-dev are found), ON or OFF")
set_property(CACHE MPCUE_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(MPCUE_BUILD_PYTHON STREQUAL "AUTO")
  set(MPCUE_WITH_PYTHON ${MPCUE_PYTHON_DEFAULT})
elseif(MPCUE_BUILD_PYTHON)
  set(MPCUE_WITH_PYTHON ON)
else()
  set(MPCUE_WITH_PYTHON OFF)
endif()
if(MPCUE_WITH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
# The live view's HTTP server (serve --http, docs/live-view.md): Debian's cpp-httplib, whose
# pkg-config flags (its OpenSSL, zlib and Brotli switches) must match the library it was built as.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(mpcue_warnings INTERFACE)
target_compile_options(mpcue_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

if(MPCUE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# x86-64-v3 (AVX2, FMA) for the whole build when the build machine runs it (the default: mpcue
# is built where it runs, and the solver's small fixed-size products gain 15-20 % in time);
# -DMPCUE_NATIVE_ARCH=OFF gives a portable baseline x86-64 build. Whole build, not one stage:
# Eigen objects cross stages, and Eigen's heap alignment must be the same in all of them
# (measured with AVX in the solver only: "double free or corruption"). GCC 12 reports false
# -Warray-bounds on Eigen's AVX packet loads of small fixed-capacity vectors.
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
check_cxx_source_runs([=[
int main() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 0 : 1;
}]=] MPCUE_HOST_RUNS_X86_64_V3)
unset(CMAKE_REQUIRED_FLAGS)
# Installing (docs/library.md, "-march"): a build configured with an explicit
# -DCMAKE_INSTALL_PREFIX is one made to be installed or packaged elsewhere, and is portable
# unless MPCUE_NATIVE_ARCH=ON asks otherwise; a build in place (no prefix: scripts/test.sh,
# scripts/demo.sh, the benchmarks) keeps x86-64-v3 where the machine runs it. The installed
# targets carry the choice to their consumers (INTERFACE -march, below).
if(MPCUE_HOST_RUNS_X86_64_V3 AND CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(MPCUE_NATIVE_ARCH_DEFAULT ON)
else()
  set(MPCUE_NATIVE_ARCH_DEFAULT OFF)
endif()
option(MPCUE_NATIVE_ARCH
       "Compile for x86-64-v3 (AVX2, FMA); default: if the build machine runs it and no CMAKE_INSTALL_PREFIX is given"
       ${MPCUE_NATIVE_ARCH_DEFAULT})
if(MPCUE_NATIVE_ARCH)
  add_compile_options(-march=x86-64-v3 -Wno-array-bounds)
endif()

# The library: one static library per stage of the chain (src/<stage>/*.cpp), linked in the
# direction data flows: a stage includes only the stages before it in MPCUE_STAGES. mpcue::mpcue
# is all of them.
#   signals, perception, vehicle, platform, solver, cueing, evaluation: the chain and its check;
#   telemetry (real time: no JSON), logs (files), config (toml), run (the offline run), report
#   (writers: JSON, the data of the figures python/mpcue/report draws), server (the real-time
#   core), app (the CLI: main, the command definitions, serve; CLI11; its headers are private,
#   src/app/*.hpp).
set(MPCUE_STAGE_DEPS_signals "")
set(MPCUE_STAGE_DEPS_perception "mpcue_signals")
set(MPCUE_STAGE_DEPS_vehicle "mpcue_signals")
set(MPCUE_STAGE_DEPS_platform "")
set(MPCUE_STAGE_DEPS_solver "")
set(MPCUE_STAGE_DEPS_cueing "mpcue_signals;mpcue_perception;mpcue_vehicle;mpcue_platform;mpcue_solver")
set(MPCUE_STAGE_DEPS_evaluation "mpcue_signals;mpcue_perception;mpcue_vehicle;mpcue_platform;mpcue_solver;mpcue_cueing")
set(MPCUE_STAGE_DEPS_telemetry "mpcue_vehicle;mpcue_platform")
set(MPCUE_STAGE_DEPS_logs "mpcue_vehicle;mpcue_telemetry")
set(MPCUE_STAGE_DEPS_config "mpcue_platform;mpcue_cueing")
set(MPCUE_STAGE_DEPS_run "mpcue_signals;mpcue_perception;mpcue_vehicle;mpcue_platform;mpcue_solver;mpcue_cueing;mpcue_evaluation;mpcue_logs;mpcue_config")
set(MPCUE_STAGE_DEPS_report "mpcue_evaluation;mpcue_logs;mpcue_config;mpcue_run")
set(MPCUE_STAGE_DEPS_server "mpcue_telemetry;mpcue_config;mpcue_run")
set(MPCUE_STAGE_DEPS_app "mpcue_telemetry;mpcue_logs;mpcue_config;mpcue_run;mpcue_report;mpcue_server")
set(MPCUE_STAGES signals perception vehicle platform solver cueing evaluation telemetry logs config run report server app)
# Include directories of every stage in the build tree: the sources' and the generated version
# header's (installed: <prefix>/include, the install block's INCLUDES DESTINATION).
set(MPCUE_INCLUDE_DIRS $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                       $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
foreach(stage IN LISTS MPCUE_STAGES)
  file(GLOB STAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp)
  list(FILTER STAGE_SOURCES EXCLUDE REGEX ".*/src/app/main\\.cpp$")
  if(STAGE_SOURCES)
    add_library(mpcue_${stage} STATIC ${STAGE_SOURCES})
    target_include_directories(mpcue_${stage} PUBLIC ${MPCUE_INCLUDE_DIRS})
    target_link_libraries(mpcue_${stage} PUBLIC Eigen3::Eigen ${MPCUE_STAGE_DEPS_${stage}}
                                         PRIVATE $<BUILD_INTERFACE:mpcue_warnings>)
  else()
    add_library(mpcue_${stage} INTERFACE)
    target_include_directories(mpcue_${stage} INTERFACE ${MPCUE_INCLUDE_DIRS})
    target_link_libraries(mpcue_${stage} INTERFACE Eigen3::Eigen ${MPCUE_STAGE_DEPS_${stage}})
  endif()
endforeach()
# Stage-private dependencies (only where the stage has sources).
foreach(pair IN ITEMS "logs|fmt::fmt"
                      "config|tomlplusplus::tomlplusplus;fmt::fmt"
                      "run|fmt::fmt"
                      "report|nlohmann_json::nlohmann_json;fmt::fmt"
                      "server|fmt::fmt;PkgConfig::HTTPLIB"
                      "app|fmt::fmt;CLI11::CLI11")
  string(REPLACE "|" ";" parts "${pair}")
  list(POP_FRONT parts stage)
  get_target_property(stage_type mpcue_${stage} TYPE)
  if(stage_type STREQUAL "STATIC_LIBRARY")
    target_link_libraries(mpcue_${stage} PRIVATE ${parts})
  endif()
endforeach()
# The live view's page, embedded at build time (cmake/embed_live_view.cmake).
set(MPCUE_LIVE_VIEW_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/server/live_view/index.html
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/server/live_view/live_view.js
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/server/live_view/live_view.css)
set(MPCUE_LIVE_VIEW_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/live_view_assets.hpp)
add_custom_command(
  OUTPUT ${MPCUE_LIVE_VIEW_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/src/server/live_view
          -DOUTPUT=${MPCUE_LIVE_VIEW_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_live_view.cmake
  DEPENDS ${MPCUE_LIVE_VIEW_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_live_view.cmake
  COMMENT "Embedding the live view's page")
target_sources(mpcue_server PRIVATE ${MPCUE_LIVE_VIEW_HEADER})
target_include_directories(mpcue_server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# mpcue::mpcue: every stage of the library (the CLI's app stage is not part of it: its headers
# are private). mpcue::<stage> is one stage, as an installed consumer names it too.
set(MPCUE_LIBRARY_STAGES ${MPCUE_STAGES})
list(REMOVE_ITEM MPCUE_LIBRARY_STAGES app)
add_library(mpcue_all INTERFACE)
foreach(stage IN LISTS MPCUE_LIBRARY_STAGES)
  target_link_libraries(mpcue_all INTERFACE mpcue_${stage})
  add_library(mpcue::${stage} ALIAS mpcue_${stage})
endforeach()
add_library(mpcue::mpcue ALIAS mpcue_all)

add_executable(mpcue src/app/main.cpp)
target_link_libraries(mpcue PRIVATE mpcue_app mpcue_warnings CLI11::CLI11 fmt::fmt)
set_target_properties(mpcue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ---- Installing: headers, the stage libraries, the CLI and the CMake package (docs/library.md).
# One export set, mpcueTargets: mpcue::<stage> for each library stage and mpcue::mpcue for all
# of them, in <libdir>/cmake/mpcue/ with mpcueConfig.cmake (cmake/mpcueConfig.cmake.in) and a
# version file. The stages are static: their private dependencies are the consumer's link
# dependencies too, so the package config finds them again (find_dependency).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# The packages the installed stages need, each as find_dependency's arguments (one line each).
set(MPCUE_PACKAGE_DEPENDENCIES
    "Eigen3 3.4 NO_MODULE"
    "fmt"
    "tomlplusplus"
    "nlohmann_json 3.10")
# pkg-config modules, each as "PREFIX module": the config remakes PkgConfig::PREFIX.
set(MPCUE_PACKAGE_PKGCONFIG_DEPENDENCIES "HTTPLIB cpp-httplib")
# The version, written once (project() above): the CLI's --version and the installed header.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/mpcue/version.hpp @ONLY)
# Eigen's heap alignment follows -march: a consumer compiled without the library's x86-64-v3
# would free its Eigen objects with another alignment. The installed targets carry it.
if(MPCUE_NATIVE_ARCH)
  foreach(stage IN LISTS MPCUE_LIBRARY_STAGES)
    target_compile_options(mpcue_${stage} INTERFACE $<INSTALL_INTERFACE:-march=x86-64-v3>)
  endforeach()
endif()
foreach(stage IN LISTS MPCUE_LIBRARY_STAGES)
  set_target_properties(mpcue_${stage} PROPERTIES EXPORT_NAME ${stage})
endforeach()
set_target_properties(mpcue_all PROPERTIES EXPORT_NAME mpcue)
list(TRANSFORM MPCUE_LIBRARY_STAGES PREPEND mpcue_ OUTPUT_VARIABLE MPCUE_LIBRARY_TARGETS)
install(TARGETS ${MPCUE_LIBRARY_TARGETS} mpcue_all EXPORT mpcueTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS mpcue RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/mpcue ${CMAKE_CURRENT_BINARY_DIR}/include/mpcue
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
set(MPCUE_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mpcue)
install(EXPORT mpcueTargets NAMESPACE mpcue:: DESTINATION ${MPCUE_CMAKE_INSTALL_DIR})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mpcueConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/mpcueConfig.cmake
                              INSTALL_DESTINATION ${MPCUE_CMAKE_INSTALL_DIR})
# 0.x: a minor version may break the API (semantic versioning), so 0.1.x matches 0.1 only.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mpcueConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mpcueConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mpcueConfigVersion.cmake
        DESTINATION ${MPCUE_CMAKE_INSTALL_DIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
# ---- end of installing
# The Python package, staged into <build>/python/mpcue/ and installed (python/CMakeLists.txt).
add_subdirectory(python)

if(MPCUE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPCUE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(MPCUE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MPCUE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MPCUE_BUILD_FUZZERS needs clang (libFuzzer); see scripts/fuzz.sh")
  endif()
  add_subdirectory(fuzz)
endif()
