# A program built against an installed granfd (find_package), as a user's would be: the install
# test configures, builds and runs it.
cmake_minimum_required(VERSION 3.25)
project(granfd_consumer LANGUAGES CXX)  # C++ only: the package enables the C that FindHDF5 needs
set(CMAKE_CXX_STANDARD 20)
find_package(granfd REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE granfd::analyze granfd::simulate)
