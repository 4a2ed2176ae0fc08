# `dqmotion export IN -o x.bvh` end to end (issue 14 item 3): the body skeleton from landmarks,
# the refusals of input without body landmarks (exit 2, nothing written), and Blender's BVH
# importer on the exported file (apps_bvh_blender: bone count, frame count, bone heads against
# dqmotion's own forward kinematics and the capture; skipped only where `blender` is absent).
# This file is both included by tests/apps/CMakeLists.txt (it registers the tests) and run as
# their script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  foreach(part cli blender)
    add_test(NAME apps_bvh_${part}
      COMMAND ${CMAKE_COMMAND} -DPART=${part} -DDQMOTION=$<TARGET_FILE:dqmotion>
              -DBVH_JOINTS=$<TARGET_FILE:dqm_bvh_joints> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bvh_${part}
              -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties(apps_bvh_${part} PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIPPED: blender")
  endforeach()
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/lib/bvh_blender.cmake)
set(LM ${SRC}/data/landmarks/arm_raise.jsonl)

if(PART STREQUAL "cli")
  dqm_expect(0 out export ${LM} -o ${WORK}/arm.bvh)
  dqm_expect_file(${WORK}/arm.bvh)
  dqm_expect_match("${out}" "arm.bvh" "the file written on stdout")
  file(STRINGS ${WORK}/arm.bvh lines)
  list(GET lines 0 l1)
  dqm_expect_match("${l1}" "^HIERARCHY$" "BVH line 1")
  dqm_expect_lines(${WORK}/arm.bvh "^[\t]*(ROOT|JOINT) " 21 "joints")
  dqm_expect_lines(${WORK}/arm.bvh "^Frames: 77$" 1 "frame counts of 77")
  dqm_expect_lines(${WORK}/arm.bvh "^Frame Time: 0.25$" 1 "frame times of 0.25 s (the capture's 4 fps)")
  # the same file again: replaced atomically, said on stderr
  dqm_expect(0 out export ${LM} -o ${WORK}/arm.bvh)
  dqm_expect_match("${out}" "replaced .*arm.bvh" "the replaced note")
  # a session naming the landmark file (relative to the session) gives the same BVH
  file(COPY ${LM} DESTINATION ${WORK})
  file(WRITE ${WORK}/session.json
       "{\"schema\": \"dqmotion-session\", \"schema_version\": 1, \"landmarks\": {\"file\": \"arm_raise.jsonl\"}}\n")
  dqm_expect(0 out export ${WORK}/session.json -o ${WORK}/from-session.bvh)
  file(READ ${WORK}/arm.bvh a)
  file(READ ${WORK}/from-session.bvh b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "the BVH from the session differs from the BVH from its landmark file")
  endif()
  # input without the body landmarks a BVH needs: exit 2, a message naming what is missing, nothing written
  dqm_expect(2 out export ${SRC}/data/paper_tables/table_3_1_planar.csv -o ${WORK}/table.bvh)
  dqm_expect_match("${out}" "BVH needs the 33 body landmarks" "the refusal of a paper table")
  dqm_expect(2 out export ${LM} -o ${WORK}/pixels.bvh --frame pixels)
  dqm_expect_match("${out}" "W pixels" "the refusal of landmarks in W")
  dqm_expect(2 out export ${LM} -o ${WORK}/parts.bvh --parts right-wrist)
  dqm_expect_match("${out}" "no body landmarks" "the refusal of a part selection")
  file(WRITE ${WORK}/empty-session.json "{\"schema\": \"dqmotion-session\", \"schema_version\": 1}\n")
  dqm_expect(2 out export ${WORK}/empty-session.json -o ${WORK}/empty.bvh)
  dqm_expect_match("${out}" "holds none" "the refusal of a session without landmarks")
  # a landmark file whose frames have no pose: nothing to build the skeleton from
  file(STRINGS ${LM} first LIMIT_COUNT 1)
  string(REGEX REPLACE "\"pose\":\\[\\[.*\\]\\],\"left_hand\"" "\"pose\":null,\"left_hand\"" nopose "${first}")
  string(REGEX REPLACE ",\"pose_world\":\\[\\[[^]]*\\](,\\[[^]]*\\])*\\]" "" nopose "${nopose}")
  file(WRITE ${WORK}/nopose.jsonl "${nopose}\n")
  dqm_expect(2 out export ${WORK}/nopose.jsonl -o ${WORK}/nopose.bvh)
  dqm_expect_match("${out}" "missing in every frame: nose, left_ear" "the refusal naming the missing landmarks")
  # frames 9-11 without a pose: held (the last pose), said on stderr; still 77 frames
  file(STRINGS ${LM} all)
  set(gappy "")
  set(i 0)
  foreach(line IN LISTS all)
    if(i GREATER_EQUAL 9 AND i LESS_EQUAL 11)
      string(REGEX REPLACE "\"pose\":\\[\\[.*\\]\\],\"left_hand\"" "\"pose\":null,\"left_hand\"" line "${line}")
      string(REGEX REPLACE ",\"pose_world\":\\[\\[[^]]*\\](,\\[[^]]*\\])*\\]" "" line "${line}")
    endif()
    string(APPEND gappy "${line}\n")
    math(EXPR i "${i} + 1")
  endforeach()
  file(WRITE ${WORK}/gappy.jsonl "${gappy}")
  dqm_expect(0 out export ${WORK}/gappy.jsonl -o ${WORK}/gappy.bvh)
  dqm_expect_match("${out}" "3 frame\\(s\\) without a body hold the last pose \\(captured frames 9-11\\)" "the held-frames note")
  dqm_expect_lines(${WORK}/gappy.bvh "^Frames: 77$" 1 "frame counts of 77")
  foreach(f table pixels parts empty nopose)
    if(EXISTS ${WORK}/${f}.bvh)
      message(FATAL_ERROR "a refused export left ${WORK}/${f}.bvh")
    endif()
  endforeach()
  file(GLOB leftovers ${WORK}/*.tmp* ${WORK}/.*tmp*)
  if(leftovers)
    message(FATAL_ERROR "temporaries left: ${leftovers}")
  endif()
  return()
endif()

# PART blender
find_program(BLENDER blender)
if(NOT BLENDER)
  message("SKIPPED: blender is not installed (Debian package blender, scripts/packages.txt); "
          "Blender's BVH import was not tested")
  return()
endif()
dqm_expect(0 out export ${LM} -o ${WORK}/arm.bvh)
dqm_blender_bvh_check(${WORK}/arm.bvh ${LM} "the CLI's BVH")
