dqm_test(synthesis_tests
  SOURCES planar_test.cpp four_bar_test.cpp spherical_test.cpp
  LIBS dqm_synthesis dqm_geometry dqm_io)
target_include_directories(synthesis_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
