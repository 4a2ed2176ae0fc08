# Precompiled headers (build time only; no source depends on them). Most of the build's CPU time is
# parsing the same third-party headers in every file: Eigen in every layer, CLI11 and spdlog in the
# apps, GoogleTest in the tests. Measured on one CLI file (cmd_design.cpp, -O3): 41 s without, 17 s
# with the CLI's header set (13 s to build it, once per target). DQM_PCH=OFF builds without them.
option(DQM_PCH "Build with precompiled third-party headers" ON)

set(DQM_PCH_STD <algorithm> <array> <cmath> <cstdio> <filesystem> <fstream> <functional> <map>
  <memory> <optional> <sstream> <stdexcept> <string> <string_view> <vector>)
set(DQM_PCH_EIGEN <Eigen/Dense> <Eigen/Geometry>)

# GCC 12 reports its middle-end false positives in std::string's inlined memcpy (-Warray-bounds,
# -Wstringop-overflow; GCC PR 105329, PR 105651) inside the standard headers when those come from a
# precompiled header: without one they are suppressed as system-header warnings. A target built
# with a precompiled header turns those two off (ASan and UBSan check bounds at run time).
function(dqm_pch_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>)
endfunction()

# Unity builds of the apps (build time only). Each app file includes the same large headers (CLI11,
# ImGui, the controller, Eigen), and even precompiled, loading and instantiating them is most of a
# file's compile time: the studio's 12 window files took about 120 s one by one and 24 s as two
# unity files (release, this machine). DQM_UNITY=OFF builds them one by one (the files are written
# to allow both: no two of a target's files define the same internal name).
option(DQM_UNITY "Build the apps as unity (jumbo) files" ON)
function(dqm_unity target batch)
  if(DQM_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
endfunction()

# dqm_pch(TARGET HEADERS...): the target's own files are compiled with HEADERS precompiled.
function(dqm_pch target)
  if(DQM_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
    dqm_pch_warnings(${target})
  endif()
endfunction()

# The tests share one precompiled header (built once, in dqm_test_pch) instead of one per test
# executable: dqm_test() reuses it. Created where the tests' compile options are in force.
function(dqm_test_pch_target)
  if(NOT DQM_PCH OR TARGET dqm_test_pch)
    return()
  endif()
  file(WRITE ${CMAKE_BINARY_DIR}/dqm_test_pch.cpp "// the tests' precompiled header's own file\n")
  add_library(dqm_test_pch OBJECT ${CMAKE_BINARY_DIR}/dqm_test_pch.cpp)
  target_link_libraries(dqm_test_pch PRIVATE GTest::gtest Eigen3::Eigen)
  dqm_warnings(dqm_test_pch)
  dqm_pch_warnings(dqm_test_pch)
  target_precompile_headers(dqm_test_pch PRIVATE <gtest/gtest.h> ${DQM_PCH_EIGEN} ${DQM_PCH_STD}
    <random>)
endfunction()
