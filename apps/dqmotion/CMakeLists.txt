# The command-line tool. Each subcommand lives in its own cmd_*.cpp and registers itself
# (see command.hpp); the executable is everything in this folder.
find_package(CLI11 REQUIRED)
file(GLOB DQM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dqmotion ${DQM_CLI_SOURCES})
target_link_libraries(dqmotion PRIVATE CLI11::CLI11 dqm_geometry dqm_io)
foreach(lib dqm_motion dqm_synthesis dqm_capture dqm_vision dqm_video dqm_render)
  if(TARGET ${lib})
    target_link_libraries(dqmotion PRIVATE ${lib})
    string(REGEX REPLACE "^dqm_" "" layer ${lib})
    string(TOUPPER ${layer} LIB)
    target_compile_definitions(dqmotion PRIVATE DQM_HAVE_${LIB}=1)
  endif()
endforeach()
# No source or build path is compiled in: the binary finds its data at run time (data_dir.hpp).
dqm_warnings(dqmotion)
# `dqmotion view`: the page template and script (data/viewer/) embedded at build time
set(DQM_VIEWER_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
add_custom_command(OUTPUT ${DQM_VIEWER_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DHTML=${PROJECT_SOURCE_DIR}/data/viewer/viewer.html
    -DJS=${PROJECT_SOURCE_DIR}/data/viewer/viewer.js -DOUT=${DQM_VIEWER_ASSETS}
    -P ${PROJECT_SOURCE_DIR}/data/viewer/embed.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/data/viewer/viewer.html ${PROJECT_SOURCE_DIR}/data/viewer/viewer.js
    ${PROJECT_SOURCE_DIR}/data/viewer/embed.cmake
  COMMENT "Embedding the viewer page (data/viewer/)")
target_sources(dqmotion PRIVATE ${DQM_VIEWER_ASSETS})
