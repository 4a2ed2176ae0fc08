# dqmotion run --manifest --shard (issue 16 item 5): N shards as parallel local processes over a
# manifest of copies of data/landmarks/arm_raise.jsonl, each input done exactly once, resumable
# (tests/apps/shard_check.sh does the work).
find_program(DQM_BASH bash)
if(DQM_BASH)
  add_test(NAME apps_shard
    COMMAND ${DQM_BASH} ${CMAKE_CURRENT_LIST_DIR}/shard_check.sh $<TARGET_FILE:dqmotion>
            ${PROJECT_SOURCE_DIR}/data/landmarks/arm_raise.jsonl ${CMAKE_CURRENT_BINARY_DIR}/apps_shard)
  set_tests_properties(apps_shard PROPERTIES TIMEOUT 600)
endif()
