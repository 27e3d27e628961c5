# Module mapping: depth projection, log-odds occupancy grid, exact ESDF, OctoMap I/O and the map
# snapshot registry (ROS-free library active_hpe_mapping), the mapping nodelet, tests and benchmark.
find_package(OpenCV REQUIRED COMPONENTS core)

# SHARED on purpose: the MapRegistry singleton must be one per process, shared by every nodelet
# library that links it (a static copy per plugin would give each its own registry).
add_library(active_hpe_mapping SHARED
  depth_projector.cpp
  distance_transform.cpp
  esdf_map.cpp
  map_snapshot.cpp
  occupancy_grid.cpp
  octomap_io.cpp
)
target_include_directories(active_hpe_mapping PUBLIC ${PROJECT_SOURCE_DIR}/include ${OpenCV_INCLUDE_DIRS}
  ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(active_hpe_mapping PUBLIC Eigen3::Eigen opencv_core ${OCTOMAP_LIBRARIES})
# A shared library's exported functions may be interposed, which keeps GCC from inlining the
# small index helpers into the raycasting and distance transform loops; we never interpose.
target_compile_options(active_hpe_mapping PRIVATE -fno-semantic-interposition)

add_library(active_hpe_mapping_nodelet mapping_nodelet.cpp ros_params.cpp)
add_dependencies(active_hpe_mapping_nodelet ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_link_libraries(active_hpe_mapping_nodelet active_hpe_mapping ${catkin_LIBRARIES})

install(TARGETS active_hpe_mapping active_hpe_mapping_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(thing occupancy_grid depth_projector distance_transform esdf_map map_snapshot octomap_io)
    catkin_add_gtest(test_mapping_${thing} ${PROJECT_SOURCE_DIR}/test/mapping/test_${thing}.cpp)
    target_link_libraries(test_mapping_${thing} active_hpe_mapping GTest::gtest_main)
  endforeach()
  # A synthetic wall in front of the camera ends up in the nodelet's voxel cloud where it belongs.
  add_rostest_gtest(test_mapping_wall ${PROJECT_SOURCE_DIR}/test/mapping/mapping_wall.test ${PROJECT_SOURCE_DIR}/test/mapping/test_mapping_wall.cpp)
  target_link_libraries(test_mapping_wall active_hpe_mapping ${catkin_LIBRARIES})
endif()

# Benchmark against OctoMap and DynamicEDT3D on the simulator's forest (scripts/benchmark_mapping).
if(TARGET active_hpe_sim)
  find_package(dynamicEDT3D REQUIRED CONFIG)
  add_executable(bench_mapping bench_mapping.cpp)
  target_include_directories(bench_mapping PRIVATE ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_link_libraries(bench_mapping active_hpe_mapping active_hpe_sim dynamicedt3d)
endif()
