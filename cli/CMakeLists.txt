find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)

# The commands as a library (internal, not installed): the faultnav executable and the Python
# module run the same code.
add_library(faultnav_app STATIC cli_common.cpp cmd_faults.cpp cmd_map.cpp cmd_run.cpp cmd_fis.cpp cmd_verify.cpp
                                cmd_fdi.cpp cmd_bench.cpp bench_records.cpp bench_statistics.cpp
                                bench_writers.cpp bench_sweep_plan.cpp bench_worker_pool.cpp cmd_export.cpp cmd_params.cpp
                                parameter_catalog.cpp plot.cpp)
set_target_properties(faultnav_app PROPERTIES POSITION_INDEPENDENT_CODE ON UNITY_BUILD ${FAULTNAV_UNITY_BUILD})
faultnav_apply_build_options(faultnav_app)
target_include_directories(faultnav_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(faultnav_app PUBLIC faultnav::faultnav fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11
                                   PRIVATE PkgConfig::CAIRO Threads::Threads)

add_executable(faultnav_cli main.cpp)
set_target_properties(faultnav_cli PROPERTIES OUTPUT_NAME faultnav)
faultnav_apply_build_options(faultnav_cli)
target_link_libraries(faultnav_cli PRIVATE faultnav_app)
set_target_properties(faultnav_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS faultnav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
