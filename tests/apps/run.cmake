# `dqmotion run` end to end: a batch with a good landmark file and a missing one (the good one is
# processed, the failure reported, exit code 2), the files of the result folder parsed back, and —
# when the tracker and its models are there — a Debian sample video from pixels to motions.
# Included by tests/apps/CMakeLists.txt (registers the tests) and run as their script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME apps_run
    COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> -DOSIM_CHECK=$<TARGET_FILE:dqm_opensim_check> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_run
            -DSRC=${PROJECT_SOURCE_DIR} -DPART=batch -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(apps_run PROPERTIES TIMEOUT 600)
  # the video test needs the tracker, the sample video (opencv-doc) and the models
  # (scripts/fetch-models); without them at configure time it is not registered
  set(DQM_RUN_VIDEO /usr/share/doc/opencv-doc/examples/data/vtest.avi)
  set(DQM_RUN_MODELS $ENV{DQM_MODEL_DIR})
  if(NOT DQM_RUN_MODELS)
    set(DQM_RUN_MODELS $ENV{HOME}/.cache/dqmotion/models)
  endif()
  if(TARGET dqm_vision AND EXISTS ${DQM_RUN_VIDEO} AND EXISTS ${DQM_RUN_MODELS}/pose_landmark_full.tflite)
    add_test(NAME apps_run_video
      COMMAND ${CMAKE_COMMAND} -DDQMOTION=$<TARGET_FILE:dqmotion> -DOSIM_CHECK=$<TARGET_FILE:dqm_opensim_check> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_run_video
              -DSRC=${PROJECT_SOURCE_DIR} -DPART=video -DVIDEO=${DQM_RUN_VIDEO} -P ${CMAKE_CURRENT_LIST_FILE})
    # its `track` child writes the overlay video through OpenCV's videoio: no leak check under ASan
    set_tests_properties(apps_run_video PROPERTIES TIMEOUT 900
      ENVIRONMENT "DQM_MODEL_DIR=${DQM_RUN_MODELS};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  else()
    message(STATUS "apps_run_video not registered: needs the vision library, ${DQM_RUN_VIDEO} and the models in ${DQM_RUN_MODELS}")
  endif()
  return()
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/lib/expect.cmake)

if(PART STREQUAL "batch")
  # the built-in recording twice (two jobs, two folders) and a missing input
  file(COPY ${SRC}/data/landmarks/arm_raise.jsonl DESTINATION ${WORK}/in)
  file(COPY ${SRC}/data/landmarks/arm_raise.jsonl DESTINATION ${WORK}/in2)
  dqm_expect(2 out run ${WORK}/in/arm_raise.jsonl ${WORK}/missing.jsonl ${WORK}/in2/arm_raise.jsonl
             -o ${WORK}/out --jobs 2 --no-pictures --parts all-limbs,right-wrist,right-hand)
  set(batch_out "${out}")
  dqm_expect_match("${out}" "2 of 3 input\\(s\\) done, 1 failed" "batch summary")
  dqm_expect_match("${out}" "missing.jsonl -> [^\n]*\\[FAILED\\]" "failure reported")
  foreach(d arm_raise arm_raise-2)
    set(D ${WORK}/out/${d})
    foreach(f session.json right-upper-arm.csv right-upper-arm-key-positions.csv joints.trc
              right-upper-arm-key-positions-screw.csv
              right-upper-arm-key-positions-interpolate-p3-centripetal.csv right-upper-arm-fit-p3-chord.csv)
      dqm_expect_file(${D}/${f})
    endforeach()
  endforeach()
  set(D ${WORK}/out/arm_raise)
  # the session parses back and holds the captures and the motion definitions
  dqm_expect(0 out export ${D}/session.json -o ${WORK}/arm.csv --parts right-upper-arm)
  file(READ ${D}/session.json js)
  string(JSON nmot LENGTH "${js}" motions)
  if(nmot LESS 6)
    message(FATAL_ERROR "session holds ${nmot} motion definitions, expected >= 6")
  endif()
  string(JSON lmf GET "${js}" landmarks file)
  dqm_expect_match("${lmf}" "arm_raise.jsonl$" "landmark file reference")
  # three key positions of the raised arm (hanging, 45, 90 degrees)
  dqm_expect_lines(${D}/right-upper-arm-key-positions.csv "^[0-9]" 3 "key positions of the right upper arm")
  dqm_expect(0 out export ${D}/joints.trc -o ${WORK}/wrist.json)
  dqm_expect_opensim(${D}/joints.trc)
  # --formats (issue 14 item 6): by default a result folder also gets the joint angles (.mot, by
  # OpenSim's rules), the body skeleton (BVH of every frame) and the glTF scene; their own tests
  # load them in Blender and three.js (bvh.cmake, gltf.cmake)
  # (the batch kept only --parts tracks: no body landmarks for those two, which it says)
  dqm_expect_match("${batch_out}" "skipped: angles.mot, body.bvh: they need the 33 body landmarks" "no .mot/BVH said")
  dqm_expect(0 out run ${WORK}/in/arm_raise.jsonl -o ${WORK}/out-all --no-pictures)
  set(A ${WORK}/out-all/arm_raise)
  dqm_expect_opensim(${A}/angles.mot)
  file(STRINGS ${A}/body.bvh bvh_head LIMIT_COUNT 1)
  file(STRINGS ${A}/body.bvh bvh_frames REGEX "^Frames:")
  if(NOT bvh_head STREQUAL "HIERARCHY" OR NOT bvh_frames STREQUAL "Frames: 77")
    message(FATAL_ERROR "run's body.bvh: '${bvh_head}', '${bvh_frames}' (want HIERARCHY, Frames: 77)")
  endif()
  file(READ ${A}/scene.glb glb_magic LIMIT 4 HEX)
  if(NOT glb_magic STREQUAL "676c5446")  # "glTF"
    message(FATAL_ERROR "run's scene.glb does not start with the binary glTF magic: '${glb_magic}'")
  endif()
  # --formats picks: only those (and the session), nothing else
  dqm_expect(0 out run ${WORK}/in/arm_raise.jsonl -o ${WORK}/out-f --no-pictures --formats csv,bvh)
  foreach(f session.json right-upper-arm.csv body.bvh)
    dqm_expect_file(${WORK}/out-f/arm_raise/${f})
  endforeach()
  foreach(f joints.trc angles.mot scene.glb viewer.html)
    if(EXISTS ${WORK}/out-f/arm_raise/${f})
      message(FATAL_ERROR "run --formats csv,bvh wrote ${f}")
    endif()
  endforeach()
  dqm_expect(1 out run ${WORK}/in/arm_raise.jsonl -o ${WORK}/out-g --formats csv,fbx)
  dqm_expect_match("${out}" "unknown format 'fbx'" "run --formats with an unknown name")
  # the built-in recording carries world landmarks: poses in the metric camera frame C, and no seed
  # .txt (the seed app's pixel format), which the summary says
  file(STRINGS ${D}/right-upper-arm.csv units REGEX "^# units: ")
  dqm_expect_match("${units}" "^# units: m$" "camera-frame units")
  dqm_expect_match("${batch_out}" "skipped: seed .txt: it holds the seed app's pixel frame W" "seed .txt skipped")
  dqm_expect(0 out run ${WORK}/in/arm_raise.jsonl -o ${WORK}/out-px --no-pictures --frame pixels --parts all-limbs)
  dqm_expect_file(${WORK}/out-px/arm_raise/seed-limb-key-positions.txt)
  dqm_expect(0 out export ${WORK}/out-px/arm_raise/seed-limb-key-positions.txt -o ${WORK}/limb-keys.csv)
  # all good: exit 0
  dqm_expect(0 out run ${WORK}/in/arm_raise.jsonl -o ${WORK}/out-ok --no-pictures --space planar --parts spine)
  dqm_expect_file(${WORK}/out-ok/arm_raise/spine.csv)
  # usage
  dqm_expect(1 out run -o ${WORK}/x)
  dqm_expect(0 out run --help)
  dqm_expect_match("${out}" "Examples:" "run --help example")
endif()

if(PART STREQUAL "video")
  dqm_expect(0 out run ${VIDEO} -o ${WORK}/out --frames 60 --parts all-joints,all-limbs)
  set(D ${WORK}/out/vtest)
  dqm_expect_file(${D}/landmarks.jsonl)
  dqm_expect_file(${D}/session.json)
  dqm_expect_lines(${D}/landmarks.jsonl "" 60 "tracked frames of ${VIDEO}")
  dqm_expect(0 out export ${D}/landmarks.jsonl -o ${WORK}/v.json --parts all-joints)
  # OpenSim (issue 14): the run's joints TRC, the 33 landmarks and the joint angles of the video
  dqm_expect(0 out export ${D}/landmarks.jsonl -o ${WORK}/v.trc)
  foreach(f ${D}/joints.trc ${WORK}/v.trc)
    dqm_expect_opensim(${f})
  endforeach()
  # the joint angles: written and read by OpenSim's rules, or (the first 60 frames of vtest.avi may
  # show nobody the tracker finds) refused naming the landmarks, with no file
  execute_process(COMMAND ${DQMOTION} export ${D}/landmarks.jsonl -o ${WORK}/v.mot RESULT_VARIABLE rc
                  OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(rc EQUAL 0)
    dqm_expect_opensim(${WORK}/v.mot)
  else()
    dqm_expect_match("${e}" "hip_flexion_r needs" ".mot refusal names the missing landmarks")
    if(EXISTS ${WORK}/v.mot)
      message(FATAL_ERROR "a refused .mot was written")
    endif()
  endif()
endif()
