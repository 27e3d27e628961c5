# Module sim: the forest world (true geometry), the world generator, the quadrotor dynamics and
# controller, the simulator nodelet and their tests.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)

# ROS-free, light (Eigen + OpenCV core): mapping and planning link it for true geometry.
add_library(active_hpe_sim
  forest_world.cpp
  quadrotor_dynamics.cpp
  so3_controller.cpp
  gimbal.cpp
  sim_clock.cpp
)
target_include_directories(active_hpe_sim PUBLIC ${PROJECT_SOURCE_DIR}/include ${OpenCV_INCLUDE_DIRS})
target_link_libraries(active_hpe_sim PUBLIC Eigen3::Eigen opencv_core)

# ROS-free world files: settings, description YAML, OctoMap, preview.
add_library(active_hpe_sim_world
  world_settings.cpp
  world_description.cpp
  world_octomap.cpp
  world_preview.cpp
)
target_include_directories(active_hpe_sim_world PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(active_hpe_sim_world PUBLIC active_hpe_sim yaml-cpp ${OCTOMAP_LIBRARIES} opencv_imgproc)

# The simulator nodelet: parameters, markers and wiring only.
add_library(active_hpe_sim_nodelet
  ros_params.cpp
  sim_markers.cpp
  quadrotor_sim_nodelet.cpp
)
add_dependencies(active_hpe_sim_nodelet ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_link_libraries(active_hpe_sim_nodelet active_hpe_sim_world ${catkin_LIBRARIES})

add_executable(generate_world generate_world_main.cpp)
target_link_libraries(generate_world active_hpe_sim_world opencv_imgcodecs)

# Benchmark (not a test): scripts/benchmark_sim builds and runs it on one core.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim active_hpe_sim_world)

install(TARGETS active_hpe_sim active_hpe_sim_world active_hpe_sim_nodelet generate_world bench_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Same relative path installed as in the source tree, so $(find active_hpe)/src/sim/sim.rviz works from
# the devel space (the source directory) and the install space alike.
install(FILES sim.rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/src/sim)

if(CATKIN_ENABLE_TESTING)
  # catkin links gtest without its main.
  catkin_add_gtest(test_sim_forest_world ${PROJECT_SOURCE_DIR}/test/sim/test_forest_world.cpp)
  target_link_libraries(test_sim_forest_world active_hpe_sim gtest_main)
  catkin_add_gtest(test_sim_quadrotor ${PROJECT_SOURCE_DIR}/test/sim/test_quadrotor.cpp)
  target_link_libraries(test_sim_quadrotor active_hpe_sim gtest_main)
  catkin_add_gtest(test_sim_gimbal_and_clock ${PROJECT_SOURCE_DIR}/test/sim/test_gimbal_and_clock.cpp)
  target_link_libraries(test_sim_gimbal_and_clock active_hpe_sim gtest_main)
  catkin_add_gtest(test_sim_world_files ${PROJECT_SOURCE_DIR}/test/sim/test_world_files.cpp)
  target_link_libraries(test_sim_world_files active_hpe_sim_world gtest_main)
  target_compile_definitions(test_sim_world_files PRIVATE ACTIVE_HPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  foreach(rostest hover lockstep)
    add_rostest_gtest(test_sim_${rostest}_rostest ${PROJECT_SOURCE_DIR}/test/sim/${rostest}.test
                      ${PROJECT_SOURCE_DIR}/test/sim/test_${rostest}_rostest.cpp)
    add_dependencies(test_sim_${rostest}_rostest ${${PROJECT_NAME}_EXPORTED_TARGETS} active_hpe_sim_nodelet)
    target_link_libraries(test_sim_${rostest}_rostest ${catkin_LIBRARIES})
    # catkin leaves rostest binaries out of `all`; colcon test only runs what colcon build built.
    set_target_properties(test_sim_${rostest}_rostest PROPERTIES EXCLUDE_FROM_ALL OFF)
  endforeach()
endif()
