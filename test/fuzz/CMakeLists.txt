# libFuzzer targets (-DACTIVE_HPE_FUZZ=ON with clang; scripts/fuzz builds and runs them):
#   fuzz_depth_mapping        depth image + camera + pose -> projection, occupancy grid, ESDF
#   fuzz_bspline_trajectory   Bspline messages -> trajectory server; splines -> evaluation, fit, optimizer
set(ACTIVE_HPE_FUZZERS fuzz_depth_mapping fuzz_bspline_trajectory)
foreach(fuzzer ${ACTIVE_HPE_FUZZERS})
  add_executable(${fuzzer} ${fuzzer}.cpp)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_depth_mapping active_hpe_mapping)
target_include_directories(fuzz_bspline_trajectory PRIVATE ${PROJECT_SOURCE_DIR}/test/planning)
target_link_libraries(fuzz_bspline_trajectory active_hpe_control active_hpe_planning_ros)
add_custom_target(active_hpe_fuzzers DEPENDS ${ACTIVE_HPE_FUZZERS})
