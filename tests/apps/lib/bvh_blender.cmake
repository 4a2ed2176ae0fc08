# dqm_blender_bvh_check(BVH LANDMARKS WHAT): Blender's BVH importer (Debian's blender, headless)
# opens BVH and its joints' positions match dqmotion's own forward kinematics of LANDMARKS
# (dqm_bvh_joints, ${BVH_JOINTS}) within 1e-5 m (tests/apps/bvh_blender.py does the import).
# Blender computes in single precision: ~1e-7 relative per product over chains of up to 8 joints
# at ~2.5 m from the origin, a few micrometres; 1e-5 m (10 um) is the tolerance. Needs ${BLENDER},
# ${BVH_JOINTS} and ${WORK}.
set(_DQM_BVH_BLENDER_PY ${CMAKE_CURRENT_LIST_DIR}/../bvh_blender.py)
function(dqm_blender_bvh_check BVH LANDMARKS WHAT)
  execute_process(COMMAND ${BVH_JOINTS} ${BVH} ${LANDMARKS} RESULT_VARIABLE rc OUTPUT_FILE ${WORK}/joints.txt
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "dqm_bvh_joints: exit ${rc}\n${err}")
  endif()
  execute_process(
    COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1
            --python-expr "import runpy; runpy.run_path('${_DQM_BVH_BLENDER_PY}', run_name='__main__')"
            -- ${BVH} ${WORK}/joints.txt 1e-5
    RESULT_VARIABLE rc OUTPUT_VARIABLE bout ERROR_VARIABLE berr)
  string(REGEX MATCHALL "BVH_BLENDER[^\n]*" report "${bout}")
  string(REPLACE ";" "\n" report "${report}")
  message(STATUS "Blender on ${WHAT}:\n${report}")
  if(NOT rc EQUAL 0 OR NOT bout MATCHES "BVH_BLENDER_OK")
    message(FATAL_ERROR "Blender's BVH import check of ${WHAT} failed (exit ${rc}):\n${bout}\n${berr}")
  endif()
endfunction()
