# The Python module: `import granfd` with Debian's /usr/bin/python3 (pybind11-dev, python3-numpy).
# Built into <build>/python/granfd (PYTHONPATH=<build>/python), installed into the prefix's
# site-packages (lib/python3/dist-packages, as Debian's python3 reads it).
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "granfd: pybind11 or Python 3 not found: no Python module (Debian: pybind11-dev python3-dev)")
  return()
endif()
pybind11_add_module(_granfd module.cpp)
target_link_libraries(_granfd PRIVATE granfd_cli granfd_warnings)
set(GRANFD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/granfd)
set_target_properties(_granfd PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRANFD_PYTHON_DIR})
set(GRANFD_PYTHON_SOURCES __init__.py plot.py)
set(GRANFD_PYTHON_COPIES "")
foreach(source ${GRANFD_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${GRANFD_PYTHON_DIR}/${source}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/granfd/${source} ${GRANFD_PYTHON_DIR}/${source}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granfd/${source})
  list(APPEND GRANFD_PYTHON_COPIES ${GRANFD_PYTHON_DIR}/${source})
endforeach()
add_custom_target(granfd_python_package ALL DEPENDS ${GRANFD_PYTHON_COPIES} _granfd)
install(TARGETS _granfd LIBRARY DESTINATION lib/python3/dist-packages/granfd)
install(FILES granfd/__init__.py granfd/plot.py DESTINATION lib/python3/dist-packages/granfd)
set(GRANFD_PYTHON_PATH ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
