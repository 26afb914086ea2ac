# The paper's fault-tolerant controller and the closed loop; no OMPL.
faultnav_add_module(planner SOURCES
  src/fault_tolerant_controller.cpp
  src/controller_parameters.cpp
  src/route_tracker.cpp
  src/safety_guard.cpp
  src/run_parameters.cpp
  src/safety_parameters.cpp
  src/fault_monitor.cpp
  src/progress_monitor.cpp
  src/mission_runner.cpp
  src/closed_loop.cpp)
target_link_libraries(faultnav_planner PUBLIC faultnav::scene faultnav::fuzzy PRIVATE fmt::fmt)
install(DIRECTORY rules DESTINATION ${CMAKE_INSTALL_DATADIR}/faultnav/planner)
