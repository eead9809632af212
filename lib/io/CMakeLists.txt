# cablelash::io — core + nlohmann-json + TBB: CSV reader and writer, files written whole
# or not at all, parameter files.
cablelash_module(io
  SOURCES src/csv_input.cpp src/file_io.cpp src/csv_writer.cpp src/csv_reader.cpp src/csv_tokenizer.cpp src/csv_fast_path.cpp
          src/csv_source.cpp src/json_reader.cpp src/params_io.cpp src/output_set.cpp src/compensate.cpp src/provenance_json.cpp
          src/open_files.cpp src/load_compensator.cpp
  DEPENDS cablelash::core nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS TBB::tbb)
