find_package(benchmark REQUIRED)

function(faultnav_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  faultnav_apply_build_options(${name})
  target_compile_definitions(${name} PRIVATE FAULTNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()

faultnav_add_benchmark(bench_collision SOURCES bench_collision.cpp LIBS faultnav::scene)

# fuzzylite (GPL) is the reference here only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
faultnav_add_benchmark(bench_fuzzy SOURCES bench_fuzzy.cpp LIBS faultnav::fuzzy PkgConfig::FUZZYLITE)
faultnav_add_benchmark(bench_control_step SOURCES bench_control_step.cpp LIBS faultnav::ompl)
faultnav_add_benchmark(shortest_path SOURCES shortest_path.cpp LIBS faultnav::ompl)
# libsdformat is the reference: its Root::Load of the same world, in the same run.
find_package(sdformat12 REQUIRED)
faultnav_add_benchmark(bench_sdf SOURCES bench_sdf.cpp LIBS faultnav::scene sdformat12::sdformat12)
