dqm_test(geometry_tests
  SOURCES quaternion_test.cpp dual_quaternion_test.cpp euler_test.cpp pose_distance_test.cpp
          paper_tables_test.cpp
  LIBS dqm_geometry dqm_io)
target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
