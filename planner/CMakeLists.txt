faultnav_add_module(planner SOURCES
  src/membership.cpp
  src/sugeno.cpp
  src/fis_io.cpp
  src/fault_tolerant_controller.cpp
  src/closed_loop.cpp
  src/ompl_problem.cpp
  src/fuzzy_planner.cpp
  src/planner_benchmark.cpp
  src/hybrid_planner.cpp)
target_link_libraries(faultnav_planner PUBLIC faultnav::collision PRIVATE fmt::fmt)
install(DIRECTORY rules DESTINATION ${CMAKE_INSTALL_DATADIR}/faultnav/planner)
