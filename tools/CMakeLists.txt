add_executable(granfd
  main.cpp
  reader_options.cpp
  output_files.cpp
  cmd_info.cpp
  cmd_validate.cpp
  cmd_import.cpp
  cmd_simulate.cpp
  cmd_analyze.cpp
  plots.cpp)
target_link_libraries(granfd PRIVATE granfd::formats granfd::simulate granfd::analyze granfd_version CLI11::CLI11 granfd_warnings)
