add_executable(granfd
  main.cpp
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
target_link_libraries(granfd PRIVATE granfd::formats granfd::simulate granfd::analyze granfd_version CLI11::CLI11
                                     nlohmann_json::nlohmann_json granfd_warnings)
if(GRANFD_MPI)
  target_link_libraries(granfd PRIVATE MPI::MPI_CXX)
  target_compile_definitions(granfd PRIVATE GRANFD_HAVE_MPI)
endif()

# `cmake --install build --prefix ~/.local` puts granfd on ~/.local/bin (the libraries are
# static), with the README, the docs and the examples under share/doc/granfd.
include(GNUInstallDirs)
install(TARGETS granfd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ ${CMAKE_SOURCE_DIR}/examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
