dqm_test(capture_tests
  SOURCES world_test.cpp body_parts_test.cpp hand_pose_test.cpp body_pose_test.cpp
          key_positions_test.cpp key_positions_jitter_test.cpp pose_filter_test.cpp gesture_test.cpp
          recorder_test.cpp editing_test.cpp camera_model_test.cpp identity_test.cpp
          camera_frame_test.cpp camera_capture_test.cpp hand_keys_test.cpp
  LIBS dqm_capture dqm_geometry)
target_include_directories(capture_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# joint angles (issue 14 item 2): its own executable, so it builds without the other capture tests
dqm_test(capture_joint_angles_test SOURCES joint_angles_test.cpp LIBS dqm_capture dqm_geometry)
target_include_directories(capture_joint_angles_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
