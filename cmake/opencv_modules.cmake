# The OpenCV modules the nodes use (core, imgproc, imgcodecs; objdetect and dnn for the
# person detector) as the targets opencv_core, opencv_imgproc, ... OpenCV's own CMake package
# (libopencv-dev) pulls in every module Debian builds (contrib, dnn, viz and theirs:
# far more than a companion computer's sysroot should hold), so where it is missing
# the modules are imported from their own -dev packages (libopencv-core-dev, ...).
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs objdetect dnn)
if(NOT OpenCV_FOUND)
  find_path(CINEMESH_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  if(NOT CINEMESH_OPENCV_INCLUDE_DIR)
    message(FATAL_ERROR "OpenCV 4 not found: neither its CMake package (libopencv-dev) nor the headers "
                        "of libopencv-core-dev")
  endif()
  foreach(module core imgproc imgcodecs objdetect dnn)
    find_library(CINEMESH_OPENCV_${module} opencv_${module})
    if(NOT CINEMESH_OPENCV_${module})
      message(FATAL_ERROR "OpenCV module ${module} not found (Debian package libopencv-${module}-dev)")
    endif()
    add_library(opencv_${module} SHARED IMPORTED)
    set_target_properties(opencv_${module} PROPERTIES IMPORTED_LOCATION ${CINEMESH_OPENCV_${module}}
                                                      INTERFACE_INCLUDE_DIRECTORIES ${CINEMESH_OPENCV_INCLUDE_DIR})
  endforeach()
  set_property(TARGET opencv_imgproc opencv_imgcodecs opencv_objdetect opencv_dnn PROPERTY INTERFACE_LINK_LIBRARIES opencv_core)
  message(STATUS "OpenCV: core, imgproc, imgcodecs, objdetect, dnn imported from ${CINEMESH_OPENCV_INCLUDE_DIR}")
endif()
