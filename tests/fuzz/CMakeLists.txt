# libFuzzer targets (the fuzz preset only: clang 14, ASan + UBSan). Each
# reads the committed seeds of corpus/<target>/; the CTest label `fuzz` runs
# each for RELOKI_FUZZ_SECONDS on them. A long run: docs/reliability.md.
set(RELOKI_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in the test suite")
# One seed, so a run of the suite mutates the same way every time and a
# failure repeats; the long runs of docs/reliability.md draw their own.
set(RELOKI_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the suite's fuzz runs")

# Every fuzz target, so the fuzz build preset builds each one added here
# (and nothing else of the tree).
add_custom_target(fuzz_targets)

# reloki_fuzz_target(<name> [QT] [CORPUS <seeds>] LIBS <libs...>):
# fuzz_<name> from fuzz_<name>.cpp, with a smoke test on corpus/<seeds>
# (default corpus/<name>).
function(reloki_fuzz_target name)
  cmake_parse_arguments(arg "QT" "CORPUS" "LIBS" ${ARGN})
  if(NOT arg_CORPUS)
    set(arg_CORPUS ${name})
  endif()
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE ${arg_LIBS})
  if(arg_QT)
    reloki_qt_defaults(${target})
  else()
    reloki_target_defaults(${target})
  endif()
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${target})

  # New inputs go to a folder in the build tree, never into the committed
  # seeds (libFuzzer writes to the first corpus folder it is given).
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
  file(MAKE_DIRECTORY ${work} ${artifacts})
  add_test(NAME fuzz.${name}
    COMMAND ${target} -seed=${RELOKI_FUZZ_SEED} -max_total_time=${RELOKI_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -malloc_limit_mb=512 -print_final_stats=1 -artifact_prefix=${artifacts}/
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${arg_CORPUS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 180
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;ASAN_OPTIONS=detect_leaks=1")
endfunction()

reloki_fuzz_target(frame_decoder QT LIBS reloki::device)
reloki_fuzz_target(config_file LIBS reloki::model)
reloki_fuzz_target(session_reader QT LIBS reloki::device Qt6::Core Qt6::Sql)
reloki_fuzz_target(estimate_csv LIBS reloki::model)
reloki_fuzz_target(correction_table LIBS reloki::model)
reloki_fuzz_target(foxglove_client_message LIBS reloki::model)
reloki_fuzz_target(firmware_parser QT LIBS reloki::firmware reloki::device)
# Seeds: the session_reader ones (it replays the same files).
reloki_fuzz_target(replay_pacing QT CORPUS session_reader LIBS reloki::device Qt6::Core Qt6::Sql)
