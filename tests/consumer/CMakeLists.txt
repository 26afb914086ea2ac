# A tiny project that uses an installed faultnav exactly as a user would.
cmake_minimum_required(VERSION 3.22)
project(faultnav_consumer LANGUAGES CXX)
# C++17 on purpose: the public headers must not need more (ROS 2 stacks build with C++17).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(faultnav REQUIRED)
add_executable(faultnav_consumer main.cpp)
target_link_libraries(faultnav_consumer PRIVATE faultnav::faultnav)
target_compile_definitions(faultnav_consumer PRIVATE FAULTNAV_DATA_DIR="${faultnav_DATA_DIR}"
                                                     FAULTNAV_PACKAGE_VERSION="${faultnav_VERSION}")
