# Never lose a user's data (issue 19), end to end: no command overwrites its input or one of its
# outputs with another (same file by inode: hard and symbolic links included) — exit 1, nothing
# written; a failed write (the file-size limit: a full disk) leaves the previous file whole and no
# temporary; a second writer to a locked output fails with a message; a re-run of `run` replaces
# its folder whole and says what it replaced, a re-export drops its earlier parts; /dev/null stays
# a device.
# Included by tests/apps/CMakeLists.txt (registers the test) and run as the test's script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME apps_safety
    COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_safety
            -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(apps_safety PROPERTIES TIMEOUT 300)
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)
set(T31 ${SRC}/data/paper_tables/table_3_1_planar.csv)
set(LM ${SRC}/data/landmarks/arm_raise.jsonl)

# F still holds exactly what it held when remembered with remember(F)
function(remember F)
  file(SHA256 ${F} h)
  set_property(GLOBAL PROPERTY "hash_${F}" "${h}")
endfunction()
function(unchanged F WHAT)
  get_property(was GLOBAL PROPERTY "hash_${F}")
  file(SHA256 ${F} h)
  if(NOT h STREQUAL was)
    message(FATAL_ERROR "${WHAT}: ${F} was changed")
  endif()
endfunction()
# no hidden temporary or lock file left in DIR
function(no_leftovers DIR)
  file(GLOB left ${DIR}/.*.tmp-* ${DIR}/.*.lock ${DIR}/.*.old-*)
  if(left)
    message(FATAL_ERROR "left behind: ${left}")
  endif()
endfunction()

# ---- 1. an output that is an input, or two outputs that are one file: exit 1, nothing written
dqm_expect(0 out design ${T31} -o ${WORK}/keys.csv --method screw --samples 20)
file(CREATE_LINK ${WORK}/keys.csv ${WORK}/hard.csv)
file(CREATE_LINK keys.csv ${WORK}/soft.csv SYMBOLIC)
remember(${WORK}/keys.csv)
foreach(args "export;${WORK}/keys.csv;-o;${WORK}/keys.csv"
             "export;${WORK}/hard.csv;-o;${WORK}/./keys.csv"
             "design;${WORK}/keys.csv;-o;${WORK}/soft.csv"
             "design;${WORK}/soft.csv;-o;${WORK}/sub/../keys.csv")
  dqm_expect(1 out ${args})
  dqm_expect_match("${out}" "refusing to overwrite an input" "${args}")
  unchanged(${WORK}/keys.csv "${args}")
endforeach()
dqm_expect(1 out design ${T31} -o ${WORK}/two.csv --control-points ${WORK}/./two.csv)
dqm_expect_match("${out}" "are the same file: one output would overwrite the other" "design two outputs")
if(EXISTS ${WORK}/two.csv)
  message(FATAL_ERROR "design wrote ${WORK}/two.csv although it refused")
endif()

# capture: the recording as its output, and --poses X -o X (each part's file name included)
file(COPY ${LM} DESTINATION ${WORK})
remember(${WORK}/arm_raise.jsonl)
dqm_expect(1 out capture ${WORK}/arm_raise.jsonl --mode limbs --parts spine -o ${WORK}/arm_raise.jsonl)
dqm_expect_match("${out}" "refusing to overwrite an input" "capture -o input")
unchanged(${WORK}/arm_raise.jsonl "capture -o input")
dqm_expect(1 out capture ${WORK}/arm_raise.jsonl --mode limbs --parts spine --key-positions
           -o ${WORK}/p.csv --poses ${WORK}/p.csv)
dqm_expect_match("${out}" "same file" "capture --poses X -o X")
# two parts: -o rec.csv writes rec-spine.csv, which here is the recording
file(COPY_FILE ${WORK}/arm_raise.jsonl ${WORK}/rec-spine.csv)
remember(${WORK}/rec-spine.csv)
dqm_expect(1 out capture ${WORK}/rec-spine.csv --mode limbs --parts spine,right-upper-arm -o ${WORK}/rec.csv)
dqm_expect_match("${out}" "-o [^\n]*rec-spine.csv is the input" "capture: a part's file is the input")
unchanged(${WORK}/rec-spine.csv "capture: a part's file is the input")

# track (checked before any frame is read or model loaded): input as -o, -o as --overlay
dqm_expect(0 out track --help)
if(NOT out MATCHES "not built")
  file(COPY_FILE ${WORK}/arm_raise.jsonl ${WORK}/v.avi)
  remember(${WORK}/v.avi)
  execute_process(COMMAND ${DQMOTION} track ${WORK}/v.avi -o ${WORK}/v.avi RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "refusing to overwrite an input")
    message(FATAL_ERROR "track -o input: exit ${rc}: ${err}")
  endif()
  unchanged(${WORK}/v.avi "track -o input")
  execute_process(COMMAND ${DQMOTION} track ${WORK}/v.avi -o ${WORK}/o.mp4 --overlay ${WORK}/o.mp4
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "same file")
    message(FATAL_ERROR "track --overlay X -o X: exit ${rc}: ${err}")
  endif()
endif()

# render: the output a link to the input
execute_process(COMMAND ${DQMOTION} render --help RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  file(CREATE_LINK keys.csv ${WORK}/fig.png SYMBOLIC)
  dqm_expect(1 out render ${WORK}/keys.csv -o ${WORK}/fig.png)
  dqm_expect_match("${out}" "refusing to overwrite an input" "render -o input")
  unchanged(${WORK}/keys.csv "render -o input")
endif()

# run: an input inside the folder the run replaces
file(MAKE_DIRECTORY ${WORK}/batch/arm_raise)
file(COPY ${LM} DESTINATION ${WORK}/batch/arm_raise)
dqm_expect(1 out run ${WORK}/batch/arm_raise/arm_raise.jsonl -o ${WORK}/batch --no-pictures)
dqm_expect_match("${out}" "refusing to overwrite an input" "run: input inside its result folder")
dqm_expect_file(${WORK}/batch/arm_raise/arm_raise.jsonl)

# ---- 2. a failed write leaves the previous file whole and no fragment (file-size limit = full disk)
find_program(SH sh)
if(SH)
  dqm_expect(0 out design ${T31} -o ${WORK}/big.csv --method bspline --samples 20)
  remember(${WORK}/big.csv)
  # SIGXFSZ ignored (inherited through exec) so that the write fails with EFBIG instead
  execute_process(COMMAND ${SH} -c "trap '' XFSZ; ulimit -f 8; exec \"$0\" design \"$1\" -o \"$2\" --samples 5000"
                          ${DQMOTION} ${T31} ${WORK}/big.csv
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 3 OR NOT err MATCHES "error writing .*big.csv")
    message(FATAL_ERROR "design past the file-size limit: exit ${rc} (expected 3): ${err}")
  endif()
  unchanged(${WORK}/big.csv "a failed write")
  no_leftovers(${WORK})
endif()

# ---- 3. exclusive outputs: a second writer to a locked output fails with a message
# (CMake's file(LOCK) is a POSIX record lock, which conflicts with dqmotion's OFD lock)
file(LOCK ${WORK}/.locked.csv.lock GUARD PROCESS RESULT_VARIABLE lockrc)
if(lockrc EQUAL 0)
  dqm_expect(3 out design ${T31} -o ${WORK}/locked.csv)
  dqm_expect_match("${out}" "another writer is writing .*locked.csv" "second writer")
  if(EXISTS ${WORK}/locked.csv)
    message(FATAL_ERROR "the second writer wrote locked.csv")
  endif()
  file(LOCK ${WORK}/.locked.csv.lock RELEASE)
  dqm_expect(0 out design ${T31} -o ${WORK}/locked.csv)
  dqm_expect_file(${WORK}/locked.csv)
endif()
file(REMOVE ${WORK}/.locked.csv.lock)

# ---- 4. run into an earlier folder: replaced whole (no stale files), and said so
dqm_expect(0 out run ${LM} -o ${WORK}/rerun --no-pictures --parts spine,right-upper-arm)
dqm_expect_file(${WORK}/rerun/arm_raise/right-upper-arm.csv)
dqm_expect(0 out run ${LM} -o ${WORK}/rerun --no-pictures --parts spine)
dqm_expect_match("${out}" "replaced the earlier results in [^\n]*arm_raise: [0-9]+ file\\(s\\) rewritten, [1-9][0-9]* no longer produced and removed"
                 "run re-run report")
dqm_expect_match("${out}" "right-upper-arm.csv" "run re-run names what it removed")
if(EXISTS ${WORK}/rerun/arm_raise/right-upper-arm.csv)
  message(FATAL_ERROR "a stale file of the earlier run was left beside the new results")
endif()
dqm_expect_file(${WORK}/rerun/arm_raise/spine.csv)
no_leftovers(${WORK}/rerun)

# ---- 5. per-part CSVs: a later export to the same name removes the parts it no longer has
dqm_expect(0 out export ${LM} -o ${WORK}/parts/w.csv --parts right-wrist,left-wrist,head)
dqm_expect_file(${WORK}/parts/w-head.csv)
dqm_expect(0 out export ${LM} -o ${WORK}/parts/w.csv --parts right-wrist,left-wrist)
dqm_expect_match("${out}" "replaced [^\n]*w-right-wrist.csv" "export says what it replaced")
dqm_expect_match("${out}" "removed [^\n]*w-head.csv" "export says what it removed")
if(EXISTS ${WORK}/parts/w-head.csv)
  message(FATAL_ERROR "a stale part of the earlier export was left beside the new ones")
endif()
no_leftovers(${WORK}/parts)

# ---- 6. a device output is written, not replaced
dqm_expect(0 out design ${T31} -o /dev/null)
if(NOT EXISTS /dev/null OR IS_DIRECTORY /dev/null)
  message(FATAL_ERROR "/dev/null was replaced")
endif()
execute_process(COMMAND test -c /dev/null RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "/dev/null is no longer a character device")
endif()
no_leftovers(${WORK})
