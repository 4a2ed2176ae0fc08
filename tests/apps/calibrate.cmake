# `dqmotion calibrate` end to end (calibrate_test.cpp) on synthetic chessboard pictures of a camera
# with known intrinsics, and the shared --calibration / --fov options (apps/dqmotion/camera_options).
if(TARGET dqm_vision AND TARGET dqm_io AND TARGET dqm_capture)
  find_package(CLI11 REQUIRED)
  add_executable(apps_calibrate_test ${CMAKE_CURRENT_LIST_DIR}/calibrate_test.cpp
    ${PROJECT_SOURCE_DIR}/apps/dqmotion/camera_options.cpp)
  target_link_libraries(apps_calibrate_test PRIVATE dqm_vision dqm_io dqm_capture dqm_geometry CLI11::CLI11 GTest::gtest)
  target_include_directories(apps_calibrate_test PRIVATE ${PROJECT_SOURCE_DIR}/tests
    ${PROJECT_SOURCE_DIR}/tests/vision ${PROJECT_SOURCE_DIR}/apps/dqmotion)
  target_compile_definitions(apps_calibrate_test PRIVATE
    DQM_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  dqm_warnings(apps_calibrate_test)
  add_dependencies(apps_calibrate_test dqmotion)
  add_test(NAME apps_calibrate COMMAND apps_calibrate_test --dqmotion=$<TARGET_FILE:dqmotion>)
  # OpenCV's videoio plugins leak at exit (see dqm_test's THIRD_PARTY_LEAKS)
  set_tests_properties(apps_calibrate PROPERTIES TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
