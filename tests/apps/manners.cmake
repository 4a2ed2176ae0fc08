# Command-line manners (issue 16 item 4): --version of the CLI and the studio; the studio's
# options through CLI11 (bad values refused with exit 1, before any window); progress lines on
# stderr when it is not a terminal, --quiet and --verbose; the generated bash completion and man
# page. Included by tests/apps/CMakeLists.txt (registers the test) and run as its script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  set(_studio "")
  if(TARGET dqmotion-studio)
    set(_studio $<TARGET_FILE:dqmotion-studio>)
  endif()
  add_test(NAME apps_manners
    COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> "-DSTUDIO=${_studio}"
            -DVERSION=${PROJECT_VERSION} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_manners
            -DSRC=${PROJECT_SOURCE_DIR} -DDOCS=${CMAKE_BINARY_DIR}/apps/dqmotion -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(apps_manners PROPERTIES TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)
set(LM ${SRC}/data/landmarks/arm_raise.jsonl)

# --version
dqm_expect(0 out --version)
dqm_expect_match("${out}" "^dqmotion ${VERSION}\n$" "dqmotion --version")

# progress: a line per update with DQM_PROGRESS_INTERVAL=0 (stderr is a pipe here), the total,
# the share and a rate; the last line says done
file(COPY_FILE ${LM} ${WORK}/a.jsonl)
file(COPY_FILE ${LM} ${WORK}/b.jsonl)
set(RUN run ${WORK}/a.jsonl ${WORK}/b.jsonl --no-pictures --formats csv)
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
set(T31 ${SRC}/data/paper_tables/table_3_1_planar.csv)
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

# the bash completion: commands, then a command's options
set(COMP ${DOCS}/dqmotion.bash-completion)
dqm_expect_file(${COMP})
dqm_expect(0 gen --bash-completion)
file(READ ${COMP} built)
if(NOT built STREQUAL gen)
  message(FATAL_ERROR "the built completion differs from `dqmotion --bash-completion`")
endif()
find_program(BASH bash REQUIRED)
function(complete WANT)
  list(LENGTH ARGN n)
  string(REPLACE ";" " " words "${ARGN}")
  execute_process(COMMAND ${BASH} -c "source '${COMP}'; COMP_WORDS=(${words}); COMP_CWORD=$((${n} - 1)); _dqmotion; echo \"\${COMPREPLY[*]}\""
                  RESULT_VARIABLE rc OUTPUT_VARIABLE got ERROR_VARIABLE err)
  string(STRIP "${got}" got)
  if(NOT rc EQUAL 0 OR NOT " ${got} " MATCHES " ${WANT} ")
    message(FATAL_ERROR "completing '${ARGN}': got '${got}' (exit ${rc}, ${err}), expected ${WANT} in it")
  endif()
endfunction()
complete(run dqmotion r)
complete(render dqmotion r)
complete(--manifest dqmotion run --ma)
complete(--shard dqmotion --quiet run --sh)
complete(--models dqmotion models --mo)
complete(--no-pictures dqmotion demo --no-p)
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
message(STATUS "manners: ok")
