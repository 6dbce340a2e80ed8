#pragma once
/// @file
/// FFmpeg's words for one of its error codes (for the encoder's and decoder's messages).

extern "C" {
#include <libavutil/error.h>
}

#include <string>

namespace cinemesh {

/// What av_strerror says of @p error.
inline std::string ffmpeg_error(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof text);
  return text;
}

}  // namespace cinemesh
