# What both apps share: the bash completion generated from a CLI11 definition (completion.hpp).
find_package(CLI11 REQUIRED)
add_library(dqm_cli_common STATIC completion.cpp)
target_include_directories(dqm_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dqm_cli_common PUBLIC CLI11::CLI11)
dqm_warnings(dqm_cli_common)
