# Planar geometry and the FCL world: no file formats (scene/) and no OMPL (ompl/).
find_package(fcl 0.7 REQUIRED)
# Clipper 6.4 (Boost licence): exact integer polygon union for the height-band slices.
find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)

faultnav_add_module(collision SOURCES
  src/geometry.cpp
  src/planar_distance.cpp
  src/collision_world.cpp
  src/clearance_grid.cpp
  src/height_band.cpp
  src/mesh_topology.cpp
  src/cross_section.cpp
  src/capped_fill.cpp
  src/vertical_line.cpp
  src/local_clearance.cpp
  src/part_grid.cpp
  src/motion_check.cpp)
target_link_libraries(faultnav_collision PUBLIC faultnav::robot PRIVATE fcl PkgConfig::POLYCLIPPING fmt::fmt)
# Its Impl holds file-local types: GCC warns (-Wsubobject-linkage) once it is included into a unity file.
set_source_files_properties(src/collision_world.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
