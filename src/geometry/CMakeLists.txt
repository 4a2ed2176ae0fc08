add_library(dqm_geometry quaternion.cpp dual_quaternion.cpp euler.cpp pose_distance.cpp)
add_library(dqmotion::geometry ALIAS dqm_geometry)
target_include_directories(dqm_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqm_geometry PUBLIC Eigen3::Eigen)
dqm_warnings(dqm_geometry)
