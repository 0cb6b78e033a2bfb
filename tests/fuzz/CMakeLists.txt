# libFuzzer targets (clang only): configure with -DHANDEYE_FUZZ=ON and CXX=clang++; see run.sh.
function(handeye_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} handeye_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

handeye_add_fuzzer(dataset_fuzzer handeye_api)
handeye_add_fuzzer(pose_fuzzer handeye_api)
handeye_add_fuzzer(router_fuzzer handeye_server)
