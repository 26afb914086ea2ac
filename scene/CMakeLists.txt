# World files (scene YAML, meshes through assimp, ROS map_server grids, Gazebo SDF worlds) read into obstacles,
# missions and a collision world. The file-format libraries stay private.
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(sdformat12 REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

faultnav_add_module(scene SOURCES
  src/mesh_loader.cpp
  src/occupancy_grid.cpp
  src/scenario.cpp
  src/scenario_overrides.cpp
  src/sdf_world.cpp
  src/sdf/frame_scope.cpp
  src/sdf/model_library.cpp
  src/sdf/model_tree.cpp
  src/sdf/primitive_meshes.cpp
  src/sdf/resource_finder.cpp
  src/sdf/sdformat_check.cpp
  src/sdf/world_builder.cpp
  src/sdf/xml_source.cpp)
target_link_libraries(faultnav_scene
  PUBLIC faultnav::collision
  PRIVATE assimp::assimp PkgConfig::CAIRO sdformat12::sdformat12 PkgConfig::TINYXML2 yaml-cpp fmt::fmt)
