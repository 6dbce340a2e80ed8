#include "cinemesh/hil/h264_encoder.hpp"

#include "cinemesh/onboard/ffmpeg.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cinemesh::hil {
struct H264Encoder::Codec {
  AVCodecContext* context = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scaler = nullptr;

  ~Codec() {
    sws_freeContext(scaler);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&context);
  }
};

H264Encoder::H264Encoder(H264EncoderConfig config) : config_(config), codec_(std::make_unique<Codec>()) {
  if (config_.width <= 0 || config_.height <= 0 || config_.width % 2 != 0 || config_.height % 2 != 0) {
    throw std::runtime_error("H.264 encoder: frame size " + std::to_string(config_.width) + " x " +
                             std::to_string(config_.height) + " is not positive and even");
  }
  if (!(config_.frame_rate > 0.0 && config_.frame_rate <= 120.0)) {
    throw std::runtime_error("H.264 encoder: frame rate " + std::to_string(config_.frame_rate) + " is not in (0, 120]");
  }
  quiet_ffmpeg_log();  // libx264's statistics at the end are not the bench's output
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (x264 == nullptr) throw std::runtime_error("libavcodec has no libx264 encoder (Debian's libavcodec59 has)");
  Codec& c = *codec_;
  c.context = avcodec_alloc_context3(x264);
  c.frame = av_frame_alloc();
  c.packet = av_packet_alloc();
  if (c.context == nullptr || c.frame == nullptr || c.packet == nullptr) throw std::runtime_error("H.264 encoder: out of memory");
  const int rate = static_cast<int>(std::lround(config_.frame_rate * 1000.0));
  c.context->width = config_.width;
  c.context->height = config_.height;
  c.context->pix_fmt = AV_PIX_FMT_YUV420P;
  c.context->time_base = AVRational{1000, rate};
  c.context->framerate = AVRational{rate, 1000};
  c.context->gop_size = keyframe_interval();
  c.context->max_b_frames = 0;
  c.context->thread_count = 1;
  av_opt_set(c.context->priv_data, "preset", "ultrafast", 0);
  av_opt_set(c.context->priv_data, "tune", "zerolatency", 0);
  av_opt_set_int(c.context->priv_data, "crf", config_.crf, 0);
  av_opt_set(c.context->priv_data, "forced-idr", "1", 0);
  const std::string params = "scenecut=0:slice-max-size=" + std::to_string(config_.max_slice_bytes) +
                             ":keyint=" + std::to_string(keyframe_interval()) +
                             ":min-keyint=" + std::to_string(keyframe_interval());
  av_opt_set(c.context->priv_data, "x264-params", params.c_str(), 0);
  if (const int error = avcodec_open2(c.context, x264, nullptr); error < 0) {
    throw std::runtime_error("cannot open libx264: " + ffmpeg_error(error));
  }
  c.frame->format = AV_PIX_FMT_YUV420P;
  c.frame->width = config_.width;
  c.frame->height = config_.height;
  if (const int error = av_frame_get_buffer(c.frame, 0); error < 0) {
    throw std::runtime_error("H.264 encoder: no frame buffer: " + ffmpeg_error(error));
  }
  c.scaler = sws_getContext(config_.width, config_.height, AV_PIX_FMT_BGR24, config_.width, config_.height,
                            AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (c.scaler == nullptr) throw std::runtime_error("H.264 encoder: no BGR to YUV 4:2:0 conversion");
}

H264Encoder::~H264Encoder() = default;

int H264Encoder::keyframe_interval() const {
  return std::max(1, static_cast<int>(std::lround(config_.frame_rate * config_.keyframe_period)));
}

std::vector<std::uint8_t> H264Encoder::encode(const cv::Mat& bgr, bool keyframe) {
  Codec& c = *codec_;
  cv::Mat input = bgr;
  if (bgr.cols != config_.width || bgr.rows != config_.height || bgr.type() != CV_8UC3 || !bgr.isContinuous()) {
    cv::Mat resized;
    cv::resize(bgr, resized, cv::Size(config_.width, config_.height));
    input = resized.type() == CV_8UC3 ? resized : cv::Mat();
    if (input.empty()) throw std::runtime_error("H.264 encoder: a frame that is not 8-bit BGR");
  }
  if (const int error = av_frame_make_writable(c.frame); error < 0) {
    throw std::runtime_error("H.264 encoder: frame not writable: " + ffmpeg_error(error));
  }
  const std::uint8_t* source[] = {input.data};
  const int strides[] = {static_cast<int>(input.step)};
  sws_scale(c.scaler, source, strides, 0, config_.height, c.frame->data, c.frame->linesize);
  c.frame->pts = frames_++;
  c.frame->pict_type = keyframe ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  if (const int error = avcodec_send_frame(c.context, c.frame); error < 0) {
    throw std::runtime_error("H.264 encoder refused a frame: " + ffmpeg_error(error));
  }
  std::vector<std::uint8_t> access_unit;
  while (avcodec_receive_packet(c.context, c.packet) == 0) {
    access_unit.insert(access_unit.end(), c.packet->data, c.packet->data + c.packet->size);
    av_packet_unref(c.packet);
  }
  return access_unit;
}

}  // namespace cinemesh::hil
