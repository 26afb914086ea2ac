find_package(GTest REQUIRED)
find_package(sdformat12 REQUIRED)  # the reference pose graph in test_sdf_gazebo
find_package(Threads REQUIRED)
include(GoogleTest)

# One test binary per module. Tests are labelled "unit", or "sanitize" in an instrumented
# build, so `ctest -L sanitize` selects the sanitizer run. (One label each: gtest_discover_tests
# does not pass a list through PROPERTIES.)
function(faultnav_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  faultnav_apply_build_options(${name})
  target_compile_definitions(${name} PRIVATE FAULTNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  if(ARG_LABEL)
    set(label ${ARG_LABEL})  # not "sanitize": runs too long instrumented
  elseif(FAULTNAV_SANITIZE)
    set(label sanitize)
  else()
    set(label unit)
  endif()
  if(ARG_LABEL)
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} PROCESSORS 2 DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

faultnav_add_test(test_robot
  SOURCES test_kinematics.cpp test_dynamics.cpp test_fault_set.cpp test_allocation.cpp
          test_fault_detection.cpp test_robot_parameters.cpp
  LIBS faultnav::robot)

faultnav_add_test(test_collision
  SOURCES test_collision_world.cpp test_clearance_grid.cpp test_local_clearance.cpp test_loaders.cpp test_height_band.cpp
          test_sdf_world.cpp test_sdf_gazebo.cpp
  LIBS faultnav::scene Threads::Threads sdformat12::sdformat12)

# Real public worlds (label corpus): ../shared/corpus or FAULTNAV_WORLD_CORPUS; skipped where absent.
add_executable(test_corpus test_corpus.cpp)
faultnav_apply_build_options(test_corpus)
target_compile_definitions(test_corpus PRIVATE FAULTNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_corpus PRIVATE faultnav::scene fcl GTest::gtest_main)
gtest_discover_tests(test_corpus PROPERTIES LABELS corpus DISCOVERY_TIMEOUT 60)

# The CLI on the corpus bookstore as a user runs it: check and export-map, exit 77 (skipped) without it.
if(FAULTNAV_BUILD_CLI)
  set(bookstore ${PROJECT_SOURCE_DIR}/../shared/corpus/aws-robomaker-bookstore-world)
  foreach(command IN ITEMS check export-map)
    set(extra "")
    if(command STREQUAL "export-map")
      set(extra "--out ${CMAKE_CURRENT_BINARY_DIR}/bookstore_map")
    endif()
    add_test(NAME corpus.bookstore.${command}
      COMMAND sh -c "test -d '${bookstore}' || exit 77; exec '$<TARGET_FILE:faultnav_cli>' ${command} '${bookstore}/worlds/bookstore.world' --model-path '${bookstore}/models' --skip-missing-models ${extra}")
    set_tests_properties(corpus.bookstore.${command} PROPERTIES LABELS corpus SKIP_RETURN_CODE 77)
  endforeach()
  # OMPL.app's planar scenes as a user exports them for Nav2: their solids filled.
  set(omplapp ${PROJECT_SOURCE_DIR}/../shared/corpus/omplapp)
  foreach(scene IN ITEMS Maze BugTrap RandomPolygons)
    set(mesh ${omplapp}/${scene}_planar_env.dae)
    add_test(NAME corpus.omplapp.${scene}.check
      COMMAND sh -c "test -d '${omplapp}' || exit 77; exec '$<TARGET_FILE:faultnav_cli>' check '${mesh}'")
    add_test(NAME corpus.omplapp.${scene}.export-map
      COMMAND sh -c "test -d '${omplapp}' || exit 77; exec '$<TARGET_FILE:faultnav_cli>' export-map '${mesh}' --out '${CMAKE_CURRENT_BINARY_DIR}/omplapp_${scene}_map'")
    set_tests_properties(corpus.omplapp.${scene}.check corpus.omplapp.${scene}.export-map
                         PROPERTIES LABELS corpus SKIP_RETURN_CODE 77)
  endforeach()
  # verify on tests/corpus/bookstore.yaml (6 missions), hybrid, faults none and 24: the small
  # robot reaches every goal; the omniRob (1.2 x 0.7 m in ~1.3 m aisles) reaches or fails with
  # the reason, never by a collision.
  if(Python_Interpreter_FOUND AND NOT FAULTNAV_SANITIZE)
    set(bookstore_verify ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/check_verify.py
        $<TARGET_FILE:faultnav_cli> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/bookstore.yaml
        --world ${bookstore}/worlds/bookstore.world)
    add_test(NAME corpus.bookstore.verify.edu_mecanum_small
      COMMAND ${bookstore_verify} --expect reached -- --planner hybrid --faults none,24 --jobs 2
              --robot ${PROJECT_SOURCE_DIR}/robot/edu_mecanum_small.yaml)
    add_test(NAME corpus.bookstore.verify.kuka_omnirob.none
      COMMAND ${bookstore_verify} --expect reached -- --planner hybrid --faults none --jobs 2
              --robot ${PROJECT_SOURCE_DIR}/robot/kuka_omnirob.yaml)
    add_test(NAME corpus.bookstore.verify.kuka_omnirob.24
      COMMAND ${bookstore_verify} --expect reached-or-reason -- --planner hybrid --faults 24 --jobs 2
              --robot ${PROJECT_SOURCE_DIR}/robot/kuka_omnirob.yaml)
    set_tests_properties(corpus.bookstore.verify.edu_mecanum_small corpus.bookstore.verify.kuka_omnirob.none
                         corpus.bookstore.verify.kuka_omnirob.24
                         PROPERTIES LABELS corpus SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 900)
  endif()
endif()

# fuzzylite is GPL: the reference in tests and benchmarks only, never linked into the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
faultnav_add_test(test_fuzzy SOURCES test_fuzzy.cpp test_fuzzy_hedges.cpp LIBS faultnav::fuzzy PkgConfig::FUZZYLITE fmt::fmt)
# `fis eval` against the Octave fuzzy-logic-toolkit's evalfis on random hedged systems (its
# tip calculator is also checked in test_fuzzy against stored evalfis values); exit 77 without Octave.
if(FAULTNAV_BUILD_CLI AND Python_Interpreter_FOUND AND NOT FAULTNAV_SANITIZE)
  add_test(NAME octave.evalfis
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/octave/check_evalfis.py $<TARGET_FILE:faultnav_cli> 10 200)
  set_tests_properties(octave.evalfis PROPERTIES LABELS reference SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
faultnav_add_test(test_planner SOURCES test_closed_loop.cpp test_route_tracker.cpp test_safety_guard.cpp
  test_mission_runner.cpp
  LIBS faultnav::planner)
# route/'s algorithms one by one, through its private headers.
faultnav_add_test(test_route
  SOURCES test_route_parameters.cpp test_radix_heap.cpp test_nearest_point_grid.cpp test_guide_route.cpp
          test_passages.cpp test_pivot_tree.cpp test_route_smoothing.cpp test_pivot_lattice.cpp
          test_route_planner.cpp test_back_off.cpp
  LIBS faultnav::route)
target_include_directories(test_route PRIVATE ${PROJECT_SOURCE_DIR}/route/src)
faultnav_add_test(test_ompl
  SOURCES test_ompl_validity.cpp test_ompl_planners.cpp test_maps.cpp test_robot_family.cpp test_replan_policy.cpp
  LIBS faultnav::ompl fmt::fmt)
target_include_directories(test_ompl PRIVATE ${PROJECT_SOURCE_DIR}/ompl/src)
# Random robots (label family): FAULTNAV_TEST_CASES robots, 200 by default.
faultnav_add_test(test_random_robots SOURCES test_random_robots.cpp
                  LIBS faultnav::scene faultnav::planner faultnav::ompl fmt::fmt Threads::Threads LABEL family)

if(FAULTNAV_BUILD_CLI)
  find_package(nlohmann_json 3 REQUIRED)
  faultnav_add_test(test_cli SOURCES test_cli.cpp test_bad_input.cpp test_cli_robots.cpp test_cli_params.cpp LIBS faultnav::scene nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli PRIVATE FAULTNAV_CLI="$<TARGET_FILE:faultnav_cli>")
  add_dependencies(test_cli faultnav_cli)
  faultnav_add_test(test_app SOURCES test_bench_summary.cpp LIBS faultnav_app)

  # The robot family (docs/robots.md): `faultnav verify` with the hybrid planner on every map
  # with a mission x the 11 controllable sets: reached, no collision, every failed wheel
  # detected, no false alarm.
  if(NOT FAULTNAV_SANITIZE)
    set(family_maps building forest goal_near_wall house maze narrow_passage office paper u_trap warehouse)
    list(TRANSFORM family_maps PREPEND "${PROJECT_SOURCE_DIR}/maps/")
    list(TRANSFORM family_maps APPEND ".yaml")
    set(verify_hybrid verify --planner hybrid --jobs 2 --quiet)
    set(family_robots edu_mecanum_small compact_base clearpath_ridgeback_like kuka_omnirob heavy_agv
                       kuka_youbot_base_like)
    foreach(robot IN LISTS family_robots)
      add_test(NAME family.${robot} COMMAND faultnav_cli ${verify_hybrid} ${family_maps} --faults all
                                            --robot ${PROJECT_SOURCE_DIR}/robot/${robot}.yaml)
      set_tests_properties(family.${robot} PROPERTIES LABELS family PROCESSORS 2)
    endforeach()
  endif()
endif()

# The cluster recipes of docs/benchmarks.md (examples/cluster/) run for real with a small sweep: a throw-away
# Slurm cluster (label slurm; skipped without root or slurm-wlm/munge), GNU parallel, and a
# sweep killed part-way and resumed (label cluster). They use every core: one at a time.
if(FAULTNAV_BUILD_CLI AND Python_Interpreter_FOUND)
  foreach(mode IN ITEMS slurm parallel resume)
    add_test(NAME cluster.${mode}
      COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cluster/cluster_recipes.py ${mode}
              $<TARGET_FILE_DIR:faultnav_cli> ${PROJECT_SOURCE_DIR})
    set(labels cluster)
    if(mode STREQUAL "slurm")
      set(labels "cluster;slurm")
    endif()
    set_tests_properties(cluster.${mode} PROPERTIES LABELS "${labels}" SKIP_RETURN_CODE 77 RUN_SERIAL ON
                                                    TIMEOUT 900)
  endforeach()
endif()

if(Python_Interpreter_FOUND)
  add_test(NAME readme.examples COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_examples.py
                                        ${PROJECT_SOURCE_DIR})
  set_tests_properties(readme.examples PROPERTIES LABELS unit)
  # The size rules (functions <= 60 lines, files <= 500) over the library sources, and the
  # checker itself on a too long function and file.
  add_test(NAME lint.sizes COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_sizes.py ${PROJECT_SOURCE_DIR})
  add_test(NAME lint.sizes.self_test COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_sizes.py --self-test)
  set_tests_properties(lint.sizes lint.sizes.self_test PROPERTIES LABELS unit)
endif()

# Every public header compiles on its own (it includes what it uses) and twice (its guard),
# as C++20 and as C++17, and so does the umbrella header: a build failure names the header.
set(faultnav_header_sources)
foreach(module IN LISTS FAULTNAV_MODULES)
  file(GLOB module_headers RELATIVE ${PROJECT_SOURCE_DIR}/${module}/include
       ${PROJECT_SOURCE_DIR}/${module}/include/faultnav/${module}/*.hpp)
  foreach(header IN LISTS module_headers ITEMS faultnav/faultnav.hpp faultnav/version.hpp)
    string(MAKE_C_IDENTIFIER ${header} id)
    set(unit ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${unit} CONTENT "#include <${header}>\n#include <${header}>\n")
    list(APPEND faultnav_header_sources ${unit})
  endforeach()
endforeach()
list(REMOVE_DUPLICATES faultnav_header_sources)
add_library(faultnav_header_check OBJECT ${faultnav_header_sources})
target_link_libraries(faultnav_header_check PRIVATE faultnav::faultnav)
faultnav_apply_build_options(faultnav_header_check)
# ... and as C++17, the standard ROS 2 stacks build with.
add_library(faultnav_header_check_cxx17 OBJECT ${faultnav_header_sources})
target_link_libraries(faultnav_header_check_cxx17 PRIVATE faultnav::faultnav)
faultnav_apply_build_options(faultnav_header_check_cxx17)
set_target_properties(faultnav_header_check_cxx17 PROPERTIES CXX_STANDARD 17)
