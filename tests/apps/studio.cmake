# dqmotion-studio: the controller driven without a window (tests/render/studio/controller_test.cpp)
# and the real application under Xvfb with a script (tests/render/studio/studio_app_test.cpp); the
# live input (camera / video off the UI thread, the camera recording) without a window
# (tests/render/studio/live_test.cpp).
if(TARGET dqm_studio_core)
  dqm_test(apps_studio_controller SOURCES ${PROJECT_SOURCE_DIR}/tests/render/studio/controller_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/render/studio/segments_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/render/studio/collaborators_test.cpp LIBS dqm_studio_core)
  target_include_directories(apps_studio_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/render
    ${PROJECT_SOURCE_DIR}/tests)
endif()
if(TARGET dqmotion-studio AND EXISTS ${PROJECT_SOURCE_DIR}/tests/render/studio/studio_app_test.cpp)
  dqm_test(apps_studio_app SOURCES ${PROJECT_SOURCE_DIR}/tests/render/studio/studio_app_test.cpp
    LIBS dqm_studio_core THIRD_PARTY_LEAKS)
  target_include_directories(apps_studio_app PRIVATE ${PROJECT_SOURCE_DIR}/tests/render
    ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(apps_studio_app PRIVATE DQM_STUDIO="$<TARGET_FILE:dqmotion-studio>"
    DQM_WITH_XVFB="${PROJECT_SOURCE_DIR}/tests/render/studio/with_xvfb.sh")
  add_dependencies(apps_studio_app dqmotion-studio)
  if(TARGET dqm_studio_live)
    target_link_libraries(apps_studio_app PRIVATE dqm_studio_live)
    target_compile_definitions(apps_studio_app PRIVATE DQM_HAVE_LIVE=1)
  endif()
endif()
if(TARGET dqm_studio_live)
  dqm_test(apps_studio_live SOURCES ${PROJECT_SOURCE_DIR}/tests/render/studio/live_test.cpp
    LIBS dqm_studio_live THIRD_PARTY_LEAKS)
  target_include_directories(apps_studio_live PRIVATE ${PROJECT_SOURCE_DIR}/tests/render
    ${PROJECT_SOURCE_DIR}/tests)
endif()
