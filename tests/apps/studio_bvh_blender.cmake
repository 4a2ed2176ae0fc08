# The studio's BVH in Blender (issue 14 items 3 and 6): dqmotion-studio under Xvfb with a script
# (load-landmarks data/landmarks/arm_raise.jsonl, export-body OUT.bvh) writes the file that
# `dqmotion export` writes (compared byte for byte), and Blender's BVH importer reads it: bone count,
# frame count, bone heads against dqmotion's forward kinematics (tests/apps/bvh_blender.py, 1e-5 m
# as in apps_bvh_blender). Skipped where blender, Xvfb or an OpenGL window is missing; the asan
# preset leaves out apps_*_blender. This file both registers the test and is its script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  if(TARGET dqmotion-studio AND TARGET dqm_bvh_joints)
    add_test(NAME apps_studio_bvh_blender
      COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> -DSTUDIO=$<TARGET_FILE:dqmotion-studio>
              -DBVH_JOINTS=$<TARGET_FILE:dqm_bvh_joints> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_studio_bvh_blender
              -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_FILE})
    # Mesa GL in the studio: its leaks are not ours (cmake/DqmWarnings.cmake THIRD_PARTY_LEAKS)
    set_tests_properties(apps_studio_bvh_blender PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIPPED: "
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/lib/bvh_blender.cmake)
set(LM ${SRC}/data/landmarks/arm_raise.jsonl)
find_program(BLENDER blender)
if(NOT BLENDER)
  message("SKIPPED: blender is not installed (Debian package blender, scripts/packages.txt)")
  return()
endif()
find_program(XVFB Xvfb)
if(NOT XVFB)
  message("SKIPPED: Xvfb is not installed: the studio cannot run headless")
  return()
endif()
file(WRITE ${WORK}/script.txt "load-landmarks ${LM}\nexport-body ${WORK}/studio.bvh\nquit\n")
execute_process(COMMAND ${SRC}/tests/render/studio/with_xvfb.sh ${STUDIO} --script ${WORK}/script.txt
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 3)
  message("SKIPPED: no OpenGL window could be made (exit 3)\n${out}${err}")
  return()
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dqmotion-studio: exit ${rc}\n${out}\n${err}")
endif()
dqm_expect_match("${out}${err}" "wrote ${WORK}/studio.bvh from the landmark source \\(77 frames\\); in frame C" "the studio's message")
dqm_expect(0 out export ${LM} -o ${WORK}/cli.bvh)
file(READ ${WORK}/studio.bvh a)
file(READ ${WORK}/cli.bvh b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "the studio's BVH differs from dqmotion export's")
endif()
dqm_blender_bvh_check(${WORK}/studio.bvh ${LM} "the studio's BVH")
