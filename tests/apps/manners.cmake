# Command-line manners (issue 16 item 4): --version of the CLI and the studio; the studio's
# options through CLI11 (bad values refused with exit 1, before any window); progress lines on
# stderr when it is not a terminal, --quiet and --verbose (for every diagnostic of track, capture,
# design, export, run and calibrate), -o - naming <stdout>; the generated bash completion and man
# page. Included by tests/apps/CMakeLists.txt (registers the test) and run as its script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  set(_studio "")
  if(TARGET dqmotion-studio)
    set(_studio $<TARGET_FILE:dqmotion-studio>)
  endif()
  set(_vision OFF)
  if(TARGET dqm_vision)
    set(_vision ON)
  endif()
  # four tests, one per part of the script, so that they run side by side (one took 300 s and
  # more in the asan build on a loaded 2-core machine)
  foreach(part output quiet vision shell)
    add_test(NAME apps_manners_${part}
      COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> "-DSTUDIO=${_studio}" -DVISION=${_vision}
              -DVERSION=${PROJECT_VERSION} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_manners_${part}
              -DPART=${part} -DSRC=${PROJECT_SOURCE_DIR} -DDOCS=${CMAKE_BINARY_DIR}/apps/dqmotion
              -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties(apps_manners_${part} PROPERTIES TIMEOUT 600
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endforeach()
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)
set(LM ${SRC}/data/landmarks/arm_raise.jsonl)
set(T31 ${SRC}/data/paper_tables/table_3_1_planar.csv)
set(RUN run ${WORK}/a.jsonl ${WORK}/b.jsonl --no-pictures --formats csv)
file(COPY_FILE ${LM} ${WORK}/a.jsonl)
file(COPY_FILE ${LM} ${WORK}/b.jsonl)

if(PART STREQUAL "output")
# --version
dqm_expect(0 out --version)
dqm_expect_match("${out}" "^dqmotion ${VERSION}\n$" "dqmotion --version")

# progress: a line per update with DQM_PROGRESS_INTERVAL=0 (stderr is a pipe here), the total,
# the share and a rate; the last line says done
execute_process(COMMAND ${CMAKE_COMMAND} -E env DQM_PROGRESS_INTERVAL=0 ${DQMOTION} ${RUN} -o ${WORK}/p1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run with progress: exit ${rc}\n${out}\n${err}")
endif()
dqm_expect_match("${err}" "(^|\n)run: 1/2 inputs \\(50%\\), [0-9.]+ inputs/s, ETA [0-9]+ s\n" "progress line 1")
dqm_expect_match("${err}" "(^|\n)run: 2/2 inputs \\(100%\\), [0-9.]+ s\n" "progress line 2")
dqm_expect_match("${err}" "run: 2/2 inputs \\(100%\\), [0-9.]+ s, done\n" "progress: done")
if(out MATCHES "run: [12]/2")
  message(FATAL_ERROR "progress went to stdout:\n${out}")
endif()
# capture: the file read (KiB of a regular file, frames from standard input), then the frames recorded
execute_process(COMMAND ${CMAKE_COMMAND} -E env DQM_PROGRESS_INTERVAL=0 ${DQMOTION} capture ${LM} --mode joints
                        --parts right-wrist -o ${WORK}/pc.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "capture with progress: exit ${rc}\n${out}\n${err}")
endif()
file(SIZE ${LM} lm_bytes)
math(EXPR lm_kib "(${lm_bytes} + 1023) / 1024")
dqm_expect_match("${err}" "(^|\n)capture: [0-9]+/${lm_kib} KiB \\([0-9]+%\\), [0-9.]+ KiB/s, ETA [0-9]+ s\n" "capture: reading")
dqm_expect_match("${err}" "(^|\n)capture: ${lm_kib}/${lm_kib} KiB \\(100%\\), [0-9.]+ s, done\n" "capture: read")
dqm_expect_match("${err}" "(^|\n)capture: 1/77 frames \\(1%\\), [0-9.]+ fps, ETA [0-9]+ s\n" "capture: recording")
dqm_expect_match("${err}" "(^|\n)capture: 77/77 frames \\(100%\\), [0-9.]+ s, done\n" "capture: recorded")
execute_process(COMMAND ${CMAKE_COMMAND} -E env DQM_PROGRESS_INTERVAL=0 ${DQMOTION} capture - --mode joints
                        --parts right-wrist -o ${WORK}/pc2.csv
                INPUT_FILE ${LM} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
dqm_expect_match("${err}" "(^|\n)capture: 77 frames, [0-9.]+ fps, done\n" "capture from stdin: frames read")
if(err MATCHES "KiB")
  message(FATAL_ERROR "capture from standard input counted KiB:\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env DQM_PROGRESS_INTERVAL=0 ${DQMOTION} capture ${LM} --mode joints
                        --parts right-wrist -o ${WORK}/pc3.csv --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
  message(FATAL_ERROR "capture --quiet: exit ${rc}, stderr:\n${err}")
endif()
# --quiet: no progress (before or after the command); --verbose: what each step does
foreach(where before after)
  if(where STREQUAL "before")
    set(cmd --quiet ${RUN} -o ${WORK}/q-${where})
  else()
    set(cmd ${RUN} -o ${WORK}/q-${where} --quiet)
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env DQM_PROGRESS_INTERVAL=0 ${DQMOTION} ${cmd}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR err MATCHES "run: [12]/2")
    message(FATAL_ERROR "--quiet ${where} the command: exit ${rc}, stderr:\n${err}")
  endif()
  dqm_expect_match("${out}" "2 of 2 input\\(s\\) done" "--quiet keeps the report on stdout")
endforeach()
execute_process(COMMAND ${DQMOTION} ${RUN} -o ${WORK}/v --verbose
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
dqm_expect_match("${err}" "dqmotion run: [^\n]*a.jsonl -> [^\n]*v/a \\(building in " "--verbose says each input's step")
execute_process(COMMAND ${DQMOTION} export ${SRC}/data/paper_tables/table_3_1_planar.csv -o ${WORK}/q.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
dqm_expect_match("${err}" "dqmotion export: read [^\n]*table_3_1_planar.csv \\(paper table\\): 1 track" "export's summary")
execute_process(COMMAND ${DQMOTION} export ${SRC}/data/paper_tables/table_3_1_planar.csv -o ${WORK}/q.csv --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR err MATCHES "dqmotion export: read")
  message(FATAL_ERROR "export --quiet: exit ${rc}, stderr:\n${err}")
endif()
dqm_expect(1 out --quiet --verbose ${RUN} -o ${WORK}/qv)
dqm_expect_match("${out}" "excludes" "--quiet with --verbose")

# -o - : the result on standard output, the same bytes as the file -o would write; the command's
# report goes to stderr; no file named "-"; several files (one per part) refused
function(same_as_file WHAT FILE)  # ARGN: the command, without -o
  execute_process(COMMAND ${DQMOTION} ${ARGN} -o ${FILE} RESULT_VARIABLE rc1 OUTPUT_QUIET ERROR_VARIABLE e1)
  execute_process(COMMAND ${DQMOTION} ${ARGN} -o - WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc2 OUTPUT_FILE ${FILE}.stdout ERROR_VARIABLE e2)
  if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
    message(FATAL_ERROR "${WHAT}: exit ${rc1} / ${rc2} (-o -)\n${e1}\n${e2}")
  endif()
  file(READ ${FILE} want)
  file(READ ${FILE}.stdout got)
  if(NOT got STREQUAL want OR want STREQUAL "")
    message(FATAL_ERROR "${WHAT}: -o - wrote other bytes than -o ${FILE}:\n${got}")
  endif()
  if(EXISTS ${WORK}/-)
    message(FATAL_ERROR "${WHAT}: -o - made a file named '-'")
  endif()
endfunction()
same_as_file("export -o -" ${WORK}/t31.csv export ${T31})
same_as_file("export --output-format json -o -" ${WORK}/t31.json export ${T31} --output-format json)
same_as_file("capture -o -" ${WORK}/wrist.csv capture ${LM} --mode joints --parts right-wrist)
# standard input to standard output (a pose CSV: a paper table's layout comes from its name)
execute_process(COMMAND ${DQMOTION} export ${WORK}/t31.csv -o ${WORK}/again.csv OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND ${DQMOTION} export - -o - INPUT_FILE ${WORK}/t31.csv RESULT_VARIABLE rc OUTPUT_VARIABLE got ERROR_VARIABLE err)
file(READ ${WORK}/again.csv want)
if(NOT rc EQUAL 0 OR NOT got STREQUAL want)
  message(FATAL_ERROR "export - -o -: exit ${rc}\n${err}\n${got}")
endif()
dqm_expect(1 out capture ${LM} --mode joints --parts right-wrist,left-wrist -o -)
dqm_expect_match("${out}" "-o - needs one output file, this wrote 2" "-o - with two parts")
dqm_expect(1 out export ${T31} -o - --output-format glb)
dqm_expect_match("${out}" "--output-format glb" "-o - with a binary format")
endif()  # output

# --quiet and --verbose for every diagnostic (issue 16 item 4), for track, capture, design, export,
# run and calibrate. A normal run: the default says something on stderr (notes, a summary or
# progress lines: DQM_PROGRESS_INTERVAL=0 prints one at each update), --quiet nothing at all, and
# --verbose every line the default says (progress lines left out: their rates follow the machine).
# A run that warns: --quiet still says each warning and nothing else. An error: --quiet says the
# same message and exits with the same code. (design, export and run have no warnings of their
# own; capture's, "WARNING: the tracker switched people", is checked in capture_test.cpp.)
function(stderr_of ERR RC)  # ARGN: dqmotion's arguments
  execute_process(COMMAND ${CMAKE_COMMAND} -E env DQM_PROGRESS_INTERVAL=0 ${DQMOTION} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  set(${ERR} "${err}" PARENT_SCOPE)
  set(${RC} "${rc}" PARENT_SCOPE)
endfunction()
# the lines of TEXT other than progress lines ("run: 1/2 inputs (50%), ..."), ";" kept as "<semi>"
function(said_lines TEXT OUT)
  string(REPLACE ";" "<semi>" t "${TEXT}")
  string(REGEX MATCHALL "[^\n]+" all "${t}")
  set(kept "")
  foreach(l IN LISTS all)
    if(NOT l MATCHES "^[a-z-]+: [0-9]")
      list(APPEND kept "${l}")
    endif()
  endforeach()
  set(${OUT} "${kept}" PARENT_SCOPE)
endfunction()
function(quiet_normal WHAT)  # ARGN: the command
  stderr_of(e0 rc0 ${ARGN})
  stderr_of(eq rcq ${ARGN} --quiet)
  stderr_of(ev rcv --verbose ${ARGN})
  if(NOT rc0 EQUAL 0 OR NOT rcq EQUAL 0 OR NOT rcv EQUAL 0)
    message(FATAL_ERROR "${WHAT}: exit ${rc0} / ${rcq} (--quiet) / ${rcv} (--verbose)\n${e0}\n${eq}\n${ev}")
  endif()
  if(e0 STREQUAL "")
    message(FATAL_ERROR "${WHAT}: the default says nothing on stderr (nothing for --quiet to leave out)")
  endif()
  if(NOT eq STREQUAL "")
    message(FATAL_ERROR "${WHAT} --quiet: stderr is not empty:\n${eq}")
  endif()
  said_lines("${e0}" l0)
  string(REPLACE ";" "<semi>" evs "${ev}")
  foreach(l IN LISTS l0)
    string(FIND "\n${evs}" "\n${l}\n" at)
    if(at LESS 0)
      message(FATAL_ERROR "${WHAT} --verbose leaves out the default's line '${l}':\n${ev}")
    endif()
  endforeach()
endfunction()
function(quiet_warns WHAT WARNING)  # ARGN: the command; WARNING: a regex of the warning
  stderr_of(e0 rc0 ${ARGN})
  stderr_of(eq rcq --quiet ${ARGN})
  if(NOT rc0 EQUAL 0 OR NOT rcq EQUAL 0)
    message(FATAL_ERROR "${WHAT}: exit ${rc0} / ${rcq} (--quiet)\n${e0}\n${eq}")
  endif()
  dqm_expect_match("${e0}" "${WARNING}" "${WHAT}: the warning")
  dqm_expect_match("${eq}" "${WARNING}" "${WHAT} --quiet: the warning")
  said_lines("${eq}" lq)
  string(REPLACE ";" "<semi>" e0s "${e0}")
  foreach(l IN LISTS lq)
    if(NOT l MATCHES "warning: ")
      message(FATAL_ERROR "${WHAT} --quiet says more than warnings: '${l}'\n${eq}")
    endif()
    string(FIND "\n${e0s}" "\n${l}\n" at)
    if(at LESS 0)
      message(FATAL_ERROR "${WHAT} --quiet: '${l}' is not what the default says:\n${e0}")
    endif()
  endforeach()
endfunction()
function(quiet_error WHAT RC ERROR)  # ARGN: the command; ERROR: a regex of the message
  stderr_of(e0 rc0 ${ARGN})
  stderr_of(eq rcq ${ARGN} --quiet)
  if(NOT rc0 EQUAL RC OR NOT rcq EQUAL RC)
    message(FATAL_ERROR "${WHAT}: exit ${rc0} / ${rcq} (--quiet), expected ${RC}\n${e0}\n${eq}")
  endif()
  dqm_expect_match("${e0}" "${ERROR}" "${WHAT}: the error")
  if(NOT eq STREQUAL e0)
    message(FATAL_ERROR "${WHAT} --quiet says another error:\n${eq}\nthan the default:\n${e0}")
  endif()
endfunction()
set(M ${WORK}/m)
file(MAKE_DIRECTORY ${M})
file(WRITE ${M}/bad.csv "this is not a pose table\n1,2\n")
set(SAMPLES /usr/share/doc/opencv-doc/examples/data)
if(PART STREQUAL "quiet")
quiet_normal("export" export ${T31} -o ${M}/export.csv)
quiet_normal("capture" capture ${LM} --mode joints --parts right-wrist -o ${M}/capture.csv)
quiet_normal("design" design --method bspline --degree 3 --samples 21 ${SRC}/data/captures/vtest_right_wrist_px.csv
             -o ${M}/design.csv)
quiet_normal("run" ${RUN} -o ${M}/run)
quiet_error("export to an unknown format" 1 "^dqmotion export: cannot write '[^']*export.xyz': the output name must end in"
            export ${T31} -o ${M}/export.xyz)
quiet_error("export of a bad input" 2 "^dqmotion export: " export ${M}/bad.csv -o ${M}/bad-out.csv)
quiet_error("capture --mode" 1 "^dqmotion capture: --mode must be hand-planar, hand-spatial, joints or limbs\n$"
            capture ${LM} --mode sideways -o ${M}/c2.csv)
quiet_error("design of a bad input" 2 "^dqmotion design: " design ${M}/bad.csv -o ${M}/d2.csv)
quiet_error("run without inputs" 1 "^dqmotion run: no inputs \\(give them on the command line or in --manifest FILE\\)\n$"
            run -o ${M}/r2)
endif()  # quiet
if(PART STREQUAL "vision" AND VISION)
  quiet_error("calibrate -o .txt" 1 "^dqmotion calibrate: -o [^\n]*cal.txt: a calibration file is .yaml, .yml or .json\n$"
              calibrate ${M} -o ${M}/cal.txt)
  quiet_error("track --overlay .avi" 1
              "^dqmotion track: --overlay [^\n]*o.avi: the overlay is an H.264 video; its name must end in .mp4\n$"
              track ${M} -o ${M}/t.jsonl --overlay ${M}/o.avi)
endif()
if(PART STREQUAL "vision" AND VISION AND EXISTS ${SAMPLES}/left01.jpg)
  file(MAKE_DIRECTORY ${M}/boards)
  foreach(i 01 02 03 04 05 06 07 08 09 11 12 13 14)
    file(COPY_FILE ${SAMPLES}/left${i}.jpg ${M}/boards/left${i}.jpg)
  endforeach()
  quiet_normal("calibrate" calibrate ${M}/boards -o ${M}/cal.yaml)
  file(WRITE ${M}/boards/zz-broken.jpg "not a picture")
  quiet_warns("calibrate with a broken picture" "dqmotion calibrate: warning: [^\n]*zz-broken.jpg: cannot decode the image; skipped\n"
              calibrate ${M}/boards -o ${M}/cal2.yaml)
  set(models "$ENV{DQM_MODEL_DIR}")
  if(models STREQUAL "")
    set(models "$ENV{HOME}/.cache/dqmotion/models")
  endif()
  if(EXISTS ${models}/pose_detection.tflite AND EXISTS ${models}/pose_landmark_lite.tflite)
    file(MAKE_DIRECTORY ${M}/pictures)
    file(COPY_FILE ${SAMPLES}/left01.jpg ${M}/pictures/a.jpg)
    file(COPY_FILE ${SAMPLES}/left02.jpg ${M}/pictures/c.jpg)
    quiet_normal("track" track ${M}/pictures -o ${M}/track.jsonl --complexity 0 --no-hands)
    file(WRITE ${M}/pictures/b.jpg "not a picture")
    quiet_warns("track with a broken picture" "dqmotion track: warning: [^\n]*b.jpg: cannot decode the image; its frame is missing\n"
                track ${M}/pictures -o ${M}/track2.jsonl --complexity 0 --no-hands)
    # -o - : the report names <stdout>
    stderr_of(err rc track ${M}/pictures -o - --complexity 0 --no-hands)
    dqm_expect_match("${err}" "<stdout>" "track -o -: the report")
  else()
    message(STATUS "manners: no tracker models in ${models}: track's --quiet not checked")
  endif()
endif()
# -o - : the report (the file written, notes) names <stdout>, not the temporary file written
# first; with --quiet nothing at all
if(PART STREQUAL "quiet")
foreach(c "capture;${LM};--mode;joints;--parts;right-wrist" "export;${T31}" "design;--method;bspline;--degree;3;--samples;5;${T31}")
  list(GET c 0 name)
  stderr_of(err rc ${c} -o -)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "(^|\n)<stdout>\n" OR err MATCHES "dqmotion-stdout")
    message(FATAL_ERROR "${name} -o -: exit ${rc}; the report should name <stdout>:\n${err}")
  endif()
  stderr_of(err rc ${c} -o - --quiet)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
    message(FATAL_ERROR "${name} -o - --quiet: exit ${rc}, stderr:\n${err}")
  endif()
endforeach()
endif()  # quiet

if(NOT PART STREQUAL "shell")
  message(STATUS "manners (${PART}): ok")
  return()
endif()
# the bash completion: commands, then a command's options. COMP: the completion file of the
# program ${DQMOTION} runs; it must be what `--bash-completion` prints.
find_program(BASH bash REQUIRED)
function(expect_built_completion)
  dqm_expect_file(${COMP})
  dqm_expect(0 gen --bash-completion)
  file(READ ${COMP} built)
  if(NOT built STREQUAL gen)
    message(FATAL_ERROR "the built ${COMP} differs from `${DQMOTION} --bash-completion`")
  endif()
endfunction()
# complete(WANT words...): completing the last word gives WANT among the candidates (COMP_FN:
# the completion function; run in the source tree, so file names complete from it)
set(COMP_FN _dqmotion)
function(complete WANT)
  list(LENGTH ARGN n)
  string(REPLACE ";" " " words "${ARGN}")
  execute_process(COMMAND ${BASH} -c "source '${COMP}'; COMP_WORDS=(${words}); COMP_CWORD=$((${n} - 1)); ${COMP_FN}; echo \"\${COMPREPLY[*]}\""
                  WORKING_DIRECTORY ${SRC} RESULT_VARIABLE rc OUTPUT_VARIABLE got ERROR_VARIABLE err)
  string(STRIP "${got}" got)
  if(NOT rc EQUAL 0 OR NOT " ${got} " MATCHES " ${WANT} ")
    message(FATAL_ERROR "completing '${ARGN}': got '${got}' (exit ${rc}, ${err}), expected ${WANT} in it")
  endif()
endfunction()
set(COMP ${DOCS}/dqmotion.bash-completion)
expect_built_completion()
complete(run dqmotion r)
complete(render dqmotion r)
complete(--manifest dqmotion run --ma)
complete(--shard dqmotion --quiet run --sh)
complete(--models dqmotion models --mo)
complete(--no-pictures dqmotion demo --no-p)
complete(pixels dqmotion capture x.jsonl --frame p)  # an option's listed values (CLI::IsMember)
# the man page
find_program(HELP2MAN help2man)
if(HELP2MAN)
  dqm_expect_file(${DOCS}/dqmotion.1)
  file(READ ${DOCS}/dqmotion.1 man)
  dqm_expect_match("${man}" "\\.TH DQMOTION \"1\"" "man page header")
  dqm_expect_match("${man}" "quiet" "man page lists --quiet")
endif()

# the studio: --version and its options' checks (CLI11), all before a window opens
if(STUDIO)
  set(DQMOTION ${STUDIO})  # dqm_expect runs ${DQMOTION}
  # its bash completion: the built file is what --bash-completion prints; options, an option's
  # listed values (--frame camera|pixels), file names for FILE
  set(COMP ${DOCS}/../dqmotion-studio/dqmotion-studio.bash-completion)
  set(COMP_FN _dqmotion_studio)
  expect_built_completion()
  complete(--landmarks dqmotion-studio --land)
  complete(--calibration dqmotion-studio --cal)
  complete(pixels dqmotion-studio --frame p)
  complete(camera dqmotion-studio --fov 50 --frame "''")
  complete(README.md dqmotion-studio --landmarks READ)
  dqm_expect(0 out --version)
  dqm_expect_match("${out}" "^dqmotion-studio ${VERSION}\n$" "dqmotion-studio --version")
  dqm_expect(0 out --help)
  foreach(want "--frame camera\\|pixels" "--fov DEG" "--calibration FILE" "--no-journal" "--trace"
               "DQM_STUDIO_JOURNAL" "export-motion")
    dqm_expect_match("${out}" "${want}" "studio --help")
  endforeach()
  dqm_expect(1 out --fov 200)
  dqm_expect_match("${out}" "between 0 and 180" "studio --fov 200")
  dqm_expect(1 out --size 10x10)
  dqm_expect_match("${out}" "at least 320x240" "studio --size 10x10")
  dqm_expect(1 out --frame sideways)
  dqm_expect_match("${out}" "--frame" "studio --frame sideways")
  dqm_expect(1 out --fov 50 --calibration ${WORK}/cal.yaml)
  dqm_expect_match("${out}" "excludes" "studio --fov with --calibration")
  dqm_expect(1 out --no-such-option)
  dqm_expect_match("${out}" "no-such-option" "studio: unknown option")
  dqm_expect(1 out --landmarks)
  dqm_expect_match("${out}" "--landmarks" "studio: a missing value")
endif()
message(STATUS "manners (${PART}): ok")
