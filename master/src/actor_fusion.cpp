#include "cinemesh/master/actor_fusion.hpp"

#include <cmath>
#include <stdexcept>

namespace cinemesh {
namespace {

/// Rays closer to parallel than this leave the range to noise.
const double kMinRaySpread = 1.0 - std::cos(deg_to_rad(2.0));
/// Below this speed the heading from motion is noise: the last one is kept [m/s].
constexpr double kHeadingSpeed = 0.3;

}  // namespace

std::optional<Vec3> triangulate(const std::vector<ActorRay>& rays) {
  if (rays.size() < 2) return std::nullopt;
  // Sum over rays of the projector onto the plane normal to each: its solution is the
  // point with the least squared distance to every line.
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  for (const ActorRay& ray : rays) {
    const double length = ray.direction.norm();
    if (!(length > 0.0) || !ray.origin.allFinite() || !ray.direction.allFinite()) return std::nullopt;
    const Vec3 d = ray.direction / length;
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += projector;
    b += projector * ray.origin;
  }
  // Two rays an angle t apart give a smallest eigenvalue of 1 - cos t.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(a);
  if (eigen.eigenvalues().minCoeff() < kMinRaySpread) return std::nullopt;
  return Vec3(a.ldlt().solve(b));
}

std::optional<Vec3> range_from_size(const ActorRay& ray, double actor_height) {
  const double length = ray.direction.norm();
  if (!(ray.angular_height > 0.0) || !(length > 0.0) || !(actor_height > 0.0)) return std::nullopt;
  const double range = actor_height / (2.0 * std::tan(0.5 * ray.angular_height));
  return Vec3(ray.origin + ray.direction / length * range);
}

ActorTracker::ActorTracker(double acceleration_sigma) : acceleration_sigma_(acceleration_sigma) {
  if (!(acceleration_sigma > 0.0)) throw std::invalid_argument("ActorTracker: acceleration_sigma must be positive");
}

void ActorTracker::predict_to(double stamp, State& x, Covariance& p) const {
  const double dt = stamp - stamp_;
  if (!(dt > 0.0)) return;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  // White-noise acceleration, per axis: [dt^4/4, dt^3/2; dt^3/2, dt^2] * q.
  const double q = acceleration_sigma_ * acceleration_sigma_;
  Covariance noise = Covariance::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    noise(axis, axis) = q * std::pow(dt, 4) / 4.0;
    noise(axis, axis + 2) = noise(axis + 2, axis) = q * std::pow(dt, 3) / 2.0;
    noise(axis + 2, axis + 2) = q * dt * dt;
  }
  x = f * x;
  p = f * p * f.transpose() + noise;
}

bool ActorTracker::update(const Vec3& position, double sigma, double stamp) {
  if (!position.allFinite() || !(sigma > 0.0) || !std::isfinite(stamp)) {
    throw std::invalid_argument("ActorTracker::update: a finite position, stamp and a positive sigma expected");
  }
  if (!started_) {
    x_ << position.x(), position.y(), 0.0, 0.0;
    p_ = Covariance::Zero();
    p_(0, 0) = p_(1, 1) = sigma * sigma;
    p_(2, 2) = p_(3, 3) = 4.0;  // walking or running: up to about 2 m/s either way
    stamp_ = stamp;
    started_ = true;
    return true;
  }
  if (stamp < stamp_) return false;
  predict_to(stamp, x_, p_);
  stamp_ = stamp;
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  const Eigen::Vector2d innovation = position.head<2>() - h * x_;
  const Eigen::Matrix2d s = h * p_ * h.transpose() + sigma * sigma * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> gain = p_ * h.transpose() * s.inverse();
  x_ += gain * innovation;
  p_ = (Covariance::Identity() - gain * h) * p_;
  if (x_.tail<2>().norm() > kHeadingSpeed) heading_ = std::atan2(x_(3), x_(2));
  return true;
}

ActorEstimate ActorTracker::estimate(double stamp) const {
  State x = x_;
  Covariance p = p_;
  predict_to(stamp, x, p);
  ActorEstimate e;
  e.stamp = std::max(stamp, stamp_);
  e.position = Vec3(x(0), x(1), 0.0);
  e.velocity = Vec3(x(2), x(3), 0.0);
  e.heading = heading_;
  e.position_sigma = std::sqrt(0.5 * (p(0, 0) + p(1, 1)));
  return e;
}

std::vector<Vec3> ActorTracker::forecast(double stamp, double step, int count) const {
  if (!(step > 0.0) || count < 0) throw std::invalid_argument("ActorTracker::forecast: step > 0 and count >= 0 expected");
  const ActorEstimate now = estimate(stamp);
  std::vector<Vec3> points;
  points.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) points.emplace_back(now.position + now.velocity * (step * k));
  return points;
}

namespace {

/// A triangulated fix's standard deviation [m]; a fix from size grows with the range.
constexpr double kTriangulatedSigma = 0.1;
constexpr double kSizeSigmaPerMetre = 0.05;

}  // namespace

ActorFusion::ActorFusion(double actor_height) : actor_height_(actor_height) {}

void ActorFusion::add(double stamp, const std::vector<ActorRay>& rays) {
  seen_by_ = static_cast<int>(rays.size());
  if (const std::optional<Vec3> fix = triangulate(rays)) {
    tracker_.update(*fix, kTriangulatedSigma, stamp);
    ++counts_.triangulated;
  } else if (rays.size() == 1) {
    if (const std::optional<Vec3> sized = range_from_size(rays.front(), actor_height_)) {
      tracker_.update(*sized, kSizeSigmaPerMetre * (*sized - rays.front().origin).norm() + kTriangulatedSigma, stamp);
      ++counts_.from_size;
    }
  } else if (rays.empty()) {
    ++counts_.unseen;
  }
}

std::vector<ActorState> ActorFusion::forecast(double stamp, double step, int count, const Vec3& fallback) const {
  std::vector<ActorState> states;
  if (!tracker_.started()) {
    states.assign(static_cast<std::size_t>(std::max(count, 0)), ActorState{fallback, Vec3::Zero(), 0.0});
    return states;
  }
  const ActorEstimate now = tracker_.estimate(stamp);
  for (const Vec3& p : tracker_.forecast(stamp, step, count)) {
    states.push_back(ActorState{p + Vec3(0.0, 0.0, actor_height_ / 2.0), now.velocity, now.heading});
  }
  return states;
}

}  // namespace cinemesh
