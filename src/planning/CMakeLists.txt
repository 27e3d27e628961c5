# Module planning: kinodynamic A*, uniform B-splines and the B-spline optimizer (ROS-free library),
# its gtests and the replanning benchmark.
add_library(active_hpe_planning
  uniform_bspline.cpp
  bspline_cost_terms.cpp
  bspline_optimizer.cpp
  trajectory_clearance.cpp
  sampled_path.cpp
  path_retiming.cpp
  observed_space.cpp
  double_integrator_obvp.cpp
  kinodynamic_astar.cpp
  trajectory_planner.cpp
  perception_field.cpp
  pesdf.cpp
  subject_keep_out.cpp
  subject_visibility.cpp
  viewpoint_selector.cpp
  tracking_planner.cpp
  trajectory_execution.cpp
  planner_state_machine.cpp
)
target_link_libraries(active_hpe_planning PUBLIC Eigen3::Eigen active_hpe_mapping)

# ROS side: Bspline message conversions (the trajectory server reads them too) and rviz markers.
add_library(active_hpe_planning_ros bspline_msg.cpp perception_markers.cpp)
add_dependencies(active_hpe_planning_ros ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_link_libraries(active_hpe_planning_ros active_hpe_planning ${catkin_LIBRARIES})

add_library(active_hpe_planning_nodelet planner_nodelet.cpp ros_params.cpp)
target_link_libraries(active_hpe_planning_nodelet active_hpe_planning_ros)

install(TARGETS active_hpe_planning active_hpe_planning_ros active_hpe_planning_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Replanning benchmark on the simulator's forest (scripts/benchmark_planning): not a test.
if(TARGET active_hpe_sim)
  add_executable(bench_planning bench_planning.cpp)
  target_link_libraries(bench_planning active_hpe_planning active_hpe_sim)
endif()

if(CATKIN_ENABLE_TESTING)
  foreach(test_name uniform_bspline bspline_cost_terms bspline_optimizer kinodynamic_astar trajectory_planner
                    perception_field pesdf subject_keep_out subject_visibility viewpoint_selector tracking_planner trajectory_execution planner_state_machine
                    path_retiming observed_space)
    catkin_add_gtest(test_planning_${test_name} ${PROJECT_SOURCE_DIR}/test/planning/test_${test_name}.cpp)
    target_link_libraries(test_planning_${test_name} active_hpe_planning GTest::gtest_main)
  endforeach()
  catkin_add_gtest(test_planning_bspline_msg ${PROJECT_SOURCE_DIR}/test/planning/test_bspline_msg.cpp)
  target_link_libraries(test_planning_bspline_msg active_hpe_planning_ros GTest::gtest_main)
endif()
