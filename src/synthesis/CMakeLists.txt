# Mechanism synthesis (issue 18): pure (geometry + motion, Eigen); no I/O.
add_library(dqm_synthesis planar.cpp four_bar.cpp spherical.cpp)
add_library(dqmotion::synthesis ALIAS dqm_synthesis)
target_include_directories(dqm_synthesis PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqm_synthesis PUBLIC dqm_geometry dqm_motion)
dqm_warnings(dqm_synthesis)
