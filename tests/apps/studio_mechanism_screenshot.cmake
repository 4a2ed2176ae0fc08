# Run by apps_studio_mechanism_screenshot (tests/apps/studio_mechanism.cmake) as cmake -P: the
# studio synthesizes a spherical four-bar from Table 3.2 by script and saves a screenshot.
if(NOT CMAKE_SCRIPT_MODE_FILE)
  return()  # included by the folder's glob: the test is added by studio_mechanism.cmake
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/script.txt "import ${TABLE}
synthesize
mechanism-animate off
mechanism-pick 1
mechanism-phase 0.3
save-session ${WORK}/session.json
frames 3
")
execute_process(COMMAND ${CMAKE_COMMAND} -E env XVFB_SCREEN=1600x2400x24 ${XVFB} ${STUDIO} --no-journal --size 1600x2300 --script ${WORK}/script.txt
                        --screenshot ${WORK}/shot.png
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 240)
if(rc EQUAL 4)
  message(STATUS "skipped: ${err}")  # no Xvfb
  return()
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "studio exit ${rc}:\n${out}\n${err}")
endif()
string(FIND "${out}${err}" "spherical four-bar candidates from 8 key positions" at)
if(at LESS 0)
  message(FATAL_ERROR "the studio did not say what it synthesized:\n${out}\n${err}")
endif()
if(NOT EXISTS ${WORK}/shot.png)
  message(FATAL_ERROR "no screenshot")
endif()
file(READ ${WORK}/shot.png head LIMIT 4 HEX)
if(NOT head STREQUAL "89504e47")
  message(FATAL_ERROR "the screenshot is not a PNG (${head})")
endif()
file(READ ${WORK}/session.json J)
string(JSON kind GET "${J}" mechanism kind)
if(NOT kind STREQUAL "spherical-four-bar")
  message(FATAL_ERROR "the session's mechanism: ${kind}")
endif()
