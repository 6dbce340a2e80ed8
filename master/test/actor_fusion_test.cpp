// Triangulation of known points, range from apparent size, and the actor's filter
// and forecast on scripted walks with seeded measurement noise.

#include "cinemesh/master/actor_fusion.hpp"

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace cinemesh {
namespace {

ActorRay ray_to(const Vec3& camera, const Vec3& target) { return ActorRay{camera, target - camera, 0.0}; }

TEST(Triangulate, AKnownPointFromTwoPosesExactly) {
  const Vec3 actor(3.0, 4.0, 0.9);
  const auto fix = triangulate({ray_to(Vec3(0, 0, 3), actor), ray_to(Vec3(8, -1, 2), actor)});
  ASSERT_TRUE(fix.has_value());
  EXPECT_LT((*fix - actor).norm(), 1e-9);
}

TEST(Triangulate, ThreeNoisyRaysLandNearThePoint) {
  const Vec3 actor(-2.0, 5.0, 0.9);
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.005);  // about 0.3 deg of pointing error
  std::vector<ActorRay> rays;
  for (const Vec3& camera : {Vec3(4, 5, 3), Vec3(-2, -2, 4), Vec3(-8, 8, 2)}) {
    ActorRay r = ray_to(camera, actor);
    r.direction = r.direction.normalized() + Vec3(noise(random), noise(random), noise(random));
    rays.push_back(r);
  }
  const auto fix = triangulate(rays);
  ASSERT_TRUE(fix.has_value());
  EXPECT_LT((*fix - actor).norm(), 0.1);
}

TEST(Triangulate, NeedsTwoRaysThatAreNotParallel) {
  const Vec3 actor(10.0, 0.0, 0.9);
  EXPECT_FALSE(triangulate({ray_to(Vec3(0, 0, 2), actor)}).has_value()) << "one ray has no range";
  // Two cameras 0.2 m apart 10 m away: their rays are about 1 deg apart.
  EXPECT_FALSE(triangulate({ray_to(Vec3(0, 0, 2), actor), ray_to(Vec3(0, 0.2, 2), actor)}).has_value());
  EXPECT_TRUE(triangulate({ray_to(Vec3(0, 0, 2), actor), ray_to(Vec3(0, 3, 2), actor)}).has_value());
  EXPECT_FALSE(triangulate({ray_to(Vec3(0, 0, 2), actor), ActorRay{Vec3(0, 3, 2), Vec3::Zero(), 0.0}}).has_value());
}

TEST(RangeFromSize, RecoversTheDistanceOfAKnownHeight) {
  const double height = 1.8, distance = 10.0;
  ActorRay ray{Vec3(1, 2, 3), Vec3(0, 2, 0), 2.0 * std::atan(0.5 * height / distance)};
  const auto fix = range_from_size(ray, height);
  ASSERT_TRUE(fix.has_value());
  EXPECT_LT((*fix - Vec3(1, 12, 3)).norm(), 1e-9);
  ray.angular_height = 0.0;
  EXPECT_FALSE(range_from_size(ray, height).has_value());
}

/// Runs the tracker on fixes of @p path (ground positions by time) at the cameras' 15 Hz with
/// @p sigma of noise; returns {position RMS after the first 3 s, the 2 s forecast's RMS}.
template <typename Path>
std::pair<double, double> track(const Path& path, double sigma, double duration) {
  ActorTracker tracker;
  std::mt19937 random(11);
  std::normal_distribution<double> noise(0.0, sigma);
  double position_sq = 0.0, forecast_sq = 0.0;
  int position_n = 0, forecast_n = 0;
  for (int k = 0; k <= static_cast<int>(duration * 15.0); ++k) {
    const double t = k / 15.0;
    tracker.update(path(t) + Vec3(noise(random), noise(random), 0.0), round_fix(sigma), t);
    if (t < 3.0) continue;
    position_sq += (tracker.estimate(t).position - path(t)).squaredNorm();
    ++position_n;
    if (t + 2.0 <= duration) {
      forecast_sq += (tracker.forecast(t, 2.0, 2)[1] - path(t + 2.0)).squaredNorm();
      ++forecast_n;
    }
  }
  return {std::sqrt(position_sq / position_n), std::sqrt(forecast_sq / forecast_n)};
}

TEST(ActorTracker, FollowsAStraightWalkAndForecastsIt) {
  const Vec3 velocity(1.2, 0.5, 0.0);
  const auto walk = [&](double t) { return Vec3(velocity * t); };
  const auto [position_rms, forecast_rms] = track(walk, 0.15, 20.0);
  EXPECT_LT(position_rms, 0.12) << "fixes of 0.15 m noise, filtered";
  EXPECT_LT(forecast_rms, 0.3) << "2 s ahead on a straight walk";
  ActorTracker tracker;
  for (double t = 0.0; t <= 5.0; t += 0.1) tracker.update(walk(t), round_fix(0.05), t);
  const ActorEstimate e = tracker.estimate(5.0);
  EXPECT_LT((e.velocity - velocity).norm(), 0.05);
  EXPECT_NEAR(e.heading, std::atan2(velocity.y(), velocity.x()), deg_to_rad(2.0));
  EXPECT_LT(e.position_sigma, 0.05) << "tighter than any one fix";
  EXPECT_LT(e.standing, 0.05);
  const std::vector<Vec3> ahead = tracker.forecast(5.0, 0.5, 21);
  ASSERT_EQ(ahead.size(), 21U);
  EXPECT_LT((ahead.back() - walk(15.0)).norm(), 0.3) << "10 s ahead at the local planners' 0.5 s steps";
  // The same positions with their spreads, which grow with the horizon.
  const std::vector<ActorTracker::Foreseen> spread = tracker.forecast_with_spread(5.0, 0.5, 21);
  ASSERT_EQ(spread.size(), ahead.size());
  for (std::size_t k = 0; k < spread.size(); ++k) {
    EXPECT_EQ(spread[k].position, ahead[k]);
    if (k > 0) {
      EXPECT_GE(spread[k].sigma, spread[k - 1].sigma) << k;
    }
  }
  EXPECT_LT(spread.front().sigma, 0.05) << "now: the estimate's own";
  EXPECT_GT(spread.back().sigma, spread.front().sigma);
}

TEST(ActorTracker, KeepsUpWithATurningWalk) {
  // 1.4 m/s around a 10 m circle: a constant-velocity forecast cuts the corner by
  // 10 (1 - cos 0.28) = 0.39 m at 2 s even with the exact velocity; the filter's lag adds to it.
  const auto circle = [](double t) { return Vec3(10.0 * std::cos(0.14 * t), 10.0 * std::sin(0.14 * t), 0.0); };
  const auto [position_rms, forecast_rms] = track(circle, 0.15, 30.0);
  EXPECT_LT(position_rms, 0.15);
  EXPECT_GT(forecast_rms, 0.39) << "no forecast beats the geometry of a constant velocity";
  EXPECT_LT(forecast_rms, 1.0);
}

TEST(ActorTracker, KeepsTheHeadingWhileSheStandsAndDropsOldFixes) {
  ActorTracker tracker;
  for (double t = 0.0; t <= 3.0; t += 0.2) tracker.update(Vec3(0.0, 1.4 * t, 0.0), round_fix(0.05), t);  // walking north
  for (double t = 3.2; t <= 12.0; t += 0.2) tracker.update(Vec3(0.0, 1.4 * 3.0, 0.0), round_fix(0.05), t);  // then standing
  EXPECT_NEAR(tracker.estimate(12.0).heading, deg_to_rad(90.0), deg_to_rad(5.0));
  EXPECT_LT(tracker.estimate(12.0).velocity.norm(), 0.1);
  EXPECT_GT(tracker.estimate(12.0).standing, 0.8);
  EXPECT_FALSE(tracker.update(Vec3(5, 5, 0), round_fix(0.05), 1.0)) << "a fix older than the estimate";
  EXPECT_THROW(tracker.update(Vec3(NAN, 0, 0), round_fix(0.05), 13.0), std::invalid_argument);
  EXPECT_THROW(tracker.update(Vec3(0, 0, 0), round_fix(0.0), 13.0), std::invalid_argument);
  FixCovariance not_a_covariance;
  not_a_covariance << 1.0, 2.0, 2.0, 1.0;  // negative determinant
  EXPECT_THROW(tracker.update(Vec3(0, 0, 0), not_a_covariance, 13.0), std::invalid_argument);
}

TEST(ActorTracker, ALostActorIsHeldWhereHerLastRunTookHer) {
  // 3 m/s east for 4 s, then no camera sees her: she is carried on for kLostAfter (1 s),
  // then held there, not flown after at 3 m/s for the rest of the shoot.
  ActorTracker tracker;
  for (double t = 0.0; t <= 4.0 + 1e-9; t += 0.1) tracker.update(Vec3(3.0 * t, 0.0, 0.0), round_fix(0.05), t);
  EXPECT_FALSE(tracker.lost(4.0 + kLostAfter));
  EXPECT_TRUE(tracker.lost(4.0 + kLostAfter + 0.1));
  const double ran_to = 3.0 * (4.0 + kLostAfter);
  EXPECT_NEAR(tracker.estimate(4.5).position.x(), 13.5, 0.2) << "just out of sight: still running";
  const ActorEstimate later = tracker.estimate(30.0);
  EXPECT_TRUE(later.lost);
  EXPECT_NEAR(later.position.x(), ran_to, 0.2);
  EXPECT_LT(later.velocity.norm(), 0.1);
  for (const Vec3& p : tracker.forecast(30.0, 2.0, 6)) EXPECT_NEAR(p.x(), ran_to, 0.2) << "every forecast holds";
  const std::vector<Vec3> tracked = tracker.forecast(4.0, 2.0, 3);
  EXPECT_NEAR(tracked[2].x(), 24.0, 0.3) << "while she is seen, the forecast runs on with her";
  tracker.update(Vec3(20.0, 1.0, 0.0), round_fix(0.05), 30.0);
  EXPECT_FALSE(tracker.estimate(30.0).lost) << "found again";
}

TEST(ActorTracker, SeesAStopAndAStartWithinAboutASecond) {
  // 1.4 m/s north for 6 s, 4 s standing, then on again. A constant-velocity filter
  // that is smooth on the walk overshoots a stop by metres; the standing model ends it.
  const auto walk = [](double t) { return Vec3(0.0, 1.4 * std::clamp(t, 0.0, 6.0) + 1.4 * std::max(0.0, t - 10.0), 0.0); };
  ActorTracker tracker;
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (double t = 0.0; t <= 14.0 + 1e-9; t += 1.0 / 15.0) {
    tracker.update(walk(t) + Vec3(noise(random), noise(random), 0.0), round_fix(0.05), t);
    if (std::abs(t - 5.0) < 0.03) {
      EXPECT_LT(tracker.estimate(t).standing, 0.1) << "walking";
      EXPECT_LT((tracker.forecast(t, 1.0, 1)[0] - walk(t)).norm(), 0.15);
    }
    if (std::abs(t - 7.2) < 0.03) {
      EXPECT_GT(tracker.estimate(t).standing, 0.5) << "1.2 s after she stopped";
      EXPECT_LT((tracker.forecast(t, 2.0, 2)[1] - walk(6.0)).norm(), 0.3) << "she will still stand there";
    }
    if (std::abs(t - 11.2) < 0.03) {
      EXPECT_LT(tracker.estimate(t).standing, 0.2) << "1.2 s after she set off again";
      EXPECT_LT((tracker.forecast(t, 2.0, 2)[1] - walk(t + 2.0)).norm(), 0.6);
    }
  }
}

TEST(ActorTracker, NoMotionForecastMeetsAnRmsTargetOnARectangleWalk) {
  // The 2 s forecast from her true position and velocity (no filter at all), every 0.2 s
  // of open-field's rectangle: the few forecasts made just before a right-angle turn or
  // a stop dominate the RMS; the mean miss is small. Hence forecast_2s_error_m is the
  // mean (docs/targets.md).
  const Scenario scenario = load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/open-field.yaml");
  const ActorScript script(scenario.actor, scenario.duration);
  double sum = 0.0, squares = 0.0;
  int n = 0;
  for (double t = 0.0; t + 2.0 <= script.end_time() + 1e-9; t += 0.2, ++n) {
    const ActorState now = script.state_at(t);
    const double miss = (now.position + 2.0 * now.velocity - script.state_at(t + 2.0).position).norm();
    sum += miss;
    squares += miss * miss;
  }
  EXPECT_NEAR(std::sqrt(squares / n), 0.87, 0.02) << "RMS";
  EXPECT_NEAR(sum / n, 0.32, 0.02) << "mean";
}

TEST(ActorTracker, ABadFixMovesTheEstimateLittle) {
  ActorTracker tracker;
  for (double t = 0.0; t <= 4.0 + 1e-9; t += 0.1) tracker.update(Vec3(1.0 * t, 0.0, 0.0), round_fix(0.1), t);
  tracker.update(Vec3(4.1, 3.0, 0.0), round_fix(0.1), 4.1);  // a detection 3 m off her line
  EXPECT_EQ(tracker.outliers(), 1U);
  EXPECT_LT(std::abs(tracker.estimate(4.1).position.y()), 0.3);
  for (double t = 4.2; t <= 6.0 + 1e-9; t += 0.1) tracker.update(Vec3(1.0 * t, 0.0, 0.0), round_fix(0.1), t);
  EXPECT_LT(std::abs(tracker.estimate(6.0).position.y()), 0.05);
}

TEST(RangeFromGround, RecoversHerMiddleFromAnAngleDown) {
  const double height = 1.8;
  const Vec3 middle(6.0, 2.0, 0.9);
  const auto fix = range_from_ground(ray_to(Vec3(0, 2, 4), middle), height);
  ASSERT_TRUE(fix.has_value());
  EXPECT_LT((*fix - middle).norm(), 1e-9);
  EXPECT_FALSE(range_from_ground(ray_to(Vec3(0, 2, 1.2), middle), height).has_value()) << "3 deg down: too level";
  EXPECT_FALSE(range_from_ground(ray_to(Vec3(0, 2, 0.5), middle), height).has_value()) << "looking up";
}

TEST(TriangulationCovariance, IsLongAlongRaysCloseToParallel) {
  const Vec3 actor(10.0, 0.0, 0.9);
  // Two cameras behind her, 10 deg apart at her: poor range along x, good across.
  const std::vector<ActorRay> rays = {ray_to(Vec3(0, -0.87, 0.9), actor), ray_to(Vec3(0, 0.87, 0.9), actor)};
  const Eigen::Matrix3d c = triangulation_covariance(rays, actor, 0.01, 0.0);
  EXPECT_GT(std::sqrt(c(0, 0)), 5.0 * std::sqrt(c(1, 1)));
  EXPECT_NEAR(std::sqrt(c(1, 1)), 0.1 / std::sqrt(2.0), 0.01) << "0.1 m across each ray at 10 m";
  // At right angles both ways are as good.
  const Eigen::Matrix3d square = triangulation_covariance({ray_to(Vec3(0, 0, 0.9), actor), ray_to(Vec3(10, -10, 0.9), actor)},
                                                          actor, 0.01, 0.0);
  EXPECT_NEAR(square(0, 0), square(1, 1), 1e-9);
}

TEST(ActorFusion, FixesFromTwoCamerasOrOneAndStandsAtTheCallSheetBefore) {
  ActorFusion fusion(1.8);
  const Vec3 call_sheet(5, 5, 0.9);
  const auto before = fusion.forecast(0.0, 2.0, 3, call_sheet);
  ASSERT_EQ(before.size(), 3U);
  EXPECT_TRUE(before[2].position.isApprox(call_sheet)) << "no fix yet: where the call sheet puts her";
  const Vec3 middle(2, 1, 0.9);
  fusion.add(0.0, {ray_to(Vec3(-6, 1, 3), middle), ray_to(Vec3(2, -7, 4), middle)});
  EXPECT_EQ(fusion.seen_by(), 2);
  ASSERT_TRUE(fusion.tracking());
  const auto now = fusion.forecast(0.0, 0.5, 1, call_sheet);
  EXPECT_LT((now[0].position - middle).norm(), 1e-6) << "her middle: the ground fix raised by half her height";
  // One camera looking level: range from her apparent height (1.8 m at 8 m: 2 atan(0.9 / 8)).
  ActorRay level = ray_to(Vec3(-6, 1, 0.9), Vec3(2, 1, 0.9));
  level.angular_height = 2.0 * std::atan(0.9 / 8.0);
  fusion.add(0.1, {level});
  // One camera looking down at her: range from her middle's height.
  fusion.add(0.2, {ray_to(Vec3(-4, 1, 4), middle)});
  fusion.add(0.3, {});
  EXPECT_EQ(fusion.seen_by(), 0);
  const FusionCounts counts = fusion.counts();
  EXPECT_EQ(counts.triangulated, 1U);
  EXPECT_EQ(counts.from_size, 1U);
  EXPECT_EQ(counts.from_ground, 1U);
  EXPECT_EQ(counts.unseen, 1U);
  EXPECT_EQ(describe(counts), "1 triangulated, 1 from the ground, 1 from size (0 outliers), 1 frame sets without her");
  EXPECT_LT((fusion.forecast(0.2, 0.5, 1, call_sheet)[0].position - middle).norm(), 0.05) << "she stood still at every fix";
}

TEST(ActorFusion, AnOperatorsPickRestartsHerTrackFromThePickingCamera) {
  ActorFusion fusion(1.8);
  const Vec3 her(0.0, 0.0, 0.9), him(4.0, 0.0, 0.9);
  const Vec3 camera0(-6.0, -6.0, 4.0), camera1(6.0, -6.0, 4.0);
  const auto seen = [](const Vec3& camera, const Vec3& person, int id) {
    ActorRay ray = ray_to(camera, person);
    ray.camera = id;
    return ray;
  };
  double t = 0.0;
  for (; t < 2.0; t += 0.1) fusion.add(t, {seen(camera0, her, 0), seen(camera1, her, 1)});
  const auto where = [&](double at) { return fusion.tracker().estimate(at).position; };
  EXPECT_LT((where(t) - Vec3(0, 0, 0)).norm(), 0.1);
  // The operator clicks him in camera 1. Its sightings of the frames before the pick change nothing;
  // from the next frame on it sees him, camera 0 still her.
  fusion.select(1, t);
  const double first_pick = t;
  fusion.add(t, {seen(camera0, her, 0), seen(camera1, her, 1)});
  EXPECT_EQ(fusion.counts().selections, 0U) << "a frame of the pick's time is from before it";
  for (t += 0.1; t < 4.0; t += 0.1) fusion.add(t, {seen(camera0, her, 0), seen(camera1, him, 1)});
  EXPECT_EQ(fusion.counts().selections, 1U);
  EXPECT_LT((where(t) - Vec3(4, 0, 0)).norm(), 0.3) << "the track follows whom was picked";
  EXPECT_GT(fusion.counts().gated, 10U) << "camera 0's rays to her are another person's now";
  // Camera 0 comes to see him too: for kSelectionSettle the picking camera alone fixes him, then both.
  const std::uint64_t triangulated = fusion.counts().triangulated;
  for (; t < first_pick + kSelectionSettle - 0.2; t += 0.1) fusion.add(t, {seen(camera0, him, 0), seen(camera1, him, 1)});
  EXPECT_EQ(fusion.counts().triangulated, triangulated) << "the picking camera alone while the pick settles";
  for (; t < first_pick + kSelectionSettle + 1.0; t += 0.1) fusion.add(t, {seen(camera0, him, 0), seen(camera1, him, 1)});
  EXPECT_GT(fusion.counts().triangulated, triangulated + 5);
  // Camera 0 back on her: its rays pass far from him and are dropped.
  const std::uint64_t gated = fusion.counts().gated;
  for (const double until = t + 1.0; t < until; t += 0.1) fusion.add(t, {seen(camera0, her, 0), seen(camera1, him, 1)});
  EXPECT_GE(fusion.counts().gated, gated + 9);
  EXPECT_LT((where(t) - Vec3(4, 0, 0)).norm(), 0.3);
  EXPECT_LT((where(t) - Vec3(4, 0, 0)).norm(), 0.1);
  // A pick in a camera that then sees nobody: after kSelectionWait the others go on as before.
  fusion.select(0, t);
  const double picked_at = t;
  for (t += 0.1; t < picked_at + kSelectionWait + 0.5; t += 0.1) fusion.add(t, {seen(camera1, him, 1)});
  EXPECT_EQ(fusion.counts().selections, 1U);
  EXPECT_LT((where(t) - Vec3(4, 0, 0)).norm(), 0.3);
  EXPECT_FALSE(fusion.tracker().lost(t)) << "camera 1's sightings fix him again once the pick is given up";
}

}  // namespace
}  // namespace cinemesh
