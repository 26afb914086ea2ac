find_package(benchmark REQUIRED)

function(faultnav_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  faultnav_apply_build_options(${name})
  target_compile_definitions(${name} PRIVATE FAULTNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()

faultnav_add_benchmark(bench_collision SOURCES bench_collision.cpp LIBS faultnav::collision)
