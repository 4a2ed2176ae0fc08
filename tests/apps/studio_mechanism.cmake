# dqmotion-studio's Mechanism section (issue 18 item 5) driven without a window
# (tests/render/studio/mechanism_test.cpp).
if(TARGET studio_core)
  dqm_test(apps_studio_mechanism SOURCES ${PROJECT_SOURCE_DIR}/tests/render/studio/mechanism_test.cpp
    LIBS studio_core)
  target_include_directories(apps_studio_mechanism PRIVATE ${PROJECT_SOURCE_DIR}/tests/render
    ${PROJECT_SOURCE_DIR}/tests)
endif()
