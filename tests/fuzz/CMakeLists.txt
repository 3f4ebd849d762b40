# libFuzzer targets for every parser of outside input (configure with the `fuzz` preset: clang,
# ASan + UBSan, coverage instrumentation everywhere). scripts/fuzz runs them on seed corpora
# from ../shared and the crash regressions in tests/fuzz/regressions/.
set(CANYON_FUZZ_TARGETS "")
function(canyon_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(CANYON_FUZZ_TARGETS ${CANYON_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()
canyon_fuzzer(fuzz_nav canyon::gnss canyon::geo canyon::core)
canyon_fuzzer(fuzz_sp3 canyon::gnss canyon::geo canyon::core)
canyon_fuzzer(fuzz_obs canyon::gnss canyon::geo canyon::core)
canyon_fuzzer(fuzz_job canyon_job)
canyon_fuzzer(fuzz_manifest canyon_planner)
canyon_fuzzer(fuzz_moving_ai canyon::plan)
canyon_fuzzer(fuzz_text canyon::city canyon::receiver)
add_custom_target(fuzzers DEPENDS ${CANYON_FUZZ_TARGETS})
