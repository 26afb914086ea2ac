# A consumer that needs no OMPL: robot, collision and scene only. It must configure without
# OMPL's package being looked up, and link without FCL, assimp or cairo on its link line.
cmake_minimum_required(VERSION 3.22)
project(faultnav_consumer_core LANGUAGES CXX)
find_package(faultnav REQUIRED COMPONENTS scene)
if(TARGET faultnav_dep::ompl)
  message(FATAL_ERROR "find_package(faultnav COMPONENTS scene) looked up OMPL")
endif()
if(NOT faultnav_collision_FOUND OR NOT faultnav_robot_FOUND)
  message(FATAL_ERROR "the scene component did not bring collision and robot")
endif()
add_executable(faultnav_consumer_core main.cpp)
target_link_libraries(faultnav_consumer_core PRIVATE faultnav::scene)
target_compile_definitions(faultnav_consumer_core PRIVATE FAULTNAV_DATA_DIR="${faultnav_DATA_DIR}")
