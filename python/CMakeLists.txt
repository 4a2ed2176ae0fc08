# dqmotion Python bindings (issue 16 item 3): the extension _dqmotion and the package dqmotion,
# built into ${CMAKE_BINARY_DIR}/python/dqmotion so that
#   PYTHONPATH=build/release/python python3 -c 'import dqmotion'
# works from the build tree; installed under ${DQM_PYTHON_INSTALL_DIR}/dqmotion.
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(DQM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the dqmotion Python package is installed, relative to the prefix")

set(_dqm_py_libs dqm_geometry dqm_motion dqm_capture dqm_io)
set(_dqm_py_sources src/module.cpp src/geometry.cpp src/motion.cpp src/capture.cpp src/io.cpp src/track.cpp)
if(TARGET dqm_vision)
  list(APPEND _dqm_py_libs dqm_vision)
endif()
# The static libraries go into a shared object: position-independent code.
set_target_properties(${_dqm_py_libs} PROPERTIES POSITION_INDEPENDENT_CODE ON)

# No LTO (pybind11 adds it to Release builds): the link stays as fast as the rest of the tree.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(_dqmotion MODULE ${_dqm_py_sources})
target_link_libraries(_dqmotion PRIVATE ${_dqm_py_libs})
if(TARGET dqm_vision)
  target_compile_definitions(_dqmotion PRIVATE DQM_HAVE_VISION=1)
endif()
dqm_warnings(_dqmotion)
dqm_pch(_dqmotion <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h> ${DQM_PCH_EIGEN} ${DQM_PCH_STD})
set(_dqm_py_out ${CMAKE_BINARY_DIR}/python/dqmotion)
set_target_properties(_dqmotion PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_dqm_py_out})

# The pure-Python part of the package, copied beside the extension.
file(GLOB _dqm_py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dqmotion/*.py)
set(_dqm_py_copies)
foreach(f ${_dqm_py_files})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${_dqm_py_out}/${n}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${_dqm_py_out}/${n}
    DEPENDS ${f} COMMENT "dqmotion Python package: ${n}")
  list(APPEND _dqm_py_copies ${_dqm_py_out}/${n})
endforeach()
add_custom_target(dqmotion_python ALL DEPENDS ${_dqm_py_copies})
add_dependencies(_dqmotion dqmotion_python)

install(TARGETS _dqmotion LIBRARY DESTINATION ${DQM_PYTHON_INSTALL_DIR}/dqmotion)
install(FILES ${_dqm_py_files} DESTINATION ${DQM_PYTHON_INSTALL_DIR}/dqmotion)

# The pytest suite as one CTest test. Not under sanitizers: an ASan extension cannot be loaded
# into a plain python3.
if(DQM_BUILD_TESTS AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE _dqm_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_dqm_no_pytest)
    message(WARNING "python3-pytest is not installed: the test python_pytest is not registered")
  else()
    set(_dqm_cli "")
    if(TARGET dqmotion)
      set(_dqm_cli $<TARGET_FILE:dqmotion>)
    endif()
    add_test(NAME python_pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DQM_CLI=${_dqm_cli};DQM_DATA_DIR=${DQM_DATA_DIR};DQM_SHARED_DIR=${DQM_SHARED_DIR}")
  endif()
endif()
