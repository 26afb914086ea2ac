# World files (scene YAML, meshes through assimp, ROS map_server grids, Gazebo SDF worlds) read into obstacles,
# missions and a collision world. The file-format libraries stay private.
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(sdformat12 REQUIRED)

faultnav_add_module(scene SOURCES
  src/mesh_loader.cpp
  src/occupancy_grid.cpp
  src/scenario.cpp
  src/sdf_world.cpp)
target_link_libraries(faultnav_scene
  PUBLIC faultnav::collision
  PRIVATE assimp::assimp PkgConfig::CAIRO sdformat12::sdformat12 yaml-cpp fmt::fmt)
