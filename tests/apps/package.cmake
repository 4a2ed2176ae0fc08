# The Debian package (issue 16 item 2): CPack's .deb unpacked with dpkg -x into a scratch root,
# ldd-checked, its dqmotion demo run (tests/apps/package_check.sh does the work). Release builds
# only (see install.cmake), and only where dpkg-deb and dpkg-shlibdeps exist.
find_program(DQM_BASH bash)
find_program(DQM_DPKG_DEB dpkg-deb)
find_program(DQM_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize"
   AND DQM_BASH AND DQM_DPKG_DEB AND DQM_DPKG_SHLIBDEPS)
  add_test(NAME apps_package COMMAND ${DQM_BASH} ${CMAKE_CURRENT_LIST_DIR}/package_check.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(apps_package PROPERTIES TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
else()
  message(STATUS "apps_package not registered: needs a Release build (no sanitizers), dpkg-deb and dpkg-shlibdeps")
endif()
