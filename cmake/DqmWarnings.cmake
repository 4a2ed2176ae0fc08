# Warnings as errors for the project's own code (not for third-party headers).
function(dqm_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> -Werror)
  # -Wno-restrict: GCC 12 false positives in std::string concatenation (GCC PR 105329); GCC only
  # (clang, which builds the fuzz targets, has no such warning and refuses the option)
endfunction()

# A GoogleTest executable registered with CTest.
# Usage: dqm_test(NAME SOURCES... LIBS ... [THIRD_PARTY_LEAKS])
# THIRD_PARTY_LEAKS: the test loads code that leaks from modules it unloads before exit (Mesa's GL
# driver, OpenCV's videoio plugins and camera probes), which LeakSanitizer reports as
# "<unknown module>" and no suppression can match; such tests keep ASan and UBSan but run without
# the leak check. Everything else keeps it (tests/sanitizers/lsan.supp lists the third-party
# libraries whose leaks can be matched).
function(dqm_test name)
  cmake_parse_arguments(T "THIRD_PARTY_LEAKS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    DQM_SHARED_DIR="${DQM_SHARED_DIR}" DQM_DATA_DIR="${DQM_DATA_DIR}"
    DQM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  dqm_warnings(${name})
  if(TARGET dqm_test_pch)
    target_precompile_headers(${name} REUSE_FROM dqm_test_pch)
    dqm_pch_warnings(${name})
  endif()
  set(props TIMEOUT 300)
  if(T_THIRD_PARTY_LEAKS)
    list(APPEND props ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()
