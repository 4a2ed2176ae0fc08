# dqmotion-studio: the desktop application (issue 7). The state lives in studio_core (the
# controller, tested without a window); main.cpp is the Dear ImGui + GLFW + OpenGL 3.3 shell.
if(NOT (TARGET dqm_render AND TARGET dqm_capture AND TARGET dqm_motion AND TARGET dqm_io))
  message(STATUS "dqmotion-studio: needs render, capture, motion and io; not built")
  return()
endif()
add_library(dqm_studio_core STATIC controller.cpp controller_script.cpp script_actions.cpp motion_cache.cpp playback.cpp
  recording_journal.cpp recording_session.cpp depth_meter.cpp views.cpp cameras.cpp mechanism.cpp mechanism_actions.cpp video_overlay.cpp
  segments.cpp export_body.cpp)
target_include_directories(dqm_studio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dqm_studio_core PUBLIC dqm_render dqm_capture dqm_motion dqm_io dqm_geometry dqm_synthesis)
dqm_warnings(dqm_studio_core)
dqm_pch(dqm_studio_core ${DQM_PCH_EIGEN} ${DQM_PCH_STD})
dqm_unity(dqm_studio_core 6)

# The live input (camera / video tracked off the UI thread, the camera recording as MP4), when the
# tracker is built: its own library so tests drive it without a window.
if(TARGET dqm_vision)
  add_library(dqm_studio_live STATIC live.cpp)
  target_include_directories(dqm_studio_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dqm_studio_live PUBLIC dqm_vision dqm_video dqm_capture dqm_io)
  dqm_warnings(dqm_studio_live)
endif()

# bench/driver_studio.cpp (added later by bench/) drives the controller: link it once it exists.
function(_dqm_link_studio_bench)
  if(TARGET driver_studio)
    target_link_libraries(driver_studio PRIVATE dqm_studio_core)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _dqm_link_studio_bench)

if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(CLI11 REQUIRED)
# main.cpp: the frame loop and the script; app.cpp: the window (ui.hpp); one file per pane; the
# live input behind one interface (live_input.hpp): live_input.cpp with the tracker, else
# no_live_input.cpp.
add_executable(dqmotion-studio main.cpp options.cpp app.cpp video_pane.cpp skeleton_pane.cpp motion_pane.cpp
  plots_pane.cpp control_box.cpp dialogs.cpp mechanism_pane.cpp segment_pane.cpp)
target_link_libraries(dqmotion-studio PRIVATE dqm_studio_core PkgConfig::IMGUI glfw OpenGL::OpenGL
  ${CMAKE_DL_LIBS} CLI11::CLI11 dqm_cli_common)
target_compile_definitions(dqmotion-studio PRIVATE DQM_VERSION="${PROJECT_VERSION}")
if(TARGET dqm_studio_live)
  target_sources(dqmotion-studio PRIVATE live_input.cpp)
  target_link_libraries(dqmotion-studio PRIVATE dqm_studio_live dqm_vision)
else()
  target_sources(dqmotion-studio PRIVATE no_live_input.cpp)
endif()
dqm_warnings(dqmotion-studio)
dqm_pch(dqmotion-studio <CLI/CLI.hpp> <imgui.h> ${DQM_PCH_EIGEN} ${DQM_PCH_STD})
dqm_unity(dqmotion-studio 6)

# The bash completion (apps/common/completion.hpp) and the man page, from the built binary's
# --bash-completion and --help (help2man); installed by cmake/DqmInstall.cmake.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dqmotion-studio.bash-completion
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 $<TARGET_FILE:dqmotion-studio>
    --bash-completion > dqmotion-studio.bash-completion
  DEPENDS dqmotion-studio WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Generating the bash completion of dqmotion-studio")
add_custom_target(dqmotion_studio_completion ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/dqmotion-studio.bash-completion)
find_program(DQM_HELP2MAN help2man)
if(DQM_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dqmotion-studio.1
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 ${DQM_HELP2MAN} --no-info --no-discard-stderr
      "--name=desktop studio of dqmotion: capture, design and export motions"
      --output=dqmotion-studio.1 $<TARGET_FILE:dqmotion-studio>
    DEPENDS dqmotion-studio WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "Generating the man page of dqmotion-studio (help2man)")
  add_custom_target(dqmotion_studio_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/dqmotion-studio.1)
endif()
