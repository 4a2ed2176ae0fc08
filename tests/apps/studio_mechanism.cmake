# dqmotion-studio's Mechanism section (issue 18 item 5) driven without a window
# (tests/render/studio/mechanism_test.cpp).
if(TARGET dqm_studio_core)
  dqm_test(apps_studio_mechanism SOURCES ${PROJECT_SOURCE_DIR}/tests/render/studio/mechanism_test.cpp
    LIBS dqm_studio_core)
  target_include_directories(apps_studio_mechanism PRIVATE ${PROJECT_SOURCE_DIR}/tests/render
    ${PROJECT_SOURCE_DIR}/tests)
endif()
# The real application under Xvfb (tests/render/studio/with_xvfb.sh): the Mechanism section's
# script actions on the paper's spatial Table 3.2, then a screenshot: the run succeeds, says what
# it synthesized, and the PNG is written. The studio loads Mesa's GL: no leak check under ASan.
if(TARGET dqmotion-studio AND NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME apps_studio_mechanism_screenshot
    COMMAND ${CMAKE_COMMAND} -DSTUDIO=$<TARGET_FILE:dqmotion-studio>
            -DXVFB=${PROJECT_SOURCE_DIR}/tests/render/studio/with_xvfb.sh
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_studio_mechanism_screenshot
            -DTABLE=${PROJECT_SOURCE_DIR}/data/paper_tables/table_3_2_spatial.csv
            -P ${CMAKE_CURRENT_LIST_DIR}/studio_mechanism_screenshot.cmake)
  set_tests_properties(apps_studio_mechanism_screenshot PROPERTIES TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
