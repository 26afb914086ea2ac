# Planar geometry and the FCL world: no file formats (scene/) and no OMPL (ompl/).
find_package(fcl 0.7 REQUIRED)

faultnav_add_module(collision SOURCES
  src/geometry.cpp
  src/planar_distance.cpp
  src/collision_world.cpp
  src/clearance_grid.cpp)
target_link_libraries(faultnav_collision PUBLIC faultnav::robot PRIVATE fcl fmt::fmt)
