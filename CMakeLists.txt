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
# Python bindings (python/): ON by default when pybind11 and Python 3 (with NumPy) are found.
# Debian's interpreter (whose python3-numpy and dist-packages the package is for), not one first
# in PATH (pyenv, a virtualenv); -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
# Off by default under the sanitizers and for the fuzz build: an ASan extension cannot be loaded
# into a plain python3, so there is nothing to test it with.
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND NOT DQM_BUILD_FUZZ
   AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_dqm_python_default ON)
else()
  set(_dqm_python_default OFF)
endif()
option(DQM_BUILD_PYTHON "Build the Python module dqmotion (needs pybind11, Python 3, NumPy)" ${_dqm_python_default})

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DqmWarnings)
include(DqmPch)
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

# Layers, in the direction data flows (design §2). Each folder registers its own target.
foreach(layer geometry motion synthesis capture io vision render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()

# Under the sanitizers (the asan preset) the libraries keep the preset's -O1, where the tests' hot
# code runs; the apps' and the tests' own files are built at -O0. ASan + UBSan at -O1 triples the
# compile time of header-only code (CLI11, GoogleTest: 23 s against 9 s per file for one CLI11
# App), and those files are most of the build; the checks are the same at -O0.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=address" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-O0)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()

if(DQM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(DQM_BUILD_TESTS)
  dqm_test_pch_target()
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
