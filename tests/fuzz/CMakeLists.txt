# libFuzzer targets (clang only; configured by tests/fuzz/run.cmake with
# -DCMAKE_CXX_COMPILER=clang++ -DCABLELASH_FUZZ=ON). Each links the modules it reads with.
set(_fuzz_targets
  csv_reader=cablelash::io
  trajectory=cablelash::core
  params=cablelash::io
  scenario=cablelash::plant)
foreach(_entry IN LISTS _fuzz_targets)
  string(REPLACE "=" ";" _parts ${_entry})
  list(GET _parts 0 _name)
  list(GET _parts 1 _lib)
  add_executable(fuzz_${_name} fuzz_${_name}.cpp)
  target_link_libraries(fuzz_${_name} PRIVATE ${_lib} cablelash_warnings)
  target_compile_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
endforeach()
