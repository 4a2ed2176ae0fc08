dqm_test(synthesis_tests
  SOURCES planar_test.cpp four_bar_test.cpp spherical_test.cpp
  LIBS synthesis geometry io)
target_include_directories(synthesis_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
