# The commands as a library (the executable's main and the Python module call the same
# run_command), and the executable.
add_library(granfd_cli STATIC
  run_command.cpp
  reader_options.cpp
  output_files.cpp
  cmd_info.cpp
  cmd_validate.cpp
  cmd_import.cpp
  cmd_export.cpp
  cmd_simulate.cpp
  cmd_measure.cpp
  parallel_runs.cpp
  cmd_analyze.cpp
  analysis_outputs.cpp
  cmd_merge.cpp
  distributed_analysis.cpp
  report_output.cpp
  plots.cpp
  suggestions.cpp
  cluster.cpp)
target_link_libraries(granfd_cli PUBLIC granfd::formats granfd::simulate granfd::analyze granfd_version CLI11::CLI11
                                        nlohmann_json::nlohmann_json PRIVATE granfd_warnings)
target_include_directories(granfd_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(granfd_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(GRANFD_MPI)
  target_link_libraries(granfd_cli PUBLIC MPI::MPI_CXX)
  target_compile_definitions(granfd_cli PRIVATE GRANFD_HAVE_MPI)
endif()
add_executable(granfd main.cpp)
target_link_libraries(granfd PRIVATE granfd_cli granfd_warnings)

# `cmake --install build --prefix ~/.local` puts granfd on ~/.local/bin (the libraries are
# static), with the README, the docs and the examples under share/doc/granfd.
include(GNUInstallDirs)
install(TARGETS granfd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ ${CMAKE_SOURCE_DIR}/examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
