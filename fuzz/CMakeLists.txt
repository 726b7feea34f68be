# libFuzzer targets, one per wire-format parser: fuzz/fuzz_<parser>.cpp -> fuzz_<parser>.
# Clang only. The parsers are compiled again here, with coverage instrumentation
# (-fsanitize=fuzzer-no-link) and ASan/UBSan, so that the rest of the build is unaffected.
# scripts/fuzz.sh builds and runs them for a bounded time.
set(MPCUE_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
add_library(mpcue_fuzz_parsers STATIC
  ${PROJECT_SOURCE_DIR}/src/telemetry/decode_status.cpp
  ${PROJECT_SOURCE_DIR}/src/telemetry/native_protocol.cpp
  ${PROJECT_SOURCE_DIR}/src/telemetry/telemetry_adapter.cpp
  ${PROJECT_SOURCE_DIR}/src/telemetry/torcs.cpp
  ${PROJECT_SOURCE_DIR}/src/telemetry/forza.cpp
  ${PROJECT_SOURCE_DIR}/src/telemetry/beamng.cpp
  ${PROJECT_SOURCE_DIR}/src/platform/limits.cpp)
target_include_directories(mpcue_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(mpcue_fuzz_parsers PUBLIC Eigen3::Eigen PRIVATE mpcue_warnings)
target_compile_options(mpcue_fuzz_parsers PRIVATE ${MPCUE_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)

file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS FUZZ_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mpcue_fuzz_parsers mpcue_warnings)
  target_compile_options(${name} PRIVATE ${MPCUE_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE ${MPCUE_FUZZ_FLAGS} -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  list(APPEND MPCUE_FUZZ_TARGETS ${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${MPCUE_FUZZ_TARGETS})
