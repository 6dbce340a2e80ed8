# Cross build for 32-bit ARMv7 with hard float (Cortex-A9 class, the Bebop 2's own
# processor): Debian's g++-arm-linux-gnueabihf against an armhf sysroot
# (scripts/sysroot armhf ...), tests under qemu-arm. Preset armhf.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CINEMESH_TRIPLE arm-linux-gnueabihf)
set(CINEMESH_DEBIAN_ARCH armhf)
set(CINEMESH_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
# GCC notes on every std::vector of aggregates that its ARM parameter passing changed in
# GCC 7.1: nothing here links against code built with GCC 6 or older.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
