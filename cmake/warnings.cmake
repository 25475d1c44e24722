# One INTERFACE target carries the warning flags (and the sanitizers) for every granfd target.
add_library(granfd_warnings INTERFACE)
target_compile_options(granfd_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(GRANFD_SANITIZE)
  target_compile_options(granfd_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(granfd_warnings INTERFACE -fsanitize=address,undefined)
endif()
