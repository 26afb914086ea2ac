faultnav_add_module(robot SOURCES
  src/robot_parameters.cpp
  src/mecanum_kinematics.cpp
  src/mecanum_dynamics.cpp
  src/fault_set.cpp
  src/allocation.cpp
  src/drive_kinematics.cpp
  src/fault_detection.cpp
  src/text_input.cpp)
target_link_libraries(faultnav_robot PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt)
