add_library(dqm_motion bspline.cpp banded.cpp fitting.cpp motion.cpp)
add_library(dqmotion::motion ALIAS dqm_motion)
target_include_directories(dqm_motion PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqm_motion PUBLIC dqm_geometry)
dqm_warnings(dqm_motion)
