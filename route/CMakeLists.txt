# The route planner: routes a faulty robot can drive (turn about its pivot, drive straight),
# from a guide route on the clearance grid, a pivot tree and a shuffle search. No OMPL.
faultnav_add_module(route SOURCES
  src/route_parameters.cpp
  src/pivot_motion.cpp
  src/back_off.cpp
  src/guide_route.cpp
  src/passages.cpp
  src/pivot_tree.cpp
  src/route_smoothing.cpp
  src/pivot_lattice.cpp
  src/route_planner.cpp)
target_link_libraries(faultnav_route PUBLIC faultnav::collision PRIVATE fmt::fmt)
