cmake_minimum_required(VERSION 3.22)
project(run_paper_map LANGUAGES CXX)
find_package(faultnav 0.1 REQUIRED)            # or: find_package(faultnav REQUIRED COMPONENTS planner)
add_executable(run_paper_map run_paper_map.cpp)
target_link_libraries(run_paper_map PRIVATE faultnav::faultnav)   # or one module: faultnav::planner, ...
add_executable(plan_in_ompl plan_in_ompl.cpp)
target_link_libraries(plan_in_ompl PRIVATE faultnav::faultnav)
