# SIGINT / SIGTERM during `dqmotion track`, `run` and `capture` (issue 19 item 3), and `track` on
# damaged media (item 10): real runs of the built binary.
if(TARGET dqm_vision AND TARGET dqm_io AND TARGET dqm_capture)
  foreach(t interrupt track_media)
    add_executable(apps_${t}_test ${CMAKE_CURRENT_LIST_DIR}/${t}_test.cpp)
    target_link_libraries(apps_${t}_test PRIVATE dqm_vision dqm_capture dqm_io dqm_geometry GTest::gtest)
    target_include_directories(apps_${t}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    dqm_warnings(apps_${t}_test)
    add_dependencies(apps_${t}_test dqmotion)
    add_test(NAME apps_${t} COMMAND apps_${t}_test --dqmotion=$<TARGET_FILE:dqmotion>)
    set_tests_properties(apps_${t} PROPERTIES TIMEOUT 900)
  endforeach()
  # the interrupted `track` and `run` children write the overlay video through OpenCV's videoio:
  # no leak check under ASan (as dqm_test's THIRD_PARTY_LEAKS)
  set_tests_properties(apps_interrupt PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
