# Cross build for aarch64 companion computers (Jetson, Raspberry Pi 4/5 on a
# 64-bit OS): Debian's g++-aarch64-linux-gnu against an arm64 sysroot
# (scripts/sysroot arm64 ...), tests under qemu-aarch64. Presets aarch64, aarch64-nodes.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CINEMESH_TRIPLE aarch64-linux-gnu)
set(CINEMESH_DEBIAN_ARCH arm64)
set(CINEMESH_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
