# libFuzzer targets (clang only): OBJ, PLY, PLY.gz and scene readers, and merge over parts. Configure with
# -DOC_WITH_FUZZ=ON and clang with -fsanitize=fuzzer-no-link,address,undefined on everything
# (scripts/sanitize.sh does). Seeds: tests/fuzz/seeds/<target>; every input that ever failed is
# kept in tests/fuzz/regressions/<target> and replayed by the unit tests (FuzzRegressions).
foreach(target obj ply ply_gz scene part)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_LIST_DIR}/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE oc_app)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
