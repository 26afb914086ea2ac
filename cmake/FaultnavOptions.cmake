# Per-target build options: warnings always, sanitizers on request. Applied PRIVATE so that
# nothing leaks into consumers of the installed package.
function(faultnav_apply_build_options target)
  # Built as C++20; the public headers need only C++17, so that is all a consumer is asked for.
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(FAULTNAV_BUILD_FUZZERS)
    # Coverage instrumentation for libFuzzer in the libraries themselves.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
  endif()
  if(FAULTNAV_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# One library per module folder: faultnav_<name> with ALIAS faultnav::<name>.
function(faultnav_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(faultnav_${name} ${ARG_SOURCES})
  add_library(faultnav::${name} ALIAS faultnav_${name})
  # $ORIGIN: an installed module finds the modules it links beside itself, wherever the
  # prefix is (an executable's RUNPATH covers its direct dependencies only).
  set_target_properties(faultnav_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON
                                                    INSTALL_RPATH "$ORIGIN" UNITY_BUILD ${FAULTNAV_UNITY_BUILD})
  target_include_directories(faultnav_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  faultnav_apply_build_options(faultnav_${name})
  # A shared library's own calls to its own functions go through the PLT and are never inlined
  # unless GCC may assume no other library replaces them (clang assumes it already): the Sugeno
  # engine's 36-rule inference took 121 ns with the calls, 96 ns without (one bench_fuzzy run each).
  target_compile_options(faultnav_${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
  install(TARGETS faultnav_${name} EXPORT faultnavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
