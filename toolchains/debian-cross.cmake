# Shared part of the cross toolchains: Debian's cross compiler for the triple the
# including file names (CINEMESH_TRIPLE, CINEMESH_DEBIAN_ARCH, CINEMESH_QEMU), the
# target's libraries from a sysroot that scripts/sysroot makes, and qemu-user so
# that ctest runs the target's tests under emulation.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${CINEMESH_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${CINEMESH_TRIPLE}-g++)

# The sysroot: build/sysroot/ARCH of the source tree unless CINEMESH_SYSROOT names
# another (the environment variable, so try_compile projects see it too).
if(DEFINED ENV{CINEMESH_SYSROOT})
  set(CMAKE_SYSROOT $ENV{CINEMESH_SYSROOT})
else()
  get_filename_component(CMAKE_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../build/sysroot/${CINEMESH_DEBIAN_ARCH}" ABSOLUTE)
endif()
if(NOT EXISTS "${CMAKE_SYSROOT}/usr/include/stdio.h")
  message(FATAL_ERROR "No ${CINEMESH_DEBIAN_ARCH} sysroot at ${CMAKE_SYSROOT}: "
                      "make it with 'scripts/sysroot ${CINEMESH_DEBIAN_ARCH} libraries' (or 'nodes')")
endif()
set(CMAKE_LIBRARY_ARCHITECTURE ${CINEMESH_TRIPLE})

# Programs (idlc, the code generator) come from the host; everything else from the target.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# qemu-user runs the target's executables (the tests, gtest's discovery) with the
# sysroot's loader and libraries.
find_program(CINEMESH_QEMU_PROGRAM ${CINEMESH_QEMU})
if(CINEMESH_QEMU_PROGRAM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${CINEMESH_QEMU_PROGRAM} -L ${CMAKE_SYSROOT})
else()
  message(WARNING "${CINEMESH_QEMU} not found (Debian package qemu-user): the target's tests cannot run here")
endif()
