# General input and output: strict YAML (read through the option tables) and JSON reading,
# --set overrides, CSV tables, JSON text, atomic output files and the check that outputs
# do not overwrite inputs, the data directory.
heli_add_library(io
  SOURCES atomic_file.cc command_outputs.cc csv_table.cc data_directory.cc input_file.cc json_input.cc yaml_input.cc
          yaml_options.cc yaml_overrides.cc
  PUBLIC heli_common nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
target_compile_definitions(heli_io PRIVATE
  HELI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  HELI_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/heli")
