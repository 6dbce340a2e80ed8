#include "cinemesh/hil/forecast_judge.hpp"

#include "cinemesh/common/image_box.hpp"
#include "cinemesh/onboard/person_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace cinemesh::hil {
namespace {

Vec3 ground(const Vec3& p) { return Vec3(p.x(), p.y(), 0.0); }

}  // namespace

bool ForecastJudge::add(double t, const Vec3& estimate, int seen_by, const Vec3& ahead, const Vec3& truth,
                        const std::vector<Vec3>& bystanders) {
  ++judged_;
  const double from_her = (ground(estimate) - ground(truth)).norm();
  const bool someone_else = from_her > kFollowedSomeoneElse && std::any_of(bystanders.begin(), bystanders.end(), [&](const Vec3& other) {
                              return (ground(estimate) - ground(other)).norm() < from_her;
                            });
  if (someone_else) ++identity_switches_;
  if (seen_by >= 2) {
    position_sq_ += (ground(estimate) - ground(truth)).squaredNorm();
    ++position_n_;
  }
  while (!pending_.empty() && pending_.front().first <= t + 1e-6) {
    const double miss = (pending_.front().second - ground(truth)).norm();
    forecast_sum_ += miss;
    forecast_sq_ += miss * miss;
    ++forecast_n_;
    pending_.pop_front();
  }
  pending_.emplace_back(t + kJudgedForecastAhead, ground(ahead));
  return someone_else;
}

std::optional<std::size_t> person_clicked(const CameraModel& model, const CameraPose& pose, const std::vector<PersonInScene>& people,
                                          const cv::Point2d& click) {
  std::vector<std::size_t> seen;  // whom the camera sees, by index into people
  std::vector<ImageBox> boxes;
  for (std::size_t i = 0; i < people.size(); ++i) {
    if (const std::optional<cv::Rect2d> box = expected_person_box(model, pose, people[i].middle, people[i].height)) {
      seen.push_back(i);
      boxes.push_back({box->x, box->y, box->width, box->height});
    }
  }
  const std::optional<std::size_t> clicked = box_under_click(boxes, click.x, click.y);
  if (!clicked) return std::nullopt;
  return seen[*clicked];
}

PerceptionFigures ForecastJudge::figures() const {
  PerceptionFigures f;
  f.actor_position_rms_m = position_n_ == 0 ? 0.0 : std::sqrt(position_sq_ / static_cast<double>(position_n_));
  if (forecast_n_ > 0) {
    f.forecast_2s_error_m = forecast_sum_ / static_cast<double>(forecast_n_);
    f.forecast_2s_rms_m = std::sqrt(forecast_sq_ / static_cast<double>(forecast_n_));
  }
  f.judged = judged_;
  f.identity_switches = identity_switches_;
  return f;
}

void SightingJudge::add(int camera, bool seen, const ActorRay& ray, const Vec3& her_middle, bool visible) {
  if (camera < 0) return;
  if (counts_.size() <= static_cast<std::size_t>(camera)) counts_.resize(static_cast<std::size_t>(camera) + 1);
  DetectionScore& c = counts_[static_cast<std::size_t>(camera)];
  if (!seen) {
    c.false_negatives += visible ? 1 : 0;
    return;
  }
  const double length = ray.direction.norm();
  const Vec3 to_her = her_middle - ray.origin;
  // Her middle's distance from the ray (from the line, ahead of the camera only).
  const double along = length > 0.0 ? to_her.dot(ray.direction) / length : 0.0;
  const double off = along > 0.0 ? (to_her - along * ray.direction / length).norm() : to_her.norm();
  if (length > 0.0 && off <= kSightingOnHer) {
    ++c.true_positives;
  } else {
    ++c.false_positives;
  }
}

}  // namespace cinemesh::hil
