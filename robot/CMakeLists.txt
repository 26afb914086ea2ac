faultnav_add_module(robot SOURCES
  src/robot_parameters.cpp
  src/mecanum_kinematics.cpp
  src/mecanum_dynamics.cpp
  src/fault_set.cpp
  src/allocation.cpp
  src/drive_kinematics.cpp
  src/fault_detection.cpp
  src/robot_scale.cpp)
target_link_libraries(faultnav_robot PUBLIC faultnav::core Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt)
# Eigen's eigen-solver and orthogonal decomposition take most of this target's compile time: in
# their own translation units they compile beside the rest.
set_source_files_properties(src/mecanum_dynamics.cpp src/allocation.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
