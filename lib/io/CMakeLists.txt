# cablelash::io — core + nlohmann-json + TBB: CSV reader and writer, files written whole
# or not at all, parameter files; MATLAB logs through matio where it is found.
set(_io_mat_source src/mat_reader_unavailable.cpp)
set(_io_mat_deps)
if(MATIO_FOUND)
  set(_io_mat_source src/mat_reader.cpp)
  set(_io_mat_deps PkgConfig::MATIO)
endif()
cablelash_module(io
  SOURCES src/csv_input.cpp src/file_io.cpp src/csv_writer.cpp src/csv_reader.cpp src/csv_tokenizer.cpp src/csv_fast_path.cpp
          src/csv_source.cpp src/json_reader.cpp src/params_io.cpp src/output_set.cpp src/compensate.cpp src/provenance_json.cpp
          src/open_files.cpp src/mat_detect.cpp ${_io_mat_source} src/load_compensator.cpp
          src/export_c.cpp src/export_c_models.cpp src/export_c_rate_pi.cpp
  DEPENDS cablelash::core nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS TBB::tbb ${_io_mat_deps})
