cmake_minimum_required(VERSION 3.22)
project(faultnav VERSION 0.1.0 DESCRIPTION "Fault-tolerant fuzzy motion planning for Mecanum robots" LANGUAGES CXX)

option(FAULTNAV_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(FAULTNAV_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
option(FAULTNAV_BUILD_CLI "Build the faultnav command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(FAULTNAV_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(FAULTNAV_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" OFF)
# Each library (and the CLI's) compiled as one translation unit: its sources share the parse of
# OMPL, Eigen and Boost headers, which is most of a build (make demo 233 s -> 192 s, docs/ci.md).
option(FAULTNAV_UNITY_BUILD "Compile each faultnav library as one translation unit" ON)
# Shared by default: a shared library keeps its private dependencies (FCL, assimp, cairo,
# yaml-cpp) out of what find_package(faultnav) asks of a consumer.
option(BUILD_SHARED_LIBS "Build the faultnav libraries as shared libraries" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FaultnavOptions)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
include(FaultnavOmpl)

if(FAULTNAV_BUILD_TESTS)
  enable_testing()
endif()

# faultnav/version.hpp, generated; it belongs to the lowest module so every module has it.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/faultnav/version.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/faultnav/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/faultnav)

# Modules in dependency order: each links only those before it.
set(FAULTNAV_MODULES core robot collision route scene fuzzy planner ompl)
foreach(module IN LISTS FAULTNAV_MODULES)
  add_subdirectory(${module})
endforeach()

# Umbrella target over every module, with the umbrella header <faultnav/faultnav.hpp>.
add_library(faultnav INTERFACE)
add_library(faultnav::faultnav ALIAS faultnav)
target_include_directories(faultnav INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES include/faultnav/faultnav.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/faultnav)
target_link_libraries(faultnav INTERFACE faultnav::core faultnav::robot faultnav::collision faultnav::route faultnav::scene faultnav::fuzzy
                                         faultnav::planner faultnav::ompl)

if(FAULTNAV_BUILD_CLI)
  add_subdirectory(cli)
endif()

include(FaultnavPython)
if(FAULTNAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(FAULTNAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(FAULTNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(FAULTNAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- install and package config ------------------------------------------------------------
install(TARGETS faultnav EXPORT faultnavTargets)
install(EXPORT faultnavTargets NAMESPACE faultnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/faultnav)
set(FAULTNAV_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/faultnav)
if(BUILD_SHARED_LIBS)
  set(FAULTNAV_SHARED_LIBS ON)
else()
  set(FAULTNAV_SHARED_LIBS OFF)
endif()
configure_package_config_file(cmake/faultnav-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/faultnav-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/faultnav
  PATH_VARS FAULTNAV_INSTALL_DATA_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/faultnav-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/faultnav-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/faultnav-config-version.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/faultnav)
install(FILES cmake/FaultnavOmpl.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/faultnav)
file(GLOB faultnav_robot_files ${PROJECT_SOURCE_DIR}/robot/*.yaml)
install(FILES ${faultnav_robot_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/faultnav/robot)
install(DIRECTORY maps meshes DESTINATION ${CMAKE_INSTALL_DATADIR}/faultnav)
