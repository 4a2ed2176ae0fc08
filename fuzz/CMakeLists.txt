# libFuzzer targets, one per reader (design §6 "every parser fuzzed"). Built with the `fuzz` preset
# (clang++, DQM_BUILD_FUZZ=ON); scripts/fuzz builds and runs them.
#
# Each fuzz_<name>.cpp here is the target fuzz_<name>. Its first line may say which libraries it
# needs ("// needs: io vision"); a target whose libraries do not exist (yet) is skipped. Seeds
# come from fuzz/corpus/<name>/ (committed, small text files) and, for binary formats, from
# generators run by scripts/fuzz. fuzz/regressions/<name>/ keeps inputs that once crashed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DQM_BUILD_FUZZ needs clang++ (use the `fuzz` preset)")
endif()

set(DQM_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=all)
# Instrument the libraries for coverage feedback and the sanitizers. Warnings stay visible but do
# not fail this build: the warnings gate is the GCC build (clang warns about different things).
foreach(lib dqm_geometry dqm_motion dqm_capture dqm_io dqm_vision)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${DQM_FUZZ_SAN}
      -fno-omit-frame-pointer -g -Wno-error -Wno-unknown-warning-option)
    target_link_options(${lib} INTERFACE ${DQM_FUZZ_SAN})
  endif()
endforeach()

# fuzz_tflite needs only the model reader and its XNNPACK mapping: they are built here from their
# two sources (instrumented like the libraries) instead of linking the whole vision library, so
# the fuzz build (CI) does not compile the tracker, frame sources and overlays, which no fuzz
# target runs. A target that says "needs: vision" links this reader.
if(TARGET dqm_vision)
  find_package(Threads REQUIRED)
  add_library(fuzz_vision_reader STATIC ${PROJECT_SOURCE_DIR}/src/vision/tflite_model.cpp
    ${PROJECT_SOURCE_DIR}/src/vision/xnn_network.cpp)
  target_include_directories(fuzz_vision_reader PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_include_directories(fuzz_vision_reader SYSTEM PRIVATE ${XNNPACK_INCLUDE_DIR} ${FLATBUFFERS_INCLUDE_DIR})
  target_link_libraries(fuzz_vision_reader PUBLIC Threads::Threads PRIVATE ${XNNPACK_LIBRARY} ${PTHREADPOOL_LIBRARY})
  target_compile_options(fuzz_vision_reader PRIVATE -fsanitize=fuzzer-no-link ${DQM_FUZZ_SAN}
    -fno-omit-frame-pointer -g -Wno-error -Wno-unknown-warning-option)
  target_link_options(fuzz_vision_reader INTERFACE ${DQM_FUZZ_SAN})
endif()

set(DQM_FUZZ_TARGETS "")
file(GLOB DQM_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${DQM_FUZZERS})
  get_filename_component(stem ${src} NAME_WE)
  file(STRINGS ${src} needs_line LIMIT_COUNT 1 REGEX "^// needs:")
  string(REGEX REPLACE "^// needs:" "" needs "${needs_line}")
  separate_arguments(needs)
  list(TRANSFORM needs REPLACE "^(.+)$" "dqm_\\1")  # the line names layers; their targets are dqm_<layer>
  set(ok TRUE)
  foreach(lib ${needs})
    if(NOT TARGET ${lib})
      set(ok FALSE)
    endif()
  endforeach()
  if(NOT ok)
    message(STATUS "fuzz: skipping ${stem} (needs ${needs})")
    continue()
  endif()
  add_executable(${stem} ${src})
  target_compile_options(${stem} PRIVATE -fsanitize=fuzzer ${DQM_FUZZ_SAN} -fno-omit-frame-pointer -g)
  target_link_options(${stem} PRIVATE -fsanitize=fuzzer ${DQM_FUZZ_SAN})
  list(TRANSFORM needs REPLACE "^dqm_vision$" "fuzz_vision_reader")
  target_link_libraries(${stem} PRIVATE ${needs})
  target_include_directories(${stem} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  string(REGEX REPLACE "^fuzz_" "" name ${stem})
  list(APPEND DQM_FUZZ_TARGETS ${name})
endforeach()

# Seed generators for binary formats (run by scripts/fuzz into the build tree, never committed).
add_executable(make_journal_seeds make_journal_seeds.cpp)
target_link_libraries(make_journal_seeds PRIVATE dqm_io)
target_link_options(make_journal_seeds PRIVATE ${DQM_FUZZ_SAN})

add_executable(make_text_seeds make_text_seeds.cpp)
target_link_libraries(make_text_seeds PRIVATE dqm_io)
target_include_directories(make_text_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_options(make_text_seeds PRIVATE ${DQM_FUZZ_SAN})

add_custom_target(dqm_fuzz_all)
foreach(name ${DQM_FUZZ_TARGETS})
  add_dependencies(dqm_fuzz_all fuzz_${name})
endforeach()
add_dependencies(dqm_fuzz_all make_journal_seeds make_text_seeds)
# The list scripts/fuzz runs.
string(REPLACE ";" "\n" DQM_FUZZ_LIST "${DQM_FUZZ_TARGETS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${DQM_FUZZ_LIST}\n")
