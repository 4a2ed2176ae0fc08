# `dqmotion render` end to end (tests/render/cli/render_cli_test.cpp): runs the built command.
if(TARGET dqm_render AND TARGET dqmotion)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  set(_libs dqm_render dqm_geometry dqm_io ${OpenCV_LIBS})
  if(TARGET dqm_motion)
    list(APPEND _libs dqm_motion)
  endif()
  dqm_test(apps_render_cli SOURCES ${PROJECT_SOURCE_DIR}/tests/render/cli/render_cli_test.cpp
    LIBS ${_libs} THIRD_PARTY_LEAKS)
  target_include_directories(apps_render_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(apps_render_cli PRIVATE DQM_CLI="$<TARGET_FILE:dqmotion>"
    DQM_TEST_HAVE_MOTION=$<BOOL:$<TARGET_EXISTS:dqm_motion>>)
  add_dependencies(apps_render_cli dqmotion)
endif()
