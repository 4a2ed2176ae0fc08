cmake_minimum_required(VERSION 3.25)
project(dqmotion VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DQM_BUILD_TESTS "Build the unit tests" ON)
option(DQM_BUILD_BENCH "Build the benchmarks" ON)
option(DQM_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(DQM_BUILD_GUI "Build the studio and the renderer (needs GLFW, ImGui, EGL)" ON)
option(DQM_BUILD_VISION "Build the tracker (needs OpenCV, XNNPACK, flatbuffers)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DqmWarnings)
include(GNUInstallDirs)
# Where the Python module (python/) is installed, relative to the prefix (Debian's layout).
set(DQM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Install folder of the Python module, relative to CMAKE_INSTALL_PREFIX")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(DQM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where the paper tables live: DQM_SHARED_DIR/data/paper_tables/. The shared/ folder beside the
# checkout when there is one, else this repo (data/paper_tables/ holds a copy of the four tables).
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/paper_tables")
  get_filename_component(_dqm_shared "${CMAKE_CURRENT_SOURCE_DIR}/../shared" ABSOLUTE)
else()
  set(_dqm_shared "${CMAKE_CURRENT_SOURCE_DIR}")
endif()
set(DQM_SHARED_DIR "${_dqm_shared}" CACHE PATH "Folder whose data/paper_tables/ holds the paper tables")
set(DQM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "Path to the repo's own data")

# Layers, in the direction data flows (SPEC §2). Each folder registers its own target.
foreach(layer geometry motion synthesis capture io vision render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()

if(DQM_BUILD_TESTS)
  foreach(layer geometry motion synthesis capture io vision render apps reliability)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${layer}/CMakeLists.txt)
      add_subdirectory(tests/${layer})
    endif()
  endforeach()
endif()

if(DQM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(DQM_BUILD_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# cmake --install, the package config, pkg-config and CPack (docs/install.md)
include(DqmInstall)
