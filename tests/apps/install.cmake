# The installed tree (issue 16 item 1): install to a scratch prefix, consumers built with
# find_package(dqmotion) and pkg-config from outside the source tree, no build or source path in
# any installed binary (tests/apps/install_check.sh does the work).
find_program(DQM_BASH bash)
find_program(DQM_STRINGS strings)
find_program(DQM_PKG_CONFIG pkg-config)
# Release builds only: the sanitizer and debug presets put debug information (with its source
# paths) and sanitizer runtimes into the libraries, which a plain consumer cannot link.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize"
   AND DQM_BASH AND DQM_STRINGS AND DQM_PKG_CONFIG AND CMAKE_GENERATOR STREQUAL "Ninja")
  add_test(NAME apps_install
    COMMAND ${DQM_BASH} ${CMAKE_CURRENT_LIST_DIR}/install_check.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  # installed binaries may render (demo) and load OpenCV's videoio: no leak check (DqmWarnings.cmake)
  set_tests_properties(apps_install PROPERTIES TIMEOUT 900
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
else()
  message(STATUS "apps_install not registered: needs a Release build (no sanitizers), bash, strings, pkg-config and Ninja")
endif()
