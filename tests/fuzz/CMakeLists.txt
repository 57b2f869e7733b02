# libFuzzer targets (issue 25; docs/testing.md "Fuzzing"). Every build makes their replay binaries,
# which run the kept corpus (tests/fuzz/corpus/<target>: seeds and the inputs that found bugs) as
# regression tests; a clang build with -DAFFORD_FUZZ=ON also makes the fuzzers
# (scripts/fuzz-nightly.sh runs each for a fixed time).
set(deps_cloud_headers afford_perception)
set(deps_map afford_reachability)
set(deps_urdf afford_robot)
set(deps_expression afford_statechart)
foreach(t cloud_headers map urdf expression)
  add_executable(fuzz_${t}_replay targets/fuzz_${t}.cpp targets/replay_main.cpp)
  target_link_libraries(fuzz_${t}_replay PRIVATE ${deps_${t}})
  afford_target_warnings(fuzz_${t}_replay)
  add_test(NAME fuzz_${t}_corpus_test
           COMMAND fuzz_${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_${t}_corpus_test PROPERTIES LABELS fuzz TIMEOUT 120)
  if(AFFORD_FUZZ)
    add_executable(fuzz_${t} targets/fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${deps_${t}})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    afford_target_warnings(fuzz_${t})
  endif()
endforeach()

afford_scale_tests()
