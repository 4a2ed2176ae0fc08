# Every video dqmotion writes is a browser-playable H.264 MP4 (issue 14 item 5, issue 13 item 5):
# `track --overlay` (and so `run`, `demo`) and `render -o OUT.mp4`, run as the built binary; the
# file's sample entry, OpenCV's read-back and Chromium's <video> (tests/clients/video) check it.
# The children write video through OpenCV's videoio (and render through Mesa's GL): no leak check
# under ASan, as dqm_test's THIRD_PARTY_LEAKS.
if(TARGET dqm_video AND TARGET dqm_vision AND TARGET dqm_io)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  add_executable(apps_video_outputs_test ${CMAKE_CURRENT_LIST_DIR}/video_outputs_test.cpp)
  target_link_libraries(apps_video_outputs_test PRIVATE dqm_video dqm_vision dqm_io ${OpenCV_LIBS} GTest::gtest)
  target_include_directories(apps_video_outputs_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(apps_video_outputs_test PRIVATE DQM_DATA_DIR="${DQM_DATA_DIR}"
    DQM_SHARED_DIR="${DQM_SHARED_DIR}" DQM_HAVE_RENDER=$<BOOL:$<TARGET_EXISTS:dqm_render>>)
  dqm_warnings(apps_video_outputs_test)
  add_dependencies(apps_video_outputs_test dqmotion)
  add_test(NAME apps_video_outputs COMMAND apps_video_outputs_test --dqmotion=$<TARGET_FILE:dqmotion>)
  set_tests_properties(apps_video_outputs PROPERTIES TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
