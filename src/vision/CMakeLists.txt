# vision: TFLite reader, XNNPACK execution, the Holistic tracker, frame sources (design §2, §5).
if(NOT DQM_BUILD_VISION)
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)  # calib3d: calibration.cpp
find_package(Threads REQUIRED)
find_path(XNNPACK_INCLUDE_DIR xnnpack.h REQUIRED)
find_library(XNNPACK_LIBRARY XNNPACK REQUIRED)
find_library(PTHREADPOOL_LIBRARY pthreadpool REQUIRED)
find_path(FLATBUFFERS_INCLUDE_DIR flatbuffers/flatbuffers.h REQUIRED)  # header-only use

file(GLOB DQM_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dqm_vision ${DQM_VISION_SOURCES})
add_library(dqmotion::vision ALIAS dqm_vision)
target_include_directories(dqm_vision PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(dqm_vision SYSTEM PRIVATE ${XNNPACK_INCLUDE_DIR} ${FLATBUFFERS_INCLUDE_DIR})
target_link_libraries(dqm_vision PUBLIC ${OpenCV_LIBS} dqm_geometry Threads::Threads
  PRIVATE ${XNNPACK_LIBRARY} ${PTHREADPOOL_LIBRARY})
target_include_directories(dqm_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
if(TARGET dqm_capture)
  target_link_libraries(dqm_vision PUBLIC dqm_capture)
endif()
dqm_warnings(dqm_vision)
dqm_pch(dqm_vision <opencv2/core.hpp> <opencv2/imgproc.hpp> ${DQM_PCH_EIGEN} ${DQM_PCH_STD})
