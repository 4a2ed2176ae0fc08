# `dqmotion demo` end to end into a temporary folder: the files it lists exist and parse back.
# Tracking is left out here (apps_run_video covers the tracker); pictures are made when the
# render library is built and a headless context opens, else the demo says it skipped them.
# Included by tests/apps/CMakeLists.txt (registers the test) and run as its script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME apps_demo
    COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_demo
            -P ${CMAKE_CURRENT_LIST_FILE})
  # the demo draws its pictures in its own process (Mesa's llvmpipe keeps allocations LSan calls
  # leaks): leak checking off, the other sanitizer checks on, as for every test that renders
  set_tests_properties(apps_demo PROPERTIES TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  return()
endif()

file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${DQMOTION} demo -o ${WORK}/demo --no-tracking
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dqmotion demo: exit ${rc}\n${out}\n${err}")
endif()
foreach(want "Wrote [0-9]+ files under" "How to open them" "Paper table table_3_1_planar"
             "Built-in landmark recording" "skipped: tracking the sample video")
  if(NOT out MATCHES "${want}")
    message(FATAL_ERROR "demo output lacks '${want}':\n${out}")
  endif()
endforeach()
# every file the demo listed exists; the data files parse back through `dqmotion export`
string(REGEX MATCHALL "\n  [^ \n][^\n]*" listed "${out}")
set(n 0)
foreach(l ${listed})
  string(STRIP "${l}" f)
  if(f MATCHES "^skipped:" OR f MATCHES " " OR NOT f MATCHES "/")
    continue()
  endif()
  if(NOT EXISTS ${WORK}/demo/${f})
    message(FATAL_ERROR "demo listed ${f} but it does not exist")
  endif()
  math(EXPR n "${n} + 1")
  # parse back every session, TRC and seed file, and the first CSV of each folder
  get_filename_component(folder "${f}" DIRECTORY)
  set(check FALSE)
  if(f MATCHES "\\.(json|trc|txt)$")
    set(check TRUE)
  elseif(f MATCHES "\\.csv$" AND NOT csv_checked_${folder})
    set(check TRUE)
    set(csv_checked_${folder} TRUE)
  endif()
  if(check)
    execute_process(COMMAND ${DQMOTION} export ${WORK}/demo/${f} -o ${WORK}/check/${n}.json
                    RESULT_VARIABLE rc2 OUTPUT_VARIABLE o2 ERROR_VARIABLE e2)
    if(NOT rc2 EQUAL 0)
      message(FATAL_ERROR "demo file ${f} does not parse back: ${o2}${e2}")
    endif()
  endif()
endforeach()
if(n LESS 40)
  message(FATAL_ERROR "demo listed only ${n} files:\n${out}")
endif()
foreach(f tables/table_3_1_planar/session.json tables/table_4_2_spine/table_4_2_spine-bspline-p3.csv
          arm_raise/session.json arm_raise/joints.trc arm_raise/right-upper-arm-key-positions.csv
          arm_raise/limb-motions.png arm_raise/limb-motions.svg tables/table_4_2_spine/motions.svg)
  if(NOT EXISTS ${WORK}/demo/${f})
    message(FATAL_ERROR "demo did not write ${f}")
  endif()
endforeach()
