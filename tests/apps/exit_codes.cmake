# Exit codes, one table for every subcommand (README.md "Exit codes", apps/dqmotion/command.hpp;
# issue 13 item 6): in each of calibrate, track, capture, design, export, render, run, demo,
# synthesize, view and models
#   a missing input                     -> 2 (bad input)
#   an unreadable input (not a file of its format, or a folder where a file is read) -> 2
#   an unknown option                   -> 1 (usage)
#   a bad option value                  -> 1 (usage)
# and the message names what was wrong; nothing is written. Commands this build lacks (track and
# calibrate without the vision library, render without the render library) say "not built".
# Included by tests/apps/CMakeLists.txt (registers the test) and run as the test's script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME apps_exit_codes
    COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_exit_codes
            -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_FILE})
  # track/calibrate open an unreadable video with OpenCV's videoio (its plugins leak from unloaded
  # modules, as THIRD_PARTY_LEAKS in cmake/DqmWarnings.cmake): no leak check, ASan/UBSan kept
  set_tests_properties(apps_exit_codes PROPERTIES TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/folder)
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)
set(T31 ${SRC}/data/paper_tables/table_3_1_planar.csv)
set(LM ${SRC}/data/landmarks/arm_raise.jsonl)
set(MISSING ${WORK}/no-such-input)
set(GARBAGE ${WORK}/garbage.dat)
file(WRITE ${GARBAGE} "this is not a pose file, a landmark file nor a video\n{{{ 1,2,3\n")
set(OUT ${WORK}/out)

# run dqmotion ARGN, expect WANT, the output naming REGEX, and no file written at ${OUT}*
function(code WANT REGEX WHAT)
  dqm_expect(${WANT} out ${ARGN})
  dqm_expect_match("${out}" "${REGEX}" "${WHAT}")
  file(GLOB written ${OUT}*)
  if(written)
    message(FATAL_ERROR "${WHAT}: wrote ${written} although it failed")
  endif()
endfunction()

function(built CMD VAR)
  dqm_expect(0 out ${CMD} --help)
  if(out MATCHES "not built")
    set(${VAR} FALSE PARENT_SCOPE)
  else()
    set(${VAR} TRUE PARENT_SCOPE)
  endif()
endfunction()

set(checked "")

# ---- design / export: an input file
foreach(cmd design export)
  code(2 "no-such-input" "${cmd}: missing input" ${cmd} ${MISSING} -o ${OUT}.csv)
  code(2 "folder" "${cmd}: a folder as input" ${cmd} ${WORK}/folder -o ${OUT}.csv)
  code(2 "garbage.dat" "${cmd}: unreadable input" ${cmd} ${GARBAGE} -o ${OUT}.csv)
  code(1 "--no-such-option" "${cmd}: unknown option" ${cmd} ${T31} -o ${OUT}.csv --no-such-option)
  code(1 "--columns" "${cmd}: bad value" ${cmd} ${T31} -o ${OUT}.csv --columns xyz)
  list(APPEND checked ${cmd})
endforeach()
code(1 "--samples" "design: bad number" design ${T31} -o ${OUT}.csv --samples -3)
code(1 "--method" "design: bad method" design ${T31} -o ${OUT}.csv --method spline)
code(1 "--units" "export: bad units" export ${T31} -o ${OUT}.trc --units furlong)

# ---- capture: a landmark file
code(2 "no-such-input" "capture: missing input" capture ${MISSING} --mode joints -o ${OUT}.csv)
code(2 "folder" "capture: a folder as input" capture ${WORK}/folder --mode joints -o ${OUT}.csv)
code(2 "garbage.dat" "capture: unreadable input" capture ${GARBAGE} --mode joints -o ${OUT}.csv)
code(1 "--no-such-option" "capture: unknown option" capture ${LM} --mode joints -o ${OUT}.csv --no-such-option)
code(1 "--mode" "capture: bad value" capture ${LM} --mode elbows -o ${OUT}.csv)
code(1 "--hand" "capture: bad hand" capture ${LM} --mode hand-planar --hand middle -o ${OUT}.csv)
list(APPEND checked capture)

# ---- render: pose files
built(render have_render)
if(have_render)
  code(2 "no-such-input" "render: missing input" render ${MISSING} -o ${OUT}.png)
  code(2 "folder" "render: a folder as input" render ${WORK}/folder -o ${OUT}.png)
  code(2 "garbage.dat" "render: unreadable input" render ${GARBAGE} -o ${OUT}.png)
  code(1 "--no-such-option" "render: unknown option" render ${T31} -o ${OUT}.png --no-such-option)
  code(1 "--density" "render: bad value" render ${T31} -o ${OUT}.png --density 500)
  list(APPEND checked render)
endif()

# ---- run: videos or landmark files, into a folder (a failed input leaves no folder of its own)
# (its output folder is made for the batch; a failed input leaves no results folder in it)
set(RUN ${WORK}/run)
dqm_expect(2 out run ${MISSING} -o ${RUN} --no-pictures --no-overlay)
dqm_expect_match("${out}" "no-such-input" "run: missing input")
dqm_expect(2 out run ${GARBAGE} -o ${RUN} --no-pictures --no-overlay)
dqm_expect_match("${out}" "garbage.dat" "run: unreadable input")
file(GLOB results ${RUN}/*/*)
if(results)
  message(FATAL_ERROR "run: failed inputs left results: ${results}")
endif()
code(1 "--no-such-option" "run: unknown option" run ${LM} -o ${OUT}-run --no-such-option)
code(1 "--jobs" "run: bad value" run ${LM} -o ${OUT}-run --jobs 0)
list(APPEND checked run)

# ---- track / calibrate: a camera, video, image or image folder
foreach(cmd track calibrate)
  built(${cmd} have)
  if(NOT have)
    dqm_expect(3 out ${cmd} ${MISSING} -o ${OUT}.jsonl)
    dqm_expect_match("${out}" "no vision library" "${cmd} without the vision library")
    continue()
  endif()
  if(cmd STREQUAL "track")
    set(o ${OUT}.jsonl)
    set(bad --complexity 7)
  else()
    set(o ${OUT}.yaml)
    set(bad --max-views 1)
  endif()
  code(2 "no-such-input" "${cmd}: missing input" ${cmd} ${MISSING}.avi -o ${o})
  file(COPY_FILE ${GARBAGE} ${WORK}/garbage.avi)
  code(2 "garbage.avi" "${cmd}: unreadable input" ${cmd} ${WORK}/garbage.avi -o ${o})
  code(1 "--no-such-option" "${cmd}: unknown option" ${cmd} ${WORK}/garbage.avi -o ${o} --no-such-option)
  list(GET bad 0 badopt)
  code(1 "${badopt}" "${cmd}: bad value" ${cmd} ${WORK}/garbage.avi -o ${o} ${bad})
  list(APPEND checked ${cmd})
endforeach()

# ---- demo: its one input is --video (checked before anything is written)
code(2 "no-such-input" "demo: missing --video" demo -o ${OUT}-demo --video ${MISSING}.avi)
code(1 "--no-such-option" "demo: unknown option" demo -o ${OUT}-demo --no-such-option)
code(1 "--frames" "demo: bad value" demo -o ${OUT}-demo --frames many)
list(APPEND checked demo)

# ---- synthesize: key positions into a linkage JSON
code(2 "no-such-input" "synthesize: missing input" synthesize ${MISSING} -o ${OUT}.json)
code(2 "folder" "synthesize: a folder as input" synthesize ${WORK}/folder -o ${OUT}.json)
code(2 "garbage.dat" "synthesize: unreadable input" synthesize ${GARBAGE} -o ${OUT}.json)
code(1 "--no-such-option" "synthesize: unknown option" synthesize ${T31} -o ${OUT}.json --no-such-option)
code(1 "--dyads" "synthesize: bad value" synthesize ${T31} -o ${OUT}.json --dyads XY)
code(1 "--candidates" "synthesize: bad number" synthesize ${T31} -o ${OUT}.json --candidates -1)
list(APPEND checked synthesize)

# ---- view: inputs into one HTML page
code(2 "no-such-input" "view: missing input" view ${MISSING} -o ${OUT}.html)
code(2 "folder" "view: a folder as input" view ${WORK}/folder -o ${OUT}.html)
code(2 "garbage.dat" "view: unreadable input" view ${GARBAGE} -o ${OUT}.html)
code(1 "--no-such-option" "view: unknown option" view ${T31} -o ${OUT}.html --no-such-option)
code(1 "--fov" "view: bad value" view ${T31} -o ${OUT}.html --fov 500)
list(APPEND checked view)

# ---- models (issue 16): where the tracker's models go; --check fails on a missing one
code(1 "--no-such-option" "models: unknown option" models --no-such-option)
code(2 "missing" "models --check: a missing model" models --models ${WORK}/no-models --check)
list(APPEND checked models)
# ---- run --manifest / --shard (issue 16): a missing manifest, a bad shard
code(2 "no-such-manifest" "run: missing manifest" run --manifest ${WORK}/no-such-manifest.txt -o ${OUT}-run)
code(1 "--shard 3/3" "run: bad shard" run ${LM} -o ${OUT}-run --shard 3/3)
code(1 "no inputs" "run: no inputs" run -o ${OUT}-run)

# every subcommand of `dqmotion --help` was checked (a new one must be added here)
dqm_expect(0 help --help)
string(REGEX MATCHALL "\n  [a-z]+ " listed "${help}")
foreach(l ${listed})
  string(STRIP "${l}" name)
  list(FIND checked ${name} at)
  if(at EQUAL -1)
    built(${name} have)
    if(have)
      message(FATAL_ERROR "subcommand '${name}' has no exit-code check in ${CMAKE_CURRENT_LIST_FILE}")
    endif()
  endif()
endforeach()
message(STATUS "exit codes checked for: ${checked}")
