# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++
# -DFAULTNAV_BUILD_FUZZERS=ON; see the README for how to run them.
foreach(target fis scene ros_map sdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_features(fuzz_${target} PRIVATE cxx_std_20)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_fis PRIVATE faultnav::fuzzy)
target_link_libraries(fuzz_scene PRIVATE faultnav::scene)
target_link_libraries(fuzz_ros_map PRIVATE faultnav::scene)
target_link_libraries(fuzz_sdf PRIVATE faultnav::scene)
target_compile_definitions(fuzz_sdf PRIVATE FAULTNAV_FUZZ_SDF_DATA="${PROJECT_SOURCE_DIR}/tests/data/sdf")
