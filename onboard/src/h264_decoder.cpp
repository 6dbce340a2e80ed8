#include "cinemesh/onboard/h264_decoder.hpp"

#include "cinemesh/onboard/ffmpeg.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <stdexcept>

namespace cinemesh {
struct H264Decoder::Codec {
  AVCodecContext* context = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  SwsContext* scaler = nullptr;
  int width = 0, height = 0, format = -1;  // what the scaler was made for

  ~Codec() {
    sws_freeContext(scaler);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&context);
  }
};

H264Decoder::H264Decoder() : codec_(std::make_unique<Codec>()) {
  quiet_ffmpeg_log();  // a damaged stream's complaints are counted in statistics()
  const AVCodec* h264 = avcodec_find_decoder(AV_CODEC_ID_H264);
  if (h264 == nullptr) throw std::runtime_error("libavcodec has no H.264 decoder");
  codec_->context = avcodec_alloc_context3(h264);
  codec_->packet = av_packet_alloc();
  codec_->frame = av_frame_alloc();
  if (codec_->context == nullptr || codec_->packet == nullptr || codec_->frame == nullptr) {
    throw std::runtime_error("H.264 decoder: out of memory");
  }
  // One thread, no frame reordering delay: each access unit's picture comes out at once
  // (and the same way on every run: lock-step flights stay alike).
  codec_->context->thread_count = 1;
  codec_->context->flags |= AV_CODEC_FLAG_LOW_DELAY;
  if (const int error = avcodec_open2(codec_->context, h264, nullptr); error < 0) {
    throw std::runtime_error("cannot open the H.264 decoder: " + ffmpeg_error(error));
  }
}

H264Decoder::~H264Decoder() = default;

std::optional<cv::Mat> H264Decoder::decode(std::span<const std::uint8_t> annex_b) {
  ++statistics_.access_units;
  if (annex_b.empty()) return std::nullopt;
  Codec& c = *codec_;
  // libavcodec reads up to AV_INPUT_BUFFER_PADDING_SIZE bytes past the end: a padded copy.
  if (const int error = av_new_packet(c.packet, static_cast<int>(annex_b.size())); error < 0) {
    ++statistics_.errors;
    last_error_ = ffmpeg_error(error);
    return std::nullopt;
  }
  std::copy(annex_b.begin(), annex_b.end(), c.packet->data);
  const int sent = avcodec_send_packet(c.context, c.packet);
  av_packet_unref(c.packet);
  if (sent < 0 && sent != AVERROR(EAGAIN)) {
    ++statistics_.errors;
    last_error_ = ffmpeg_error(sent);
  }
  std::optional<cv::Mat> picture;
  while (avcodec_receive_frame(c.context, c.frame) == 0) {
    const AVFrame& f = *c.frame;
    if (f.width <= 0 || f.height <= 0) continue;
    if (f.width != c.width || f.height != c.height || f.format != c.format) {
      if (c.width != 0) ++statistics_.size_changes;
      sws_freeContext(c.scaler);
      // Bit-exact conversion: a companion computer's ARM build sees the very pixels an x86 one
      // does (H.264 decoding itself is bit-exact by the standard).
      c.scaler = sws_getContext(f.width, f.height, static_cast<AVPixelFormat>(f.format), f.width, f.height,
                                AV_PIX_FMT_BGR24, SWS_BILINEAR | SWS_BITEXACT | SWS_ACCURATE_RND, nullptr, nullptr,
                                nullptr);
      c.width = f.width;
      c.height = f.height;
      c.format = f.format;
    }
    if (c.scaler == nullptr) {
      ++statistics_.errors;
      last_error_ = "no conversion from pixel format " + std::to_string(f.format) + " to BGR";
      av_frame_unref(c.frame);
      continue;
    }
    // swscale's vector code writes a little past a row that is not a multiple of its
    // width (856 x 3 bytes is not): a spare row takes that, the picture is the rows above.
    cv::Mat bgr = cv::Mat(f.height + 1, f.width, CV_8UC3).rowRange(0, f.height);
    std::uint8_t* planes[] = {bgr.data};
    const int strides[] = {static_cast<int>(bgr.step)};
    sws_scale(c.scaler, f.data, f.linesize, 0, f.height, planes, strides);
    av_frame_unref(c.frame);
    ++statistics_.pictures;
    picture = std::move(bgr);
  }
  return picture;
}

}  // namespace cinemesh
