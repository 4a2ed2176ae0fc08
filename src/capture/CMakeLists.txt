# capture: landmarks -> W -> hand/limb/joint poses, key positions, gesture, recorder (SPEC §2).
# Pure code: no I/O, no OpenCV, no GL.
add_library(capture
  world.cpp body_parts.cpp status.cpp hand_pose.cpp body_pose.cpp key_positions.cpp gesture.cpp
  recorder.cpp editing.cpp pose_filter.cpp camera_model.cpp identity.cpp camera_frame.cpp quality.cpp
  joint_angles.cpp hand_keys.cpp)
add_library(dqm::capture ALIAS capture)
target_include_directories(capture PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(capture PUBLIC geometry)
if(TARGET motion)
  target_link_libraries(capture PUBLIC motion)
endif()
dqm_warnings(capture)
