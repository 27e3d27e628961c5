# Module control: the trajectory server (B-spline -> position command, heartbeat watchdog).
add_library(active_hpe_control trajectory_server.cpp)
target_link_libraries(active_hpe_control PUBLIC active_hpe_planning)

add_library(active_hpe_control_nodelet trajectory_server_nodelet.cpp)
add_dependencies(active_hpe_control_nodelet ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_link_libraries(active_hpe_control_nodelet active_hpe_control active_hpe_planning_ros ${catkin_LIBRARIES})

install(TARGETS active_hpe_control active_hpe_control_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_control_trajectory_server ${PROJECT_SOURCE_DIR}/test/control/test_trajectory_server.cpp)
  target_link_libraries(test_control_trajectory_server active_hpe_control gtest_main)
  add_rostest(${PROJECT_SOURCE_DIR}/test/control/trajectory_server.test)
endif()
