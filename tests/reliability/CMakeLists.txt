# Reliability tests (design §6): crash safety of the journal, numerical robustness of the engines,
# hostile media for the tracker. Each *_test.cpp here is one test executable `reliability_<stem>`.
set(DQM_REL_LIBS dqm_io dqm_geometry)
foreach(lib dqm_motion dqm_capture dqm_vision)
  if(TARGET ${lib})
    list(APPEND DQM_REL_LIBS ${lib})
  endif()
endforeach()

# The crash test's child process (records to a journal until killed).
add_executable(reliability_journal_child journal_child.cpp)
target_link_libraries(reliability_journal_child PRIVATE dqm_io dqm_geometry)
target_include_directories(reliability_journal_child PRIVATE ${PROJECT_SOURCE_DIR}/tests)
dqm_warnings(reliability_journal_child)

# The leak check's child (leaks on purpose with "leak"); built with the same flags as the tests.
add_executable(reliability_leak_child leak_child.cpp)
dqm_warnings(reliability_leak_child)

file(GLOB DQM_REL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${DQM_REL_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  # A test names the libraries it links in its first line, "// needs: io geometry" (possibly
  # none: "// needs:"); it is skipped while one of them does not exist. Without that line it
  # links every layer there is.
  file(STRINGS ${src} needs_line LIMIT_COUNT 1 REGEX "^// needs:")
  set(libs ${DQM_REL_LIBS})
  set(ok TRUE)
  if(needs_line)
    string(REGEX REPLACE "^// needs:" "" needs "${needs_line}")
    separate_arguments(needs)
    list(TRANSFORM needs REPLACE "^(.+)$" "dqm_\\1")  # the line names layers; their targets are dqm_<layer>
    set(libs ${needs})
    foreach(lib ${needs})
      if(NOT TARGET ${lib})
        set(ok FALSE)
      endif()
    endforeach()
  endif()
  if(NOT ok)
    message(STATUS "reliability: skipping ${stem} (needs ${needs})")
    continue()
  endif()
  set(leaks)
  if(stem STREQUAL "hostile_media_test")
    set(leaks THIRD_PARTY_LEAKS)  # OpenCV videoio plugins (ffmpeg), unloaded before exit
  endif()
  dqm_test(reliability_${stem} SOURCES ${src} LIBS ${libs} ${leaks})
  target_include_directories(reliability_${stem} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(reliability_${stem} PRIVATE
    DQM_JOURNAL_CHILD="$<TARGET_FILE:reliability_journal_child>"
    DQM_LEAK_CHILD="$<TARGET_FILE:reliability_leak_child>"
    DQM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(reliability_${stem} reliability_journal_child reliability_leak_child)
  if(stem STREQUAL "hostile_media_test" AND TARGET dqmotion)
    add_dependencies(reliability_${stem} dqmotion)  # runs `dqmotion track` on a lost camera
  endif()
endforeach()
