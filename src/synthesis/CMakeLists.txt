# Mechanism synthesis (issue 18): pure (geometry + motion, Eigen); no I/O.
add_library(synthesis planar.cpp four_bar.cpp spherical.cpp)
add_library(dqm::synthesis ALIAS synthesis)
target_include_directories(synthesis PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(synthesis PUBLIC geometry motion)
dqm_warnings(synthesis)
