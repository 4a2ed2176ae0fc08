# The studio's body exports (issue 14 item 6; tests/render/studio/export_body_test.cpp): the
# controller's `export-body` writes .bvh, .mot/.sto and the 33-landmark .trc byte for byte as
# `dqmotion export` does (the test runs the CLI), and refuses what the data cannot fill.
if(TARGET dqm_studio_core AND TARGET dqmotion)
  dqm_test(apps_studio_export_body SOURCES ${PROJECT_SOURCE_DIR}/tests/render/studio/export_body_test.cpp
    LIBS dqm_studio_core)
  target_include_directories(apps_studio_export_body PRIVATE ${PROJECT_SOURCE_DIR}/tests/render
    ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(apps_studio_export_body PRIVATE DQMOTION="$<TARGET_FILE:dqmotion>")
  add_dependencies(apps_studio_export_body dqmotion)
endif()
