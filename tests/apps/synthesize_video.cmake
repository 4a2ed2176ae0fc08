# `dqmotion synthesize --animate OUT.mp4 --drawing OUT.png` end to end (issue 18 item 4), planar
# and spherical: the video read back (avc1, the asked frame count, 800 x 600, the linkage moves
# between frames), the PNG read back (the linkage's colors drawn). The child writes video through
# OpenCV's videoio: no leak check under ASan, as dqm_test's THIRD_PARTY_LEAKS.
if(TARGET dqm_video AND TARGET dqm_render AND TARGET dqmotion)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  add_executable(apps_synthesize_video_test ${CMAKE_CURRENT_LIST_DIR}/synthesize_video_test.cpp)
  target_link_libraries(apps_synthesize_video_test PRIVATE dqm_video dqm_io ${OpenCV_LIBS} GTest::gtest)
  target_include_directories(apps_synthesize_video_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(apps_synthesize_video_test PRIVATE
    DQM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dqm_warnings(apps_synthesize_video_test)
  add_dependencies(apps_synthesize_video_test dqmotion)
  add_test(NAME apps_synthesize_video
    COMMAND apps_synthesize_video_test --dqmotion=$<TARGET_FILE:dqmotion>)
  set_tests_properties(apps_synthesize_video PROPERTIES TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
