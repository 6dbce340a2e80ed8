// Actor detection on frames the bench's renderer draws, against the ground truth of
// where the actor is: hit rate, pixel error, silence when the actor is out of view,
// partial occlusion, other drones in the frame.

#include "cinemesh/hil/actor_perception.hpp"
#include "cinemesh/hil/h264_encoder.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/onboard/actor_detector.hpp"
#include "cinemesh/onboard/h264_decoder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace cinemesh {
namespace {

using hil::CameraRenderer;
using hil::DynamicScene;

/// A camera @p distance m from the actor at @p bearing, @p height m up, looking at her middle.
CameraPose looking_at(const Vec3& actor_middle, double distance, double bearing, double height) {
  return aimed_at(actor_middle + Vec3(distance * std::cos(bearing), distance * std::sin(bearing), height), actor_middle);
}

struct Shot {
  cv::Mat image;
  std::optional<cv::Point2d> truth;  // the actor's middle in the image
};

Shot render(const CameraRenderer& renderer, const CameraPose& pose, const DynamicScene& scene) {
  Shot shot;
  renderer.render(pose, scene, shot.image);
  shot.truth = project(renderer.model(), pose, scene.actor_base + Vec3(0, 0, 0.5 * scene.actor_height));
  return shot;
}

TEST(ActorDetector, FindsTheActorInAClearViewWithinAPixelOrTwo) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  const CameraPose pose = looking_at(Vec3(0, 0, 0.9), 8.0, 0.3, 3.0);
  const Shot shot = render(renderer, pose, scene);
  const auto found = ActorDetector().detect(shot.image);
  ASSERT_TRUE(found.has_value());
  ASSERT_TRUE(shot.truth.has_value());
  EXPECT_LT(cv::norm(found->center - *shot.truth), 2.0);
  EXPECT_GT(found->confidence, 0.5);
  EXPECT_GT(found->box.height, found->box.width) << "an upright silhouette";
}

/// 200 views of her from random distances (4-20 m), bearings and heights (1-6 m), a
/// drone beside her (seeded: the same views every run).
std::vector<Shot> random_views() {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  scene.drones = {Vec3(4, 4, 3)};
  std::mt19937 random(7);
  std::uniform_real_distribution<double> distance(4.0, 20.0), bearing(-std::numbers::pi, std::numbers::pi), height(1.0, 6.0);
  std::vector<Shot> shots;
  shots.reserve(200);
  for (int k = 0; k < 200; ++k) {
    shots.push_back(render(renderer, looking_at(Vec3(0, 0, 0.9), distance(random), bearing(random), height(random)), scene));
  }
  return shots;
}

TEST(ActorDetector, HitsOnNineteenOfTwentyRandomViewsAndStaysAccurate) {
  const ActorDetector detector;
  int hits = 0, views = 0;
  std::vector<double> errors;
  for (const Shot& shot : random_views()) {
    ++views;
    const auto found = detector.detect(shot.image);
    if (!found) continue;
    ++hits;
    errors.push_back(cv::norm(found->center - *shot.truth));
  }
  EXPECT_GE(hits, views * 19 / 20) << hits << " of " << views;
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 1.5) << "median pixel error";
  EXPECT_LT(errors.back(), 6.0) << "worst pixel error";
}

TEST(ActorDetector, StaysAccurateOnTheStreamsH264Pictures) {
  // The emulator streams H.264 as a Bebop 2 does: its blocking and chroma subsampling
  // must not cost the detector her (every view a new scene: the encoder's worst case).
  const ActorDetector detector;
  hil::H264Encoder encoder({});
  H264Decoder decoder;
  int hits = 0;
  std::vector<double> errors;
  for (const Shot& shot : random_views()) {
    const std::optional<cv::Mat> picture = decoder.decode(encoder.encode(shot.image));
    ASSERT_TRUE(picture);
    const auto found = detector.detect(*picture);
    if (!found) continue;
    ++hits;
    errors.push_back(cv::norm(found->center - *shot.truth));
  }
  EXPECT_GE(hits, 190) << hits << " of 200";
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  // 2 px of an 856 x 480 picture: the 1.5 px the JPEG stream held at 640 x 360.
  EXPECT_LT(errors[errors.size() / 2], 2.0) << "median pixel error";
}

TEST(ActorDetector, IsSilentWhenTheActorIsOutOfView) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  scene.drones = {Vec3(3, 0, 3)};
  CameraPose away = looking_at(Vec3(0, 0, 0.9), 8.0, 0.0, 2.0);
  away.yaw += std::numbers::pi;  // turned round
  const Shot shot = render(renderer, away, scene);
  EXPECT_FALSE(shot.truth && in_view(renderer.model(), away, scene.actor_base));
  EXPECT_FALSE(ActorDetector().detect(shot.image).has_value());
}

TEST(ActorDetector, SeesThePartsOfAnActorBehindAPole) {
  // A 0.3 m pole 2 m in front of the actor cuts her silhouette in two halves.
  const std::vector<Obstacle> pole{Obstacle{"box", {OrientedBox{Vec3(2.0, 0.0, 1.5), Vec3(0.15, 0.15, 1.5), 0.0}}, 1.0}};
  const CameraRenderer renderer(CameraModel{}, pole);
  DynamicScene scene;
  const CameraPose pose = looking_at(Vec3(0, 0, 0.9), 6.0, 0.0, 0.0);
  const Shot shot = render(renderer, pose, scene);
  const auto found = ActorDetector().detect(shot.image);
  ASSERT_TRUE(found.has_value());
  EXPECT_LT(cv::norm(found->center - *shot.truth), 3.0) << "both halves taken, not one";
  const Shot clear = render(CameraRenderer(CameraModel{}, {}), pose, scene);
  const auto unoccluded = ActorDetector().detect(clear.image);
  ASSERT_TRUE(unoccluded.has_value());
  EXPECT_LT(found->pixels, unoccluded->pixels) << "the pole hides some of her";
  EXPECT_NEAR(found->box.width, unoccluded->box.width, 2) << "the box spans the whole silhouette";
}

TEST(ActorPerception, TwoCamerasFixTheActorWhereSheIs) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  scene.actor_base = Vec3(3.0, -2.0, 0.0);
  const Vec3 middle = scene.actor_base + Vec3(0, 0, 0.9);
  const std::vector<CameraPose> poses{looking_at(middle, 9.0, 0.4, 3.0), looking_at(middle, 7.0, 2.2, 2.0)};
  std::vector<cv::Mat> frames(2);
  for (std::size_t i = 0; i < 2; ++i) renderer.render(poses[i], scene, frames[i]);
  hil::ActorPerception perception(CameraModel{}, scene.actor_height);
  // A box around the image centre points along the camera's axis.
  const ActorRay axis = ray_through(CameraModel{}, poses[0], cv::Rect2d(418, 210, 20, 60));
  EXPECT_LT((axis.direction.normalized() - CameraFrame(poses[0]).forward).norm(), 1e-9);
  EXPECT_GT(axis.angular_height, 0.0);
  EXPECT_FALSE(perception.tracking());
  perception.observe(0.0, frames, poses);
  ASSERT_TRUE(perception.tracking());
  const auto now = perception.forecast(0.0, 2.0, 2, Vec3::Zero());
  ASSERT_EQ(now.size(), 2U);
  EXPECT_LT((now[0].position - middle).head<2>().norm(), 0.1) << "triangulated from the two frames";
  EXPECT_EQ(perception.figures().fusion.triangulated, 1U);
}

TEST(ForecastJudge, ScoresPositionsSeenByTwoAndForecastsWhenTheirTimeComes) {
  hil::ForecastJudge judge;
  // Truth walks 1 m/s along x; the estimate is 0.3 m off in y; the 2 s forecast 0.5 m
  // short, but for every fourth, 2.5 m short.
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    const Vec3 truth(t, 0.0, 0.9);
    judge.add(t, Vec3(t, 0.3, 0.0), k < 20 ? 2 : 1, Vec3(t + (k % 4 == 0 ? -0.5 : 1.5), 0.0, 0.0), truth);
  }
  const hil::PerceptionFigures f = judge.figures();
  EXPECT_NEAR(f.actor_position_rms_m, 0.3, 1e-9) << "heights ignored, single-camera estimates not scored";
  // Judged: the 21 forecasts made at 0.0 .. 2.0 s, 6 of them 2.5 m short.
  EXPECT_NEAR(f.forecast_2s_error_m, (15 * 0.5 + 6 * 2.5) / 21.0, 1e-9) << "the mean miss";
  EXPECT_NEAR(f.forecast_2s_rms_m, std::sqrt((15 * 0.25 + 6 * 6.25) / 21.0), 1e-9);
  EXPECT_EQ(f.judged, 41U);
}

TEST(ActorDetector, RefusesAnImageThatIsNotBgr) {
  const cv::Mat gray(360, 640, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(ActorDetector().detect(gray), std::invalid_argument);
  EXPECT_THROW(ActorDetector(DetectorConfig{{40, 40, 230}, 30, 0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace cinemesh
