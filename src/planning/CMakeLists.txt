# Module planning: kinodynamic A*, uniform B-splines and the B-spline optimizer (ROS-free library),
# its gtests and the replanning benchmark.
add_library(active_hpe_planning
  uniform_bspline.cpp
)
target_link_libraries(active_hpe_planning PUBLIC Eigen3::Eigen)

install(TARGETS active_hpe_planning
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(test_name uniform_bspline)
    catkin_add_gtest(test_planning_${test_name} ${PROJECT_SOURCE_DIR}/test/planning/test_${test_name}.cpp)
    target_link_libraries(test_planning_${test_name} active_hpe_planning gtest_main)
  endforeach()
endif()
