dqm_test(motion_tests
  SOURCES bspline_test.cpp banded_test.cpp curve_test.cpp fitting_test.cpp motion_test.cpp
          paper_tables_motion_test.cpp timed_fit_test.cpp
  LIBS dqm_motion dqm_geometry dqm_io)
target_include_directories(motion_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
