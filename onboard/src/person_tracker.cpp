#include "cinemesh/onboard/person_tracker.hpp"

#include "cinemesh/common/image_box.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace cinemesh {
namespace {

constexpr double kMatchIou = 0.2;        // a detection this far over a track's predicted box may be her
constexpr double kAppearanceWeight = 1.0;  // of appearance against overlap when telling people apart
constexpr double kSameBody = 0.5;        // a detection looking less like a track than this is someone else
constexpr double kDuplicateIou = 0.6;    // two tracks this much on top of each other are one person
constexpr double kSameLook = 0.7;        // appearance similarity for a new track to be the lost actor
constexpr int kReidentifyFrames = 100;   // frames after her loss a track like her, where she would be, is she
constexpr int kForecastPatience = 10;    // frames the forecast must point elsewhere before she is re-chosen
constexpr double kColourHold = 0.35;     // mean weight of her colours in the window for her to be there
constexpr double kCoastWidening = 0.1;   // per frame missed: of the local search's reach, its tallest height and the match's reach
constexpr int kEstablishedHits = 10;     // hits after which a track is a person of her own, not a duplicate of another
constexpr double kPassingSpeed = 0.05;   // of her height per frame: two people moving this differently are passing each other
constexpr double kMissedKeepScore = 0.1;  // a track missed last frame goes on with a weaker detection (half hidden), if it looks like her
constexpr double kStalledColourStep = 0.5;  // of her speed: a colour-followed step shorter than this is a stall, not her motion

/// How much further than a frame's motion, and at how much more of a scale change, @p p may
/// be found: each frame she is missed (hidden, or her box shrunk by an occluder) adds to it.
double uncertainty(const TrackedPerson& p) { return 1.0 + kCoastWidening * p.misses; }

cv::Point2d centre(const cv::Rect2d& box) { return {box.x + box.width / 2.0, box.y + box.height / 2.0}; }

/// Two people seen long enough whose boxes overlap while they move differently: they walk
/// past each other, and who is who is told by how each moved.
bool passing(const TrackedPerson& a, const TrackedPerson& b) {
  return a.hits >= kEstablishedHits && b.hits >= kEstablishedHits && iou(a.box, b.box) > 0.0 &&
         cv::norm(a.velocity - b.velocity) > kPassingSpeed * std::min(a.box.height, b.box.height);
}

cv::Rect2d moved(const cv::Rect2d& box, const cv::Point2d& by) { return {box.x + by.x, box.y + by.y, box.width, box.height}; }

cv::Rect grown(const cv::Rect2d& box, double margin) {
  return cv::Rect(cv::Point(static_cast<int>(std::floor(box.x - margin)), static_cast<int>(std::floor(box.y - margin))),
                  cv::Point(static_cast<int>(std::ceil(box.br().x + margin)), static_cast<int>(std::ceil(box.br().y + margin))));
}

// The appearance histogram: hue and saturation, 12 x 8 bins.
constexpr int kHistogramChannels[] = {0, 1};
constexpr int kHistogramBins[] = {12, 8};
constexpr float kHueRange[] = {0.0F, 180.0F};
constexpr float kSaturationRange[] = {0.0F, 256.0F};

/// OpenCV's histogram calls take the ranges as a non-const array of pointers.
std::array<const float*, 2> histogram_ranges() { return {kHueRange, kSaturationRange}; }

/// The L1-normalized hue-saturation histogram of @p hsv where @p mask is set (all of it when empty).
cv::Mat hue_saturation_histogram(const cv::Mat& hsv, const cv::Mat& mask = {}) {
  cv::Mat histogram;
  auto ranges = histogram_ranges();
  cv::calcHist(&hsv, 1, kHistogramChannels, mask, histogram, 2, kHistogramBins, ranges.data());
  cv::normalize(histogram, histogram, 1.0, 0.0, cv::NORM_L1);
  return histogram;
}

/// @p window moved, at most @p steps times, to the centroid of @p weights under it (mean
/// shift), until it moves under a pixel.
cv::Rect mean_shift(const cv::Mat& weights, cv::Rect window, int steps) {
  const cv::Rect image(0, 0, weights.cols, weights.rows);
  for (int step = 0; step < steps; ++step) {
    const cv::Moments m = cv::moments(weights(window & image));
    if (m.m00 <= 0.0) break;
    const cv::Point shift(static_cast<int>(std::lround(m.m10 / m.m00 - window.width / 2.0)),
                          static_cast<int>(std::lround(m.m01 / m.m00 - window.height / 2.0)));
    const cv::Point to(std::clamp(window.x + shift.x, 0, weights.cols - window.width), std::clamp(window.y + shift.y, 0, weights.rows - window.height));
    if (to == window.tl()) break;
    window.x = to.x;
    window.y = to.y;
  }
  return window;
}

/// The body without the head and the background beside it: the middle of the box's lower 80 %.
cv::Rect body_of(const cv::Rect2d& box) {
  return grown(cv::Rect2d(box.x + 0.25 * box.width, box.y + 0.2 * box.height, 0.5 * box.width, 0.75 * box.height), 0.0);
}

}  // namespace

PersonTracker::PersonTracker(const DetectorSpec& spec, PersonTrackerConfig config)
    : config_(config), detector_(make_person_detector(spec)), full_detector_(make_person_detector(spec)) {
  if (config_.reacquire_every < 0 || config_.lost_reacquire_every < 1 || config_.reacquire_delay < 1 || config_.confirm_hits < 1 || config_.max_misses < 1 ||
      config_.coast_frames < 0 || config_.follow_frames < 0 || !(config_.search_margin >= 0.0) || !(config_.scale_range >= 1.0) ||
      !(config_.full_frame.min > 0.0 && config_.full_frame.max >= config_.full_frame.min)) {
    throw std::invalid_argument("PersonTracker: a tracker configuration out of range");
  }
}

PersonTracker::~PersonTracker() {
  if (full_search_ && full_search_->result.valid()) full_search_->result.wait();
}

std::vector<PersonBox> PersonTracker::search_around(const cv::Mat& bgr, const cv::Rect2d& box, double margin, double widen, double min_score) {
  // Widened upwards only: an occluder shrinks her box, and a shorter find then is a part of her.
  const HeightRange heights{box.height / config_.scale_range, box.height * config_.scale_range * widen, 1.1};
  std::vector<PersonBox> kept = detector_->detect(bgr, grown(box, margin), heights);
  std::erase_if(kept, [&](const PersonBox& b) { return b.score < min_score; });
  ++statistics_.local_searches;
  return kept;
}

cv::Mat PersonTracker::appearance_of(const cv::Mat& bgr, const cv::Rect2d& box) const {
  const cv::Rect body = body_of(box) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (body.width < 2 || body.height < 2) return {};
  cv::Mat hsv;
  cv::cvtColor(bgr(body), hsv, cv::COLOR_BGR2HSV);
  return hue_saturation_histogram(hsv);
}

std::optional<cv::Rect2d> PersonTracker::follow_by_colour(const cv::Mat& bgr, const Track& track, const cv::Rect2d& predicted) const {
  if (track.appearance.empty()) return std::nullopt;
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect region = grown(predicted, config_.search_margin * predicted.height) & image;
  const cv::Rect window = cv::Rect(grown(predicted, 0.0)) & region;
  if (window.width < 4 || window.height < 4) return std::nullopt;
  cv::Mat hsv;
  cv::cvtColor(bgr(region), hsv, cv::COLOR_BGR2HSV);
  // Her colours weighed against what is around her: a colour as common on the ground
  // (a pitch's green) as on her body leads nowhere.
  cv::Mat surround(region.size(), CV_8U, cv::Scalar(255));
  surround(window - region.tl()).setTo(0);
  const cv::Mat around = hue_saturation_histogram(hsv, surround);
  cv::Mat weight;
  cv::max(track.appearance, around, weight);
  cv::divide(track.appearance, weight, weight, 255.0);  // 255 where she has the colour at least as much as the ground
  cv::patchNaNs(weight, 0.0);
  cv::Mat back_projection;
  auto ranges = histogram_ranges();
  cv::calcBackProject(&hsv, 1, kHistogramChannels, weight, back_projection, ranges.data());
  const cv::Rect moved_to = mean_shift(back_projection, window - region.tl(), 10);
  const double held = cv::mean(back_projection(body_of(moved_to) & cv::Rect(0, 0, region.width, region.height)))[0] / 255.0;
  if (!(held >= kColourHold)) return std::nullopt;
  const cv::Rect2d found(moved_to.x + region.x + (predicted.x - window.x), moved_to.y + region.y + (predicted.y - window.y),
                         predicted.width, predicted.height);
  if (similarity(track.appearance, appearance_of(bgr, found)) < kSameBody) return std::nullopt;
  return found;
}

double PersonTracker::similarity(const cv::Mat& a, const cv::Mat& b) const {
  if (a.empty() || b.empty()) return 0.5;  // unknown: neither for nor against
  return 1.0 - cv::compareHist(a, b, cv::HISTCMP_BHATTACHARYYA);
}

PersonTracker::Track& PersonTracker::start_track(const cv::Mat& bgr, const PersonBox& found) {
  Track track;
  track.person.id = next_id_++;
  track.person.box = found.box;
  track.person.score = found.score;
  track.person.hits = 1;
  track.appearance = appearance_of(bgr, found.box);
  tracks_.push_back(std::move(track));
  return tracks_.back();
}

PersonTracker::Track* PersonTracker::find(int id) {
  const auto it = std::find_if(tracks_.begin(), tracks_.end(), [id](const Track& t) { return t.person.id == id; });
  return it == tracks_.end() ? nullptr : &*it;
}

const PersonTracker::Track* PersonTracker::find(int id) const { return const_cast<PersonTracker*>(this)->find(id); }

bool PersonTracker::reported(const Track& track) const {
  return track.person.hits >= config_.confirm_hits && track.person.misses <= config_.coast_frames;
}

void PersonTracker::search_locally(const cv::Mat& bgr, const std::optional<cv::Rect2d>& expected) {
  // Each track where it should be, at its own scale; the forecast's box too.
  std::vector<cv::Rect2d> predicted;
  predicted.reserve(tracks_.size());
  std::vector<PersonBox> found;
  const auto search = [&](const cv::Rect2d& box, double widen, double min_score) {
    const std::vector<PersonBox> near = search_around(bgr, box, config_.search_margin * box.height * widen, widen, min_score);
    found.insert(found.end(), near.begin(), near.end());
  };
  for (const Track& track : tracks_) {
    predicted.push_back(moved(track.person.box, track.person.velocity));
    const double min_score = track.person.misses > 0 ? std::min(config_.keep_score, kMissedKeepScore) : config_.keep_score;
    search(predicted.back(), uncertainty(track.person), min_score);
  }
  const bool expected_searched =
      expected && std::any_of(predicted.begin(), predicted.end(), [&](const cv::Rect2d& p) { return iou(p, *expected) > 0.3; });
  if (expected && !expected_searched) search(*expected, 1.0, config_.keep_score);
  found = suppress_overlaps(std::move(found), 0.3);

  // Greedy assignment, best pair first: overlap with where she should be, and her look.
  std::vector<cv::Mat> looks;
  looks.reserve(found.size());
  for (const PersonBox& b : found) looks.push_back(appearance_of(bgr, b.box));
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    for (std::size_t d = 0; d < found.size(); ++d) {
      const double overlap = iou(predicted[t], found[d].box);
      const double look = similarity(tracks_[t].appearance, looks[d]);
      // Unseen for a while, she may have gone further than her prediction: near enough for the frames missed.
      const bool near = overlap >= kMatchIou || cv::norm(centre(found[d].box) - centre(predicted[t])) <=
                                                   (uncertainty(tracks_[t].person) - 1.0) * predicted[t].height;
      // Walking past someone: the one standing there overlaps where she should be, but does not look like her.
      if (!near || look < kSameBody) continue;
      pairs.emplace_back(overlap + kAppearanceWeight * look, t, d);
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<bool> track_taken(tracks_.size(), false), found_taken(found.size(), false);
  for (const auto& [value, t, d] : pairs) {
    if (track_taken[t] || found_taken[d]) continue;
    track_taken[t] = found_taken[d] = true;
    TrackedPerson& p = tracks_[t].person;
    const cv::Rect2d& seen = found[d].box;
    // Smoothed a little: a detector's box jitters by a stride of its window. Not after
    // misses: the prediction has drifted from her since.
    const double trust = p.misses == 0 ? 0.7 : 1.0;
    const cv::Rect2d box(trust * seen.x + (1.0 - trust) * predicted[t].x, trust * seen.y + (1.0 - trust) * predicted[t].y,
                         trust * seen.width + (1.0 - trust) * predicted[t].width,
                         trust * seen.height + (1.0 - trust) * predicted[t].height);
    const cv::Point2d step = centre(box) - centre(p.box);
    p.velocity = p.misses == 0 ? 0.7 * p.velocity + 0.3 * step : step * (1.0 / (p.misses + 1));
    p.box = box;
    p.score = 0.7 * p.score + 0.3 * found[d].score;
    ++p.hits;
    p.misses = 0;
    p.followed = 0;
    if (!looks[d].empty()) {
      if (tracks_[t].appearance.empty()) {
        tracks_[t].appearance = looks[d];
      } else {
        tracks_[t].appearance = 0.9 * tracks_[t].appearance + 0.1 * looks[d];
      }
    }
  }
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (track_taken[t]) continue;
    TrackedPerson& p = tracks_[t].person;
    // Not where she crosses someone: colours cannot tell two people apart as they pass.
    const bool crossing = std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& other) {
      return other.person.id != p.id && reported(other) && iou(other.person.box, predicted[t]) > 0.0;
    });
    const bool followable = reported(tracks_[t]) && p.misses == 0 && p.followed < config_.follow_frames && !crossing;
    const std::optional<cv::Rect2d> by_colour = followable ? follow_by_colour(bgr, tracks_[t], predicted[t]) : std::nullopt;
    if (by_colour) {
      // Her colours moved under half her speed: an occluder stalls the window on what is
      // left of her, she has not stopped. Her velocity goes on, so the search ahead meets
      // her where she comes out.
      const cv::Point2d colour_step = centre(*by_colour) - centre(p.box);
      if (cv::norm(colour_step) >= kStalledColourStep * cv::norm(p.velocity)) p.velocity = 0.7 * p.velocity + 0.3 * colour_step;
      p.box = *by_colour;
      ++p.followed;
      ++statistics_.colour_follows;
    } else {
      p.box = predicted[t];
      ++p.misses;
    }
  }
  // Someone found near a track but not her: a person of her own.
  for (std::size_t d = 0; d < found.size(); ++d) {
    if (found_taken[d]) continue;
    const bool known = std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return iou(t.person.box, found[d].box) > 0.3; });
    if (!known && found[d].score >= config_.start_score) start_track(bgr, found[d]);
  }
}

void PersonTracker::merge_full_search(const cv::Mat& bgr) {
  if (!full_search_ || frame_ < full_search_->merge_at) return;
  // Waited for only when it is late: the frame it is due at holds up, no other.
  auto [boxes, ms] = full_search_->result.get();
  statistics_.full_search_ms.push_back(ms);
  ++statistics_.full_searches;
  for (const PersonBox& b : boxes) {
    if (b.score < config_.start_score) continue;
    // Known if it was on a track then (where that track was when the search started).
    const bool known = std::any_of(full_search_->boxes_then.begin(), full_search_->boxes_then.end(),
                                   [&](const auto& then) { return iou(then.second, b.box) > 0.3; }) ||
                       std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return iou(t.person.box, b.box) > 0.3; });
    if (known) continue;
    // Found in a frame reacquire_delay old: a runner has gone on since. Look for her
    // again in this frame, as far as she could have gone, before starting her track.
    const double reach = config_.search_margin * b.box.height * (1.0 + config_.reacquire_delay / 2.0);
    const cv::Mat look = appearance_of(full_search_->image, b.box);
    std::optional<PersonBox> now;
    for (const PersonBox& candidate : search_around(bgr, b.box, reach, 1.0, config_.keep_score)) {
      if (similarity(look, appearance_of(bgr, candidate.box)) < kSameBody) continue;
      if (!now || cv::norm(centre(candidate.box) - centre(b.box)) < cv::norm(centre(now->box) - centre(b.box))) now = candidate;
    }
    if (now && !std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return iou(t.person.box, now->box) > 0.3; })) {
      Track& track = start_track(bgr, PersonBox{now->box, b.score});
      track.person.velocity = (centre(now->box) - centre(b.box)) * (1.0 / config_.reacquire_delay);
      track.person.hits = 2;  // seen twice: in the frame searched and again in this one
    }
  }
  full_search_.reset();
}

void PersonTracker::start_full_search(const cv::Mat& bgr, const std::optional<cv::Rect2d>& expected) {
  if (full_search_ || !config_.reacquire) return;
  const int every = target_ ? config_.reacquire_every : config_.lost_reacquire_every;
  const bool due = every > 0 && frame_ >= last_full_start_ + static_cast<std::uint64_t>(every);
  if (any_full_search_ && !due) return;
  HeightRange heights = config_.full_frame;
  if (expected) {
    heights.min = std::max(heights.min, expected->height / 1.5);
    heights.max = std::max(heights.min, std::min(heights.max, expected->height * 1.5));
  }
  FullSearch search;
  search.merge_at = frame_ + static_cast<std::uint64_t>(config_.reacquire_delay);
  for (const Track& t : tracks_) search.boxes_then.emplace(t.person.id, t.person.box);
  search.image = bgr.clone();
  search.result = std::async(std::launch::async, [detector = full_detector_, image = search.image, heights]() {
    const auto start = std::chrono::steady_clock::now();
    std::vector<PersonBox> boxes = detector->detect(image, heights);
    return std::make_pair(std::move(boxes), std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  });
  full_search_ = std::move(search);
  last_full_start_ = frame_;
  any_full_search_ = true;
}

void PersonTracker::choose_target(const cv::Size& image, const std::optional<cv::Rect2d>& expected) {
  // Her track gone: remember how she looked and where she went.
  if (target_ && !find(*target_)) target_.reset();
  if (target_) {
    const Track& her = *find(*target_);
    if (her.person.misses == 0) {
      lost_target_ = her;
      target_seen_frame_ = frame_;
    }
  }
  const auto agreeing = [&](const cv::Rect2d& box) -> const Track* {
    const Track* best = nullptr;
    double best_overlap = kMatchIou;
    for (const Track& t : tracks_) {
      if (!reported(t) || t.person.misses > 0) continue;
      const double overlap = iou(t.person.box, box);
      if (overlap > best_overlap) {
        best_overlap = overlap;
        best = &t;
      }
    }
    return best;
  };
  if (expected) {
    const Track* forecast_says = agreeing(*expected);
    if (!target_) {
      if (forecast_says) target_ = forecast_says->person.id;
    } else if (forecast_says && forecast_says->person.id != *target_ && frame_ >= operator_hold_until_) {
      // The forecast fuses every camera: when it keeps pointing at someone else, it is right.
      if (++expected_disagreements_ >= kForecastPatience) {
        target_ = forecast_says->person.id;
        expected_disagreements_ = 0;
      }
    } else {
      expected_disagreements_ = 0;
    }
  }
  if (!target_ && lost_target_) {
    // Someone new who looks like her, near where she would be by now: her again.
    const double since = static_cast<double>(frame_ - target_seen_frame_);
    const TrackedPerson& last = lost_target_->person;
    // Walked out of the image, she comes back in where she left it: her walk stops at its edge.
    const cv::Rect2d frame(0, 0, image.width, image.height);
    cv::Rect2d there = last.box;
    for (int step = 0; step < since && frame.contains(centre(there)); ++step) there = moved(there, last.velocity);
    const cv::Rect2d reach = since > kReidentifyFrames ? cv::Rect2d() : cv::Rect2d(grown(there, 1.0 * last.box.height));
    const Track* best = nullptr;
    double best_look = kSameLook;
    for (const Track& t : tracks_) {
      if (!reported(t) || t.person.misses > 0 || (t.person.box & reach).area() <= 0.0) continue;
      const double look = similarity(t.appearance, lost_target_->appearance);
      if (look > best_look) {
        best_look = look;
        best = &t;
      }
    }
    if (best) target_ = best->person.id;
  }
  if (!target_ && !expected && !lost_target_ && config_.auto_target) {
    const Track* strongest = nullptr;
    for (const Track& t : tracks_) {
      if (reported(t) && t.person.misses == 0 && (!strongest || t.person.score > strongest->person.score)) strongest = &t;
    }
    if (strongest) target_ = strongest->person.id;
  }
}

void PersonTracker::update(const cv::Mat& bgr, const std::optional<cv::Rect2d>& expected) {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("PersonTracker: an 8-bit BGR image expected");
  ++frame_;
  ++statistics_.frames;
  search_locally(bgr, expected);
  merge_full_search(bgr);
  // One person, one track: the younger of two on top of each other goes (not two people passing each other).
  for (std::size_t a = 0; a < tracks_.size(); ++a) {
    for (std::size_t b = a + 1; b < tracks_.size(); ++b) {
      const TrackedPerson& pa = tracks_[a].person;
      const TrackedPerson& pb = tracks_[b].person;
      if (iou(pa.box, pb.box) <= kDuplicateIou || passing(pa, pb)) continue;
      const bool keep_a = tracks_[a].person.id == target_ || (tracks_[b].person.id != target_ && tracks_[a].person.hits >= tracks_[b].person.hits);
      tracks_[keep_a ? b : a].person.misses = config_.max_misses + 1;
    }
  }
  std::erase_if(tracks_, [&](const Track& t) {
    const bool gone = t.person.misses > config_.max_misses;
    const bool off_image = (t.person.box & cv::Rect2d(0, 0, bgr.cols, bgr.rows)).area() < 0.3 * t.person.box.area();
    return gone || off_image;
  });
  choose_target(bgr.size(), expected);
  start_full_search(bgr, expected);
}

std::vector<TrackedPerson> PersonTracker::people() const {
  std::vector<TrackedPerson> out;
  for (const Track& t : tracks_) {
    if (reported(t)) out.push_back(t.person);
  }
  return out;
}

std::optional<TrackedPerson> PersonTracker::target() const {
  if (!target_) return std::nullopt;
  const Track* her = find(*target_);
  if (!her || !reported(*her)) return std::nullopt;
  return her->person;
}

bool PersonTracker::select(const cv::Point2d& pixel, std::optional<int> person) {
  const Track* best = nullptr;
  if (person) {
    const Track* clicked = find(*person);
    if (clicked && reported(*clicked)) best = clicked;
  }
  if (!best) {  // the clicked person is gone (or not known): whoever is under the click now
    std::vector<const Track*> shown;
    std::vector<ImageBox> boxes;
    for (const Track& t : tracks_) {
      if (!reported(t)) continue;
      shown.push_back(&t);
      boxes.push_back({t.person.box.x, t.person.box.y, t.person.box.width, t.person.box.height});
    }
    if (const std::optional<std::size_t> clicked = box_under_click(boxes, pixel.x, pixel.y)) best = shown[*clicked];
  }
  if (!best) return false;
  target_ = best->person.id;
  lost_target_.reset();
  expected_disagreements_ = 0;
  operator_hold_until_ = frame_ + kOperatorHoldFrames;
  return true;
}

void PersonTracker::select(const cv::Mat& bgr, const cv::Rect2d& box) {
  Track* best = nullptr;
  double best_overlap = 0.3;
  for (Track& t : tracks_) {
    const double overlap = iou(t.person.box, box);
    if (overlap > best_overlap) {
      best_overlap = overlap;
      best = &t;
    }
  }
  if (!best) {
    best = &start_track(bgr, PersonBox{box, config_.start_score});
    best->person.hits = config_.confirm_hits;
  }
  target_ = best->person.id;
  lost_target_.reset();
  expected_disagreements_ = 0;
}

PersonTrackerConfig footage_tracking(HeightRange heights) {
  PersonTrackerConfig config;
  config.full_frame = heights;
  config.reacquire_every = 4;
  config.lost_reacquire_every = 4;
  config.reacquire_delay = 4;
  config.auto_target = false;
  return config;
}

std::optional<cv::Rect2d> expected_person_box(const CameraModel& model, const CameraPose& pose, const Vec3& middle, double height) {
  const std::optional<cv::Point2d> top = project(model, pose, middle + Vec3(0, 0, height / 2.0));
  const std::optional<cv::Point2d> bottom = project(model, pose, middle - Vec3(0, 0, height / 2.0));
  if (!top || !bottom) return std::nullopt;
  const double h = std::abs(bottom->y - top->y);
  if (h < 1.0) return std::nullopt;
  const double cx = (top->x + bottom->x) / 2.0;
  const cv::Rect2d box(cx - 0.2 * h, std::min(top->y, bottom->y), 0.4 * h, h);
  if ((box & cv::Rect2d(0, 0, model.width, model.height)).area() <= 0.0) return std::nullopt;
  return box;
}

std::optional<ActorRay> actor_ray(const PersonTracker& tracker, const CameraModel& model, const CameraPose& pose) {
  const std::optional<TrackedPerson> her = tracker.target();
  if (!her || her->misses > 0 || her->score < kMinSightingConfidence) return std::nullopt;
  ActorRay ray = ray_through(model, pose, her->box);
  ray.confidence = her->score;
  return ray;
}

}  // namespace cinemesh
