# The command-line tool. Each subcommand lives in its own cmd_*.cpp and registers itself
# (see command.hpp); the executable is everything in this folder.
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)  # the CLI's diagnostics: --quiet / --verbose (command.hpp)
file(GLOB DQM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dqmotion ${DQM_CLI_SOURCES})
target_link_libraries(dqmotion PRIVATE CLI11::CLI11 spdlog::spdlog dqm_cli_common dqm_geometry dqm_io)
target_compile_definitions(dqmotion PRIVATE DQM_VERSION="${PROJECT_VERSION}")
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
dqm_pch(dqmotion <CLI/CLI.hpp> <spdlog/spdlog.h> ${DQM_PCH_EIGEN} ${DQM_PCH_STD} <iostream>)
dqm_unity(dqmotion 6)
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

# Bash completion and the man page, generated from the built binary (issue 16 item 4); installed
# by cmake/DqmInstall.cmake. The binary runs here without the leak check (it may load OpenCV).
set(DQM_RUN_BUILT ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dqmotion.bash-completion
  COMMAND ${DQM_RUN_BUILT} $<TARGET_FILE:dqmotion> --bash-completion > dqmotion.bash-completion
  DEPENDS dqmotion WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Generating the bash completion of dqmotion")
set(DQM_DOC_OUTPUTS ${CMAKE_CURRENT_BINARY_DIR}/dqmotion.bash-completion)
find_program(DQM_HELP2MAN help2man)
if(DQM_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dqmotion.1
    COMMAND ${DQM_RUN_BUILT} ${DQM_HELP2MAN} --no-info --no-discard-stderr
      "--name=webcam motion capture and rational motion design with dual quaternions"
      --output=dqmotion.1 $<TARGET_FILE:dqmotion>
    DEPENDS dqmotion WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "Generating the man page of dqmotion (help2man)")
  list(APPEND DQM_DOC_OUTPUTS ${CMAKE_CURRENT_BINARY_DIR}/dqmotion.1)
else()
  message(STATUS "help2man not found: no man page for dqmotion (Debian package help2man)")
endif()
add_custom_target(dqmotion_docs ALL DEPENDS ${DQM_DOC_OUTPUTS})
