# The fuzz targets in the ordinary build, each replaying its seed corpus once
# (replay_main.cpp): fuzz.replay.<target>, seconds each, in scripts/test (and under ASan +
# UBSan in .ci/run's sanitizer suite). The long libFuzzer budget is fuzz.run (deep lane).
# Included from tests/CMakeLists.txt; the target list is tests/fuzz/CMakeLists.txt's.
set(_fuzz_replay_targets
  csv_reader=cablelash::io
  trajectory=cablelash::core
  params=cablelash::io
  scenario=cablelash::plant)
foreach(_entry IN LISTS _fuzz_replay_targets)
  string(REPLACE "=" ";" _parts ${_entry})
  list(GET _parts 0 _name)
  list(GET _parts 1 _lib)
  if(NOT TARGET ${_lib})
    continue()
  endif()
  add_executable(fuzz_replay_${_name} fuzz/fuzz_${_name}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${_name} PRIVATE ${_lib} cablelash_warnings)
  add_test(NAME fuzz.replay.${_name}
    COMMAND fuzz_replay_${_name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_name})
  set_tests_properties(fuzz.replay.${_name} PROPERTIES LABELS fuzz TIMEOUT 60
    ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz-replay/${_name}")
endforeach()
