# capture: landmarks -> W -> hand/limb/joint poses, key positions, gesture, recorder (design §2).
# Pure code: no I/O, no OpenCV, no GL.
add_library(dqm_capture
  world.cpp body_parts.cpp status.cpp hand_pose.cpp body_pose.cpp key_positions.cpp gesture.cpp
  recorder.cpp editing.cpp pose_filter.cpp camera_model.cpp identity.cpp camera_frame.cpp quality.cpp
  joint_angles.cpp hand_keys.cpp)
add_library(dqmotion::capture ALIAS dqm_capture)
target_include_directories(dqm_capture PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqm_capture PUBLIC dqm_geometry)
if(TARGET dqm_motion)
  target_link_libraries(dqm_capture PUBLIC dqm_motion)
endif()
dqm_warnings(dqm_capture)
dqm_pch(dqm_capture ${DQM_PCH_EIGEN} ${DQM_PCH_STD})
