# FFmpeg's libraries the video path uses, as imported targets ffmpeg::avcodec,
# ffmpeg::avutil and ffmpeg::swscale (Debian's libavcodec-dev, libavutil-dev,
# libswscale-dev; in a cross build, from the sysroot). Their headers come in as SYSTEM
# includes, like every third party's.
find_path(CINEMESH_FFMPEG_INCLUDE_DIR libavcodec/avcodec.h)
if(NOT CINEMESH_FFMPEG_INCLUDE_DIR)
  message(FATAL_ERROR "FFmpeg's headers not found (Debian packages libavcodec-dev, libavutil-dev, libswscale-dev)")
endif()
foreach(library avcodec avutil swscale)
  find_library(CINEMESH_FFMPEG_${library} ${library})
  if(NOT CINEMESH_FFMPEG_${library})
    message(FATAL_ERROR "FFmpeg's lib${library} not found (Debian package lib${library}-dev)")
  endif()
  add_library(ffmpeg::${library} SHARED IMPORTED)
  set_target_properties(ffmpeg::${library} PROPERTIES IMPORTED_LOCATION ${CINEMESH_FFMPEG_${library}}
                                                      INTERFACE_INCLUDE_DIRECTORIES ${CINEMESH_FFMPEG_INCLUDE_DIR})
endforeach()
set_property(TARGET ffmpeg::avcodec ffmpeg::swscale PROPERTY INTERFACE_LINK_LIBRARIES ffmpeg::avutil)
