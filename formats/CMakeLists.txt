find_package(toml11 CONFIG REQUIRED)
add_library(granfd_formats
  src/hdf5.cpp
  src/trajectory.cpp
  src/axis_selection.cpp
  src/h5md_reader.cpp
  src/h5md_writer.cpp
  src/granfd_schema.cpp
  src/lammps_dump_reader.cpp
  src/array_reader.cpp
  src/extxyz_reader.cpp
  src/unwrap.cpp
  src/import.cpp
  src/export.cpp
  src/protocol_file.cpp
  src/validate.cpp
  src/results_writer.cpp
  src/archive.cpp)
add_library(granfd::formats ALIAS granfd_formats)
target_include_directories(granfd_formats PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_include_directories(granfd_formats SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(granfd_formats PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(granfd_formats PRIVATE ${HDF5_C_LIBRARIES} toml11::toml11 $<BUILD_INTERFACE:granfd_version>
                      PUBLIC granfd::core $<BUILD_INTERFACE:granfd_warnings>)
set_target_properties(granfd_formats PROPERTIES EXPORT_NAME formats)
