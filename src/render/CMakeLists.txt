# render: OpenGL 3.3 scene, meshes, orbit camera, headless EGL rendering, PNG/MP4, plots (SPEC §2).

# video: the one MP4 (H.264) writer of every video dqmotion writes (dqm/render/video_writer.hpp);
# OpenCV's videoio and io's AtomicFile, no GL, so the tracker's overlay has it without the GUI.
if(DQM_BUILD_GUI OR DQM_BUILD_VISION)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
  add_library(video video_writer.cpp)
  add_library(dqm::video ALIAS video)
  target_include_directories(video PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_include_directories(video SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(video PUBLIC ${OpenCV_LIBS} PRIVATE io)
  dqm_warnings(video)
endif()

if(NOT DQM_BUILD_GUI)
  return()
endif()
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(render color.cpp image.cpp camera.cpp mesh.cpp scene.cpp plot.cpp drawing.cpp figure.cpp renderer.cpp
  offscreen.cpp)
add_library(dqm::render ALIAS render)
target_include_directories(render PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(render PUBLIC geometry video PRIVATE OpenGL::OpenGL OpenGL::EGL ${OpenCV_LIBS})
foreach(lib capture motion)
  if(TARGET ${lib})
    target_link_libraries(render PUBLIC ${lib})
  endif()
endforeach()
dqm_warnings(render)
