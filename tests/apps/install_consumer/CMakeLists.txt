# A project that uses an installed dqmotion (tests/apps/install_check.sh copies this folder alone
# to a temporary directory; CMAKE_PREFIX_PATH names the install prefix).
#   -DDQM_COMPONENTS="geometry;io;..."   what to ask find_package for (all must resolve)
cmake_minimum_required(VERSION 3.25)
project(dqmotion_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dqmotion 0.1 REQUIRED COMPONENTS ${DQM_COMPONENTS})
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE dqmotion::io dqmotion::geometry)
# every component asked for links (its dependencies, found by dqmotionConfig.cmake, resolve)
add_executable(consumer_all consumer.cpp)
list(TRANSFORM DQM_COMPONENTS PREPEND dqmotion:: OUTPUT_VARIABLE all)
target_link_libraries(consumer_all PRIVATE ${all})
