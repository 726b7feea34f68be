# Google Benchmark programs, apart from the tests: bench/*.cpp -> bench_<name>.
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE mpcue::mpcue mpcue_warnings benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE MPCUE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
endforeach()
