# render: OpenGL 3.3 scene, meshes, orbit camera, headless EGL rendering, PNG/MP4, plots (design §2).

# video: the one MP4 (H.264) writer of every video dqmotion writes (dqm/render/video_writer.hpp);
# OpenCV's videoio and io's AtomicFile, no GL, so the tracker's overlay has it without the GUI.
if(DQM_BUILD_GUI OR DQM_BUILD_VISION)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
  add_library(dqm_video video_writer.cpp)
  add_library(dqmotion::video ALIAS dqm_video)
  target_include_directories(dqm_video PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(dqm_video SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(dqm_video PUBLIC ${OpenCV_LIBS} PRIVATE dqm_io)
  dqm_warnings(dqm_video)
endif()

if(NOT DQM_BUILD_GUI)
  return()
endif()
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(dqm_render color.cpp image.cpp camera.cpp mesh.cpp scene.cpp plot.cpp drawing.cpp figure.cpp renderer.cpp
  offscreen.cpp)
add_library(dqmotion::render ALIAS dqm_render)
target_include_directories(dqm_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqm_render PUBLIC dqm_geometry dqm_video PRIVATE OpenGL::OpenGL OpenGL::EGL ${OpenCV_LIBS})
foreach(lib dqm_capture dqm_motion)
  if(TARGET ${lib})
    target_link_libraries(dqm_render PUBLIC ${lib})
  endif()
endforeach()
dqm_warnings(dqm_render)
dqm_pch(dqm_render <opencv2/core.hpp> <opencv2/imgproc.hpp> ${DQM_PCH_EIGEN} ${DQM_PCH_STD})
