# handpose_rgbd: the second front end (Gil et al. 2014) — RGB-D frames (a
# recorded folder, a live Kinect through libfreenect) to the hands in view,
# their fingertips and palms (PCL), and onto the Barrett hand's fingertip mapping.
handpose_library(NAME rgbd INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/skin_classifier.cc src/euclidean_clusters.cc src/hand_sensor.cc src/rgbd_source.cc src/fingertip_drive.cc
  PUBLIC handpose_rgbd_io handpose_hand handpose_robot
  PRIVATE handpose_pcl fmt::fmt opencv_imgproc)
if(FREENECT_FOUND AND FREENECT_SYNC_LIBRARY)
  target_link_libraries(handpose_rgbd PRIVATE PkgConfig::FREENECT ${FREENECT_SYNC_LIBRARY})
  target_compile_definitions(handpose_rgbd PRIVATE HANDPOSE_WITH_FREENECT)
else()
  message(STATUS "libfreenect not found: the RGB-D front end reads recordings only")
endif()
