# The ROS 1 nodes (Debian's ros-base): handpose_ros, the estimator, and
# barrett_ros, the BH8 driver. Built into a ROS package folder
# (build/ros/handpose_ros, with package.xml and launch/) that roslaunch finds
# on ROS_PACKAGE_PATH; installed as <prefix>/lib/handpose_ros and
# <prefix>/share/handpose_ros, where catkin's tools look.
set(ros_package_dir ${CMAKE_BINARY_DIR}/ros/handpose_ros)
# The nodes' service: C++ headers for the nodes, a Python module (handpose_ros.srv)
# for rospy clients, both from srv/MoveHand.srv.
set(srv_cpp ${CMAKE_BINARY_DIR}/ros/include/handpose_ros)
set(srv_py ${CMAKE_BINARY_DIR}/ros/python/handpose_ros)
add_custom_command(
  OUTPUT ${srv_cpp}/MoveHand.h ${srv_py}/srv/_MoveHand.py
  COMMAND ${CMAKE_COMMAND} -DSRV=${CMAKE_CURRENT_SOURCE_DIR}/srv/MoveHand.srv
          -DPYTHON=/usr/bin/python3 -DCPP_OUT=${srv_cpp} -DPY_OUT=${srv_py}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/generate_service.cmake
  DEPENDS srv/MoveHand.srv generate_service.cmake
  COMMENT "handpose_ros/MoveHand.srv")
add_custom_target(handpose_ros_service DEPENDS ${srv_cpp}/MoveHand.h ${srv_py}/srv/_MoveHand.py)
add_library(handpose_ros_support STATIC src/ros_sink.cc src/image_message.cc)
add_dependencies(handpose_ros_support handpose_ros_service)
target_include_directories(handpose_ros_support PUBLIC ${CMAKE_BINARY_DIR}/ros/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(handpose_ros_support PUBLIC handpose_matcher PkgConfig::ROSCPP PRIVATE fmt::fmt handpose_warnings)
function(handpose_ros_node name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE handpose_ros_support handpose_robot CLI11::CLI11 fmt::fmt
                        handpose_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${ros_package_dir}
                        INSTALL_RPATH "$ORIGIN/../../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION lib/handpose_ros)
endfunction()
handpose_ros_node(handpose_ros src/estimator_node.cc)
handpose_ros_node(barrett_ros src/barrett_node.cc)
configure_file(package.xml ${ros_package_dir}/package.xml COPYONLY)
file(COPY launch DESTINATION ${ros_package_dir})
install(FILES package.xml DESTINATION share/handpose_ros)
install(DIRECTORY launch srv DESTINATION share/handpose_ros)
install(DIRECTORY ${srv_py} DESTINATION lib/python3/dist-packages)
