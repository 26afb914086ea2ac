faultnav_add_module(robot SOURCES
  src/robot_parameters.cpp
  src/mecanum_kinematics.cpp
  src/mecanum_dynamics.cpp
  src/fault_set.cpp
  src/allocation.cpp
  src/drive_kinematics.cpp
  src/fault_detection.cpp
  src/text_input.cpp
  src/field_checks.cpp
  src/robot_scale.cpp
  src/data_dir.cpp)
target_link_libraries(faultnav_robot PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt)
# data_dir(): where the shipped data is, relative to the installed library and absolute.
file(RELATIVE_PATH faultnav_lib_to_data ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/faultnav)
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "FAULTNAV_LIB_TO_DATA=\"${faultnav_lib_to_data}\";FAULTNAV_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/faultnav\";FAULTNAV_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_link_libraries(faultnav_robot PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(faultnav_robot PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
