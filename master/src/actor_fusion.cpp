#include "cinemesh/master/actor_fusion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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

namespace {

/// How much a ray's spread shrinks with its detection's confidence: 1 when sure, a fifth
/// at worst (a detection is no sighting below kMinSightingConfidence, 0.2, anyway).
double sureness(const ActorRay& ray) { return std::clamp(ray.confidence, 0.2, 1.0); }

}  // namespace

Eigen::Matrix3d triangulation_covariance(const std::vector<ActorRay>& rays, const Vec3& point, double angle_sigma,
                                         double floor) {
  // The information of each ray: its projector, weighted by how far across it the point
  // may lie at its range.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (const ActorRay& ray : rays) {
    const Vec3 d = ray.direction.normalized();
    const double across = (floor + angle_sigma * (point - ray.origin).norm()) / sureness(ray);
    information += (Eigen::Matrix3d::Identity() - d * d.transpose()) / (across * across);
  }
  return information.inverse();
}

std::optional<Vec3> range_from_size(const ActorRay& ray, double actor_height) {
  const double length = ray.direction.norm();
  if (!(ray.angular_height > 0.0) || !(length > 0.0) || !(actor_height > 0.0)) return std::nullopt;
  const double range = actor_height / (2.0 * std::tan(0.5 * ray.angular_height));
  return Vec3(ray.origin + ray.direction / length * range);
}

std::optional<Vec3> range_from_ground(const ActorRay& ray, double actor_height) {
  const double length = ray.direction.norm();
  if (!(length > 0.0) || !(actor_height > 0.0) || !ray.origin.allFinite() || !ray.direction.allFinite()) return std::nullopt;
  const Vec3 d = ray.direction / length;
  const double drop = ray.origin.z() - actor_height / 2.0;
  if (-d.z() < std::sin(deg_to_rad(kMinDepressionDeg)) || !(drop > 0.0)) return std::nullopt;
  return Vec3(ray.origin + d * (drop / -d.z()));
}

FixCovariance round_fix(double sigma) { return sigma * sigma * FixCovariance::Identity(); }

namespace {

// The motion models, in the order of the tracker's modes: walking on, manoeuvring, standing.
constexpr int kStanding = 2;
/// White-noise acceleration of the two moving models [m/s^2]: on a steady walk her pace
/// and line wander a little; a turn, a start or a stop takes up to about 3 m/s^2.
constexpr std::array<double, 2> kAccelerationSigma = {0.3, 3.0};
/// How far a standing actor drifts (her sway, the fixes' bias moving) [m per sqrt(s)].
constexpr double kStandingDrift = 0.05;
/// The standing model's velocity spread [m/s].
constexpr double kStandingSpeed = 0.05;
/// How long each model typically lasts [s]: the chance of leaving one in dt is
/// 1 - exp(-dt / mean), shared evenly by the other two.
constexpr std::array<double, 3> kMeanSojourn = {8.0, 1.5, 3.0};
/// The models' weights when a track starts.
constexpr std::array<double, 3> kStartWeights = {0.4, 0.3, 0.3};
/// A fix whose squared Mahalanobis distance from every model's prediction exceeds this
/// is an outlier (chi-square, 2 degrees of freedom: 0.03 % of true fixes).
constexpr double kOutlierGate = 16.0;
/// No model's weight falls below this: one at zero could never win back.
constexpr double kMinWeight = 1e-4;

using Index = std::size_t;

}  // namespace

ActorTracker::ActorTracker() : weight_(kStartWeights) {}

void ActorTracker::start(const Vec3& position, const FixCovariance& covariance, double stamp) {
  for (Mode& mode : modes_) {
    mode.x << position.x(), position.y(), 0.0, 0.0;
    mode.p = Covariance::Zero();
    mode.p.topLeftCorner<2, 2>() = covariance;
    mode.p(2, 2) = mode.p(3, 3) = 4.0;  // walking or running: up to about 2 m/s either way
  }
  modes_[kStanding].p(2, 2) = modes_[kStanding].p(3, 3) = kStandingSpeed * kStandingSpeed;
  weight_ = kStartWeights;
  stamp_ = stamp;
  started_ = true;
}

void ActorTracker::predict(int model, double dt, State& x, Covariance& p) {
  if (!(dt > 0.0)) return;
  if (model == kStanding) {
    x.tail<2>().setZero();
    p.topLeftCorner<2, 2>() += kStandingDrift * kStandingDrift * dt * Eigen::Matrix2d::Identity();
    p.topRightCorner<2, 2>().setZero();
    p.bottomLeftCorner<2, 2>().setZero();
    p.bottomRightCorner<2, 2>() = kStandingSpeed * kStandingSpeed * Eigen::Matrix2d::Identity();
    return;
  }
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  // White-noise acceleration, per axis: [dt^4/4, dt^3/2; dt^3/2, dt^2] * q.
  const double sigma = kAccelerationSigma[static_cast<Index>(model)];
  const double q = sigma * sigma;
  Covariance noise = Covariance::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    noise(axis, axis) = q * std::pow(dt, 4) / 4.0;
    noise(axis, axis + 2) = noise(axis + 2, axis) = q * std::pow(dt, 3) / 2.0;
    noise(axis + 2, axis + 2) = q * dt * dt;
  }
  x = f * x;
  p = f * p * f.transpose() + noise;
}

ActorTracker::Mode ActorTracker::blend(const std::array<Mode, kModels>& modes, const std::array<double, kModels>& weights) {
  Mode mean;
  mean.x.setZero();
  for (Index m = 0; m < modes.size(); ++m) mean.x += weights[m] * modes[m].x;
  mean.p.setZero();
  for (Index m = 0; m < modes.size(); ++m) {
    const State d = modes[m].x - mean.x;
    mean.p += weights[m] * (modes[m].p + d * d.transpose());
  }
  return mean;
}

bool ActorTracker::lost(double stamp) const { return started_ && stamp - stamp_ > kLostAfter; }

std::array<ActorTracker::Mode, ActorTracker::kModels> ActorTracker::carried(double stamp, double now) const {
  // A lost actor is not carried on at her last speed for ever: she ran on for
  // kLostAfter at most, then is somewhere near there (the standing model's spread).
  const double moving_until = lost(now) ? std::min(stamp, stamp_ + kLostAfter) : stamp;
  std::array<Mode, kModels> ahead = modes_;
  for (Index m = 0; m < ahead.size(); ++m) {
    predict(static_cast<int>(m), moving_until - stamp_, ahead[m].x, ahead[m].p);
    if (stamp > moving_until) predict(kStanding, stamp - moving_until, ahead[m].x, ahead[m].p);
  }
  return ahead;
}

bool ActorTracker::update(const Vec3& position, const FixCovariance& covariance, double stamp) {
  if (!position.allFinite() || !covariance.allFinite() || !std::isfinite(stamp) || !(covariance(0, 0) > 0.0) ||
      !(covariance.determinant() > 0.0)) {
    throw std::invalid_argument("ActorTracker::update: a finite position and stamp and a positive definite covariance expected");
  }
  if (!started_) {
    start(position, covariance, stamp);
    return true;
  }
  if (stamp < stamp_) return false;
  const double dt = stamp - stamp_;

  // Mixing: each model starts from the blend of the models it may have come from.
  std::array<std::array<double, kModels>, kModels> transition{};  // [from][to]
  for (Index i = 0; i < kModels; ++i) {
    const double stay = std::exp(-dt / kMeanSojourn[i]);
    for (Index j = 0; j < kModels; ++j) transition[i][j] = i == j ? stay : (1.0 - stay) / (kModels - 1);
  }
  std::array<double, kModels> prior{};
  std::array<Mode, kModels> predicted{};
  for (Index j = 0; j < kModels; ++j) {
    std::array<double, kModels> from{};
    for (Index i = 0; i < kModels; ++i) prior[j] += transition[i][j] * weight_[i];
    for (Index i = 0; i < kModels; ++i) from[i] = transition[i][j] * weight_[i] / prior[j];
    predicted[j] = blend(modes_, from);
    predict(static_cast<int>(j), dt, predicted[j].x, predicted[j].p);
  }

  // An outlier lies far outside every model's prediction: it is believed only as far as
  // the gate (its covariance scaled up to put it there), so that a bad detection moves
  // the estimate little while a real jump is still followed.
  const Eigen::Vector2d z = position.head<2>();
  double nearest = std::numeric_limits<double>::infinity();
  for (const Mode& mode : predicted) {
    const Eigen::Vector2d innovation = z - mode.x.head<2>();
    const Eigen::Matrix2d s = mode.p.topLeftCorner<2, 2>() + covariance;
    nearest = std::min(nearest, innovation.dot(s.ldlt().solve(innovation)));
  }
  FixCovariance r = covariance;
  if (nearest > kOutlierGate) {
    ++outliers_;
    r *= nearest / kOutlierGate;
  }

  // Each model's Kalman update; its new weight, how well it foresaw the fix.
  double total = 0.0;
  for (Index j = 0; j < kModels; ++j) {
    Mode& mode = predicted[j];
    const Eigen::Vector2d innovation = z - mode.x.head<2>();
    const Eigen::Matrix2d s_inverse = (mode.p.topLeftCorner<2, 2>() + r).inverse();
    const Eigen::Matrix<double, 4, 2> gain = mode.p.leftCols<2>() * s_inverse;
    mode.x += gain * innovation;
    mode.p -= gain * mode.p.topRows<2>();
    const double likelihood = std::exp(-0.5 * innovation.dot(s_inverse * innovation)) * std::sqrt(s_inverse.determinant());
    weight_[j] = prior[j] * likelihood;
    total += weight_[j];
  }
  if (total > 0.0 && std::isfinite(total)) {
    for (double& w : weight_) w /= total;
  } else {
    weight_ = prior;  // no model foresaw it at all: the fix says nothing of which is right
  }
  double sum = 0.0;
  for (double& w : weight_) sum += (w = std::max(w, kMinWeight));
  for (double& w : weight_) w /= sum;
  modes_ = predicted;
  stamp_ = stamp;
  const Mode now = blend(modes_, weight_);
  if (now.x.tail<2>().norm() > kHeadingSpeed) heading_ = std::atan2(now.x(3), now.x(2));
  return true;
}

ActorEstimate ActorTracker::estimate(double stamp) const {
  const Mode now = blend(carried(stamp, stamp), weight_);
  ActorEstimate e;
  e.stamp = std::max(stamp, stamp_);
  e.position = Vec3(now.x(0), now.x(1), 0.0);
  e.velocity = Vec3(now.x(2), now.x(3), 0.0);
  e.heading = heading_;
  e.position_sigma = std::sqrt(0.5 * (now.p(0, 0) + now.p(1, 1)));
  e.standing = weight_[kStanding];
  e.lost = lost(stamp);
  return e;
}

std::vector<ActorTracker::Foreseen> ActorTracker::forecast_with_spread(double stamp, double step, int count) const {
  if (!(step > 0.0) || count < 0) throw std::invalid_argument("ActorTracker::forecast: step > 0 and count >= 0 expected");
  std::vector<Foreseen> points;
  points.reserve(static_cast<std::size_t>(count));
  const double from = std::max(stamp, stamp_);
  for (int k = 0; k < count; ++k) {
    const Mode ahead = blend(carried(from + step * k, from), weight_);
    points.push_back({Vec3(ahead.x(0), ahead.x(1), 0.0), std::sqrt(std::max(0.0, 0.5 * (ahead.p(0, 0) + ahead.p(1, 1))))});
  }
  return points;
}

std::vector<Vec3> ActorTracker::forecast(double stamp, double step, int count) const {
  std::vector<Vec3> points;
  for (const Foreseen& ahead : forecast_with_spread(stamp, step, count)) points.push_back(ahead.position);
  return points;
}

namespace {

/// A detection's ray is off by kRayAngleSigma (about two pixels of its centre) and
/// kTriangulatedSigma [m] across, both grown by how unsure the detection is (sureness):
/// a triangulated fix takes its spread from its rays' geometry.
constexpr double kRayAngleSigma = 0.005;
constexpr double kTriangulatedSigma = 0.05;
/// A fix from one camera is as sure across the line of sight as the detection's centre
/// (0.1 m and 2 cm per metre of range). Along it: from the ground, as the ray's angle
/// over the sine of its depression; by size, as her apparent size (a partly hidden actor
/// looks smaller, so farther: 0.1 m and 15 cm per metre).
constexpr double kAcrossSigma = 0.1, kAcrossSigmaPerMetre = 0.02;
constexpr double kAlongSigma = 0.1, kAlongSigmaPerMetre = 0.15;

/// The ground block of a fix's covariance: @p along [m] along @p direction, @p across
/// [m] across it.
FixCovariance along_line_of_sight(const Vec3& direction, double along, double across) {
  const Vec3 d = direction.normalized();
  const Eigen::Matrix3d c =
      along * along * d * d.transpose() + across * across * (Eigen::Matrix3d::Identity() - d * d.transpose());
  return c.topLeftCorner<2, 2>();
}

}  // namespace

ActorFusion::ActorFusion(double actor_height) : actor_height_(actor_height) {}

void ActorFusion::select(int camera, double stamp) { pending_pick_ = Pick{camera, stamp}; }

std::vector<ActorRay> ActorFusion::gated(double stamp, const std::vector<ActorRay>& rays) {
  if (settling_ && stamp > settling_->stamp) settling_.reset();
  if (settling_) {
    std::vector<ActorRay> picking;
    for (const ActorRay& ray : rays) {
      if (ray.camera == settling_->camera) {
        picking.push_back(ray);
      } else {
        ++counts_.gated;
      }
    }
    return picking;
  }
  if (!picked_ || !tracker_.started() || tracker_.lost(stamp)) return rays;
  const ActorEstimate her = tracker_.estimate(stamp);
  const Vec3 middle = her.position + Vec3(0.0, 0.0, actor_height_ / 2.0);
  // Wider the less sure the estimate: a turn or a sprint the filter has yet to follow is not someone else.
  const double gate = kSelectionGate + 3.0 * her.position_sigma;
  std::vector<ActorRay> kept;
  for (const ActorRay& ray : rays) {
    const double length = ray.direction.norm();
    const Vec3 to_her = middle - ray.origin;
    // A ray's distance from her middle, ahead of the camera (behind it, from the camera).
    const double along = length > 0.0 ? to_her.dot(ray.direction) / length : 0.0;
    const double off = along > 0.0 ? (to_her - along * ray.direction / length).norm() : to_her.norm();
    if (off <= gate) {
      kept.push_back(ray);
    } else {
      ++counts_.gated;
    }
  }
  return kept;
}

void ActorFusion::add(double stamp, const std::vector<ActorRay>& all_rays) {
  std::vector<ActorRay> fused;
  if (pending_pick_) {
    const Pick pick = *pending_pick_;
    const auto picked = std::find_if(all_rays.begin(), all_rays.end(), [&](const ActorRay& r) { return r.camera == pick.camera; });
    if (stamp > pick.stamp + 1e-9 && picked != all_rays.end()) {
      // Whom the operator picked, from the picking camera alone: the others still see whom they took for her.
      counts_.outliers += tracker_.outliers();
      tracker_ = ActorTracker();
      fused = {*picked};
      pending_pick_.reset();
      settling_ = Pick{pick.camera, stamp + kSelectionSettle};
      picked_ = true;
      ++counts_.selections;
    } else if (stamp > pick.stamp + kSelectionWait) {
      pending_pick_.reset();  // the picking camera saw nobody there: the pick changes nothing
      fused = gated(stamp, all_rays);
    } else {
      seen_by_ = 0;
      return;  // her track coasts until the picking camera's sighting comes
    }
  } else {
    fused = gated(stamp, all_rays);
  }
  seen_by_ = static_cast<int>(fused.size());
  if (const std::optional<Vec3> fix = triangulate(fused)) {
    const Eigen::Matrix3d spread = triangulation_covariance(fused, *fix, kRayAngleSigma, kTriangulatedSigma);
    tracker_.update(*fix, spread.topLeftCorner<2, 2>(), stamp);
    ++counts_.triangulated;
  } else if (fused.size() == 1) {
    const ActorRay& ray = fused.front();
    std::optional<Vec3> one = range_from_ground(ray, actor_height_);
    const bool grounded = one.has_value();
    if (!grounded) one = range_from_size(ray, actor_height_);
    if (one) {
      const double range = (*one - ray.origin).norm();
      const double along = grounded ? kAlongSigma + range * kRayAngleSigma / -ray.direction.normalized().z()
                                    : kAlongSigma + kAlongSigmaPerMetre * range;
      const double across = kAcrossSigma + kAcrossSigmaPerMetre * range;
      tracker_.update(*one, along_line_of_sight(ray.direction, along / sureness(ray), across / sureness(ray)), stamp);
      ++(grounded ? counts_.from_ground : counts_.from_size);
    }
  } else if (fused.empty()) {
    ++counts_.unseen;
  }
}

std::string describe(const FusionCounts& counts) {
  return std::to_string(counts.triangulated) + " triangulated, " + std::to_string(counts.from_ground) + " from the ground, " +
         std::to_string(counts.from_size) + " from size (" + std::to_string(counts.outliers) + " outliers), " +
         std::to_string(counts.unseen) + " frame sets without her" +
         (counts.selections > 0 ? ", " + std::to_string(counts.selections) + " picked by the operator" : std::string()) +
         (counts.gated > 0 ? ", " + std::to_string(counts.gated) + " rays far from her dropped" : std::string());
}

FusionCounts ActorFusion::counts() const {
  FusionCounts c = counts_;
  c.outliers += tracker_.outliers();
  return c;
}

std::vector<ActorState> ActorFusion::forecast(double stamp, double step, int count, const Vec3& fallback) const {
  std::vector<ActorState> states;
  if (!tracker_.started()) {
    states.assign(static_cast<std::size_t>(std::max(count, 0)), ActorState{fallback, Vec3::Zero(), 0.0});
    return states;
  }
  const ActorEstimate now = tracker_.estimate(stamp);
  for (const ActorTracker::Foreseen& ahead : tracker_.forecast_with_spread(stamp, step, count)) {
    states.push_back(ActorState{ahead.position + Vec3(0.0, 0.0, actor_height_ / 2.0), now.velocity, now.heading, ahead.sigma});
  }
  return states;
}

}  // namespace cinemesh
