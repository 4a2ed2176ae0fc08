# dqmotion-studio: the desktop application (issue 7). The state lives in studio_core (the
# controller, tested without a window); main.cpp is the Dear ImGui + GLFW + OpenGL 3.3 shell.
if(NOT (TARGET render AND TARGET capture AND TARGET motion AND TARGET io))
  message(STATUS "dqmotion-studio: needs render, capture, motion and io; not built")
  return()
endif()
add_library(studio_core STATIC controller.cpp cameras.cpp video_overlay.cpp)
target_include_directories(studio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(studio_core PUBLIC render capture motion io geometry)
dqm_warnings(studio_core)

# The live input (camera / video tracked off the UI thread, the camera recording as MP4), when the
# tracker is built: its own library so tests drive it without a window.
if(TARGET vision)
  add_library(studio_live STATIC live.cpp)
  target_include_directories(studio_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(studio_live PUBLIC vision video capture io)
  dqm_warnings(studio_live)
endif()

# bench/driver_studio.cpp (added later by bench/) drives the controller: link it once it exists.
function(_dqm_link_studio_bench)
  if(TARGET driver_studio)
    target_link_libraries(driver_studio PRIVATE studio_core)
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
add_executable(dqmotion-studio main.cpp)
target_link_libraries(dqmotion-studio PRIVATE studio_core PkgConfig::IMGUI glfw OpenGL::OpenGL
  ${CMAKE_DL_LIBS})
if(TARGET studio_live)
  target_link_libraries(dqmotion-studio PRIVATE studio_live vision)
  target_compile_definitions(dqmotion-studio PRIVATE DQM_HAVE_VISION=1)
endif()
dqm_warnings(dqmotion-studio)
