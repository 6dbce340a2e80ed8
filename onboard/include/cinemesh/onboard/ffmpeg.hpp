#pragma once
/// @file
/// What the H.264 encoder and decoder share of FFmpeg: its words for an error code, and
/// its log kept quiet (a damaged stream's complaints are counted, not printed).

extern "C" {
#include <libavutil/error.h>
#include <libavutil/log.h>
}

#include <string>

namespace cinemesh {

/// What av_strerror says of @p error.
inline std::string ffmpeg_error(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof text);
  return text;
}

/// Sets FFmpeg's log level to fatal, once per process, from whichever thread comes first.
inline void quiet_ffmpeg_log() {
  static const bool quiet = [] {
    av_log_set_level(AV_LOG_FATAL);
    return true;
  }();
  (void)quiet;
}

}  // namespace cinemesh
