# Inputs read once, as a stream (issue 19 item 5): design / export / render / capture / run from a
# FIFO, a pipe (/dev/fd/N), /dev/stdin and -, --format, and the input-size and line-length limits.
# Real runs of the built binary (tests/apps/streams_test.cpp).
if(TARGET dqm_io)
  add_executable(apps_streams_test ${CMAKE_CURRENT_LIST_DIR}/streams_test.cpp)
  target_link_libraries(apps_streams_test PRIVATE dqm_io dqm_geometry GTest::gtest)
  target_include_directories(apps_streams_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  dqm_warnings(apps_streams_test)
  add_dependencies(apps_streams_test dqmotion)
  add_test(NAME apps_streams COMMAND apps_streams_test --dqmotion=$<TARGET_FILE:dqmotion> --src=${PROJECT_SOURCE_DIR})
  set_tests_properties(apps_streams PROPERTIES TIMEOUT 600)
endif()
