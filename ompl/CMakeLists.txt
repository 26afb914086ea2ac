# Everything that speaks OMPL: validity and motion checkers, the geometric and kinodynamic
# problems, the hybrid planner (routes from route/, or OMPL's RRTConnect for any-heading
# routes), the closed loop as OMPL planners, and the benchmark runner.
faultnav_add_module(ompl SOURCES
  src/ompl_validity.cpp
  src/ompl_problem.cpp
  src/hybrid_planner.cpp
  src/fuzzy_planner.cpp
  src/fuzzy_planner_parameters.cpp
  src/planner_benchmark.cpp)
target_link_libraries(faultnav_ompl PUBLIC faultnav::planner faultnav::route faultnav_dep::ompl PRIVATE fmt::fmt)
