# cablelash::io — core + nlohmann-json + TBB: CSV reader and writer, files written whole
# or not at all, parameter files; MATLAB logs through matio where it is found.
set(_io_mat_source src/mat_reader_unavailable.cpp)
if(MATIO_FOUND)
  # matio is loaded when a MAT file is first read (src/matio_library.cpp), not linked: it
  # brings HDF5 and its libraries into every command's start-up otherwise.
  set(_io_mat_source src/mat_reader.cpp src/matio_library.cpp)
  find_library(_io_matio_file NAMES matio HINTS ${MATIO_LIBRARY_DIRS})
  set(_io_matio_soname libmatio.so.11)
  if(_io_matio_file)
    execute_process(COMMAND objdump -p ${_io_matio_file} OUTPUT_VARIABLE _io_matio_dyn ERROR_QUIET)
    if(_io_matio_dyn MATCHES "SONAME +([^ \n]+)")
      set(_io_matio_soname ${CMAKE_MATCH_1})
    endif()
  endif()
endif()
cablelash_module(io
  SOURCES src/csv_input.cpp src/file_io.cpp src/csv_writer.cpp src/csv_reader.cpp src/csv_tokenizer.cpp src/csv_fast_path.cpp
          src/csv_source.cpp src/json_reader.cpp src/params_io.cpp src/output_set.cpp src/compensate.cpp src/compensate_options.cpp src/export_options.cpp src/provenance_json.cpp
          src/open_files.cpp src/mat_detect.cpp ${_io_mat_source} src/load_compensator.cpp
          src/export_c.cpp src/export_c_models.cpp src/export_c_rate_pi.cpp
  DEPENDS cablelash::core nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS TBB::tbb)
if(MATIO_FOUND)
  target_include_directories(cablelash_io PRIVATE ${MATIO_INCLUDE_DIRS})
  target_compile_definitions(cablelash_io PRIVATE CABLELASH_MATIO_SONAME="${_io_matio_soname}")
  target_link_libraries(cablelash_io PRIVATE ${CMAKE_DL_LIBS})
endif()
