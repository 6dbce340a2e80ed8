#include "cinemesh/hil/film.hpp"

#include "percent.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

namespace cinemesh::hil {
namespace {

constexpr int kSheetColumns = 4;

/// @p frame at half size (the tiles of cameras.mp4 and shots.png).
cv::Mat half(const cv::Mat& frame) {
  cv::Mat small;
  cv::resize(frame, small, cv::Size(frame.cols / 2, frame.rows / 2), 0, 0, cv::INTER_AREA);
  return small;
}

void caption(cv::Mat& image, const std::string& text, double scale) {
  const cv::Point at(8, static_cast<int>(24 * scale) + 4);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.6 * scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.6 * scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

cv::VideoWriter open_video(const std::filesystem::path& file, double rate, cv::Size size) {
  cv::VideoWriter video(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), rate, size);
  if (!video.isOpened()) throw std::runtime_error("cannot write video " + file.string());
  return video;
}

/// FilmFigures::shot_types_per_minute of @p shots.
double types_per_minute(const std::vector<Cut>& shots) {
  if (shots.empty()) return 0.0;
  constexpr double kMinute = 60.0;
  const auto types_in = [&](double from, double to) {
    std::set<int> types;
    for (const Cut& c : shots) {
      if (c.type && c.end_s > from + 1e-9 && c.start_s < to - 1e-9) types.insert(c.type->code());
    }
    return static_cast<double>(types.size());
  };
  const double end = shots.back().end_s;
  double sum = 0.0;
  int minutes = 0;
  for (const Cut& c : shots) {
    if (c.start_s + kMinute > end + 1e-9) break;
    sum += types_in(c.start_s, c.start_s + kMinute);
    ++minutes;
  }
  return minutes > 0 ? sum / minutes : types_in(shots.front().start_s, end);
}

}  // namespace

Film::Film(std::filesystem::path dir, int cameras, double frame_rate, cv::Size frame_size, DirectorConfig rules)
    : dir_(std::move(dir)), cameras_(cameras), frame_rate_(frame_rate), frame_size_(frame_size), rules_(rules) {
  if (cameras < 1) throw std::invalid_argument("Film: no camera");
}

void Film::cut(const CutEvent& cut) {
  if (cut.camera && (*cut.camera < 0 || *cut.camera >= cameras_)) {
    throw std::invalid_argument(fmt::format("Film::cut: camera {} of {}", *cut.camera, cameras_));
  }
  if (live_) cuts_.push_back({shot_start_, cut.t, *live_, cut.ended_score, cut.ended_by, cut.ended_pinned, live_type_});
  live_ = cut.camera;
  shot_start_ = cut.t;
  live_score_ = cut.score;
  live_type_ = cut.type;
  thumbnail_due_ = live_.has_value();
}

void Film::add(double t, const std::vector<cv::Mat>& frames, const std::vector<FrameTruth>& truth) {
  if (static_cast<int>(frames.size()) != cameras_ || truth.size() != frames.size()) {
    throw std::invalid_argument("Film::add: one frame and truth per camera expected");
  }
  if (!live_) return;
  const auto k = static_cast<std::size_t>(*live_);
  ++live_frames_;
  if (truth[k].actor_visible) ++live_actor_;
  if (truth[k].other_drone_visible) ++live_other_drone_;
  if (dir_.empty() || frames[k].empty()) return;
  if (thumbnail_due_) thumbnails_.push_back(half(frames[k]));
  thumbnail_due_ = false;
  // The live cut, with the camera and the time on it.
  if (!live_video_.isOpened()) live_video_ = open_video(dir_ / "live_cut.mp4", frame_rate_, frame_size_);
  cv::Mat shown = frames[k].clone();
  caption(shown, fmt::format("camera {}  {:.1f} s", *live_, t), 1.0);
  live_video_.write(shown);
  // Every camera tiled, the live one framed.
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(cameras_))));
  const int rows = (cameras_ + columns - 1) / columns;
  const cv::Size tile(frame_size_.width / 2, frame_size_.height / 2);
  cv::Mat grid(tile.height * rows, tile.width * columns, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < cameras_; ++i) {
    if (frames[static_cast<std::size_t>(i)].empty()) continue;
    cv::Mat small = half(frames[static_cast<std::size_t>(i)]);
    caption(small, fmt::format("camera {}", i), 0.7);
    if (i == *live_) cv::rectangle(small, cv::Rect(0, 0, small.cols, small.rows), cv::Scalar(0, 0, 255), 4);
    small.copyTo(grid(cv::Rect((i % columns) * tile.width, (i / columns) * tile.height, tile.width, tile.height)));
  }
  if (!tiled_video_.isOpened()) tiled_video_ = open_video(dir_ / "cameras.mp4", frame_rate_, grid.size());
  tiled_video_.write(grid);
}

void Film::write_sheet() const {
  if (thumbnails_.empty()) return;
  const cv::Size tile = thumbnails_.front().size();
  const int rows = (static_cast<int>(thumbnails_.size()) + kSheetColumns - 1) / kSheetColumns;
  cv::Mat sheet(tile.height * rows, tile.width * kSheetColumns, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t s = 0; s < thumbnails_.size() && s < cuts_.size(); ++s) {
    cv::Mat shot = thumbnails_[s].clone();
    caption(shot, fmt::format("{}: camera {}, {:.1f}-{:.1f} s", s + 1, cuts_[s].camera, cuts_[s].start_s, cuts_[s].end_s), 0.7);
    const int i = static_cast<int>(s);
    shot.copyTo(sheet(cv::Rect((i % kSheetColumns) * tile.width, (i / kSheetColumns) * tile.height, tile.width, tile.height)));
  }
  cv::imwrite((dir_ / "shots.png").string(), sheet);
}

FilmFigures Film::finish(double t) {
  if (live_) cut({t, std::nullopt, 0.0, std::nullopt, CutReason::End, live_score_, false});
  if (!dir_.empty()) {
    std::ofstream csv(dir_ / "cuts.csv");
    csv << "start_s,end_s,camera,score,ended_by,shot_type\n";
    for (const Cut& c : cuts_) {
      csv << fmt::format("{:.2f},{:.2f},{},{:.3f},{},{}\n", c.start_s, c.end_s, c.camera, c.score, to_string(c.ended_by),
                         c.type ? to_string(*c.type) : "unknown");
    }
    write_sheet();
  }
  live_video_.release();
  tiled_video_.release();
  FilmFigures figures{cuts_, percent(live_actor_, live_frames_), percent(live_other_drone_, live_frames_), 0, 0};
  for (std::size_t s = 0; s < cuts_.size(); ++s) {
    const Cut& c = cuts_[s];
    if (c.forced()) ++figures.forced_cuts;
    if (c.forced() || c.pinned || s + 1 == cuts_.size()) continue;
    const double length = c.end_s - c.start_s;
    if (length < rules_.min_shot_s - 1e-6 || length > rules_.max_shot_s + 1e-6) ++figures.shots_off_length;
  }
  if (cuts_.size() >= 3) {
    double sum = 0.0, squares = 0.0;
    const auto judged = static_cast<double>(cuts_.size() - 1);
    for (std::size_t s = 0; s + 1 < cuts_.size(); ++s) {
      const double length = cuts_[s].end_s - cuts_[s].start_s;
      sum += length;
      squares += length * length;
    }
    const double mean = sum / judged;
    figures.shot_length_cv = mean > 0.0 ? std::sqrt(std::max(0.0, squares / judged - mean * mean)) / mean : 0.0;
  }
  figures.shot_types_per_minute = types_per_minute(cuts_);
  return figures;
}

}  // namespace cinemesh::hil
