find_package(fcl 0.7 REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

faultnav_add_module(collision SOURCES
  src/geometry.cpp
  src/mesh_loader.cpp
  src/planar_distance.cpp
  src/collision_world.cpp
  src/clearance_grid.cpp
  src/occupancy_grid.cpp
  src/scenario.cpp
  src/ompl_validity.cpp)
target_link_libraries(faultnav_collision
  PUBLIC faultnav::robot faultnav_ompl::ompl
  PRIVATE fcl assimp::assimp PkgConfig::CAIRO yaml-cpp fmt::fmt)
