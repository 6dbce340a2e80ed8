// The person tracker on frames the bench's renderer draws (the actor and bystanders as
// walking figures), against the ground truth of where she is: hit rate, box overlap,
// silence when she is out of view, the H.264 stream's pictures, a bystander beside her,
// and two cameras' sightings fused.

#include "cinemesh/hil/actor_perception.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/hil/h264_encoder.hpp"
#include "cinemesh/onboard/h264_decoder.hpp"
#include "cinemesh/onboard/person_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

namespace cinemesh {
namespace {

using hil::CameraRenderer;
using hil::DynamicScene;

/// A camera @p distance m from her middle at @p bearing, @p height m up, looking at it.
CameraPose looking_at(const Vec3& actor_middle, double distance, double bearing, double height) {
  return aimed_at(actor_middle + Vec3(distance * std::cos(bearing), distance * std::sin(bearing), height), actor_middle);
}

Vec3 middle_of(const hil::PersonPose& person) { return person.feet + Vec3(0, 0, person.height / 2.0); }

struct Shot {
  cv::Mat image;
  CameraPose pose;
  std::optional<cv::Rect2d> truth;  // her box in the image
};

Shot render(const CameraRenderer& renderer, const CameraPose& pose, const DynamicScene& scene) {
  Shot shot;
  shot.pose = pose;
  renderer.render(pose, scene, shot.image);
  shot.truth = hil::person_box(renderer.model(), CameraFrame(pose), scene.actor);
  return shot;
}

/// The tracker's actor on @p image after two looks (a track counts from its second hit),
/// searching where she stands.
std::optional<TrackedPerson> track(const cv::Mat& image, const CameraPose& pose, const DynamicScene& scene) {
  PersonTracker people(DetectorSpec{});
  const auto expected = expected_person_box(CameraModel{}, pose, middle_of(scene.actor), scene.actor.height);
  people.update(image, expected);
  people.update(image, expected);
  return people.target();
}

TEST(PersonTracker, FindsHerInAClearViewWithATightBox) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  const Shot shot = render(renderer, looking_at(middle_of(scene.actor), 8.0, 0.3, 3.0), scene);
  const auto her = track(shot.image, shot.pose, scene);
  ASSERT_TRUE(her.has_value());
  ASSERT_TRUE(shot.truth.has_value());
  EXPECT_GT(iou(her->box, *shot.truth), 0.6);
  EXPECT_GT(her->score, 0.4);
  EXPECT_GT(her->box.height, 2.0 * her->box.width) << "an upright person";
}

/// 100 views of her walking, from random distances (5-14 m), bearings and heights
/// (1.5-6 m), random strides, a drone beside her (seeded: the same views every run).
std::vector<Shot> random_views() {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  scene.drones = {Vec3(4, 4, 3)};
  std::mt19937 random(7);
  std::uniform_real_distribution<double> distance(5.0, 14.0), bearing(-std::numbers::pi, std::numbers::pi), height(1.5, 6.0);
  std::vector<Shot> shots;
  shots.reserve(100);
  for (int k = 0; k < 100; ++k) {
    scene.actor.heading = bearing(random);
    scene.actor.stride_phase = bearing(random);
    shots.push_back(render(renderer, looking_at(middle_of(scene.actor), distance(random), bearing(random), height(random)), scene));
  }
  return shots;
}

/// How many of @p shots (each through @p picture_of) the tracker finds her in at IoU >= 0.5.
int hits_on(const std::vector<Shot>& shots, const std::function<cv::Mat(const cv::Mat&)>& picture_of) {
  DynamicScene scene;
  int hits = 0;
  for (const Shot& shot : shots) {
    const auto her = track(picture_of(shot.image), shot.pose, scene);
    hits += her && shot.truth && iou(her->box, *shot.truth) >= 0.5 ? 1 : 0;
  }
  return hits;
}

TEST(PersonTracker, FindsHerInNineOfTenRandomViews) {
  const std::vector<Shot> shots = random_views();
  const int hits = hits_on(shots, [](const cv::Mat& image) { return image; });
  EXPECT_GE(hits, 90) << hits << " of 100";
}

TEST(PersonTracker, FindsHerAsWellInTheStreamsH264Pictures) {
  // The emulator streams H.264 as a Bebop 2 does: its blocking and chroma subsampling
  // must not cost the detector her (every view a new scene: the encoder's worst case).
  hil::H264Encoder encoder({});
  H264Decoder decoder;
  const int hits = hits_on(random_views(), [&](const cv::Mat& image) {
    const std::optional<cv::Mat> picture = decoder.decode(encoder.encode(image));
    return picture ? *picture : cv::Mat();
  });
  EXPECT_GE(hits, 88) << hits << " of 100";
}

TEST(PersonTracker, IsSilentWhenSheIsOutOfView) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  scene.drones = {Vec3(3, 0, 3)};
  CameraPose away = looking_at(middle_of(scene.actor), 8.0, 0.0, 2.0);
  away.yaw += std::numbers::pi;  // turned round
  const Shot shot = render(renderer, away, scene);
  EXPECT_FALSE(shot.truth && (*shot.truth & cv::Rect2d(0, 0, 856, 480)).area() > 0.0);
  EXPECT_FALSE(track(shot.image, away, scene).has_value());
  EXPECT_FALSE(expected_person_box(CameraModel{}, away, middle_of(scene.actor), scene.actor.height).has_value());
}

/// Her and a bystander 1.5 m beside her, the same size, in another look.
DynamicScene her_and_a_bystander_beside_her() {
  DynamicScene scene;
  hil::PersonPose bystander = scene.actor;
  bystander.feet = Vec3(0, 1.5, 0);
  bystander.look = 1;
  scene.bystanders = {bystander};
  return scene;
}

TEST(PersonTracker, TakesHerNotTheBystanderBesideHer) {
  // The forecast says which one is she.
  const CameraRenderer renderer(CameraModel{}, {});
  const DynamicScene scene = her_and_a_bystander_beside_her();
  const hil::PersonPose& bystander = scene.bystanders.front();
  const CameraPose pose = looking_at(middle_of(scene.actor), 9.0, 0.0, 3.0);
  const Shot shot = render(renderer, pose, scene);
  const auto her = track(shot.image, pose, scene);
  ASSERT_TRUE(her.has_value());
  EXPECT_GT(iou(her->box, *shot.truth), 0.5) << "she, not the bystander";
  const auto his_box = hil::person_box(renderer.model(), CameraFrame(pose), bystander);
  EXPECT_LT(iou(her->box, *his_box), 0.2);
}

TEST(PersonTracker, TheOperatorsClickPicksWhomToFilmAndTheForecastWaitsForIt) {
  const CameraRenderer renderer(CameraModel{}, {});
  const DynamicScene scene = her_and_a_bystander_beside_her();
  const hil::PersonPose& bystander = scene.bystanders.front();
  const CameraPose pose = looking_at(middle_of(scene.actor), 9.0, 0.0, 3.0);
  const Shot shot = render(renderer, pose, scene);
  const auto her_box = expected_person_box(CameraModel{}, pose, middle_of(scene.actor), scene.actor.height);
  PersonTracker people(DetectorSpec{});
  for (int k = 0; k < 10; ++k) people.update(shot.image, her_box);  // the first full-frame search merged: both followed
  const auto his_box = hil::person_box(renderer.model(), CameraFrame(pose), bystander);
  ASSERT_TRUE(his_box && people.target());
  const int her_id = people.target()->id;
  const cv::Point2d on_him = (his_box->tl() + his_box->br()) * 0.5;
  EXPECT_FALSE(people.select(cv::Point2d(2, 2))) << "nobody in the corner";
  EXPECT_EQ(people.target()->id, her_id) << "a click on nobody changes nothing";
  ASSERT_TRUE(people.select(on_him));
  EXPECT_GT(iou(people.target()->box, *his_box), 0.5) << "the click's person";
  const int his_id = people.target()->id;
  // The forecast still points at her (the fused track has yet to follow the pick): it waits.
  for (int k = 0; k < kOperatorHoldFrames - 1; ++k) people.update(shot.image, her_box);
  EXPECT_EQ(people.target()->id, his_id) << "the forecast does not undo a pick at once";
  // A click whose person the tracker still follows names that person, wherever the click is now.
  ASSERT_TRUE(people.select(cv::Point2d(2, 2), her_id));
  EXPECT_EQ(people.target()->id, her_id);
  EXPECT_FALSE(people.select(cv::Point2d(2, 2), 9999)) << "a person no longer followed, and nobody under the click";
}

TEST(PersonTracker, KeepsHerWhileABystanderWalksPastInFrontOfHer) {
  // She strolls right across the image; a bystander 0.5 m nearer the camera walks left,
  // faster, and hides her as he passes; he is dressed as she is. Two people crossing are
  // not one person tracked twice: his track takes him on, hers comes out on her.
  const CameraRenderer renderer(CameraModel{}, {});
  const CameraPose pose = looking_at(Vec3(0, 0, 0.9), 9.0, 0.0, 3.0);
  PersonTracker people(DetectorSpec{});
  constexpr int kFrames = 45;
  int on_her = 0, on_him = 0;
  for (int k = 0; k < kFrames; ++k) {
    DynamicScene scene;
    scene.actor.feet = Vec3(0, -0.3 + 0.02 * k, 0);  // 0.3 m/s at 15 frames a second
    scene.actor.heading = std::numbers::pi / 2.0;
    scene.actor.stride_phase = 0.2 * k;
    hil::PersonPose him = scene.actor;
    him.feet = Vec3(0.5, 2.7 - 0.12 * k, 0);  // 1.8 m/s
    him.heading = -std::numbers::pi / 2.0;
    him.stride_phase = 0.8 * k;  // dressed as she is: only how each moves tells them apart
    scene.bystanders = {him};
    const Shot shot = render(renderer, pose, scene);
    // The forecast names her for the first frames (whom to film), then says nothing.
    people.update(shot.image, k < 10 ? shot.truth : std::nullopt);
    if (k < kFrames - 10 || !people.target()) continue;
    const std::optional<cv::Rect2d> his_box = hil::person_box(renderer.model(), CameraFrame(pose), him);
    on_her += shot.truth && iou(people.target()->box, *shot.truth) > 0.5 ? 1 : 0;
    on_him += his_box && iou(people.target()->box, *his_box) > 0.5 ? 1 : 0;
  }
  EXPECT_GE(on_her, 8) << "of the last 10 frames, after the crossing";
  EXPECT_EQ(on_him, 0);
}

/// Frames in which @p people's actor is reported on her (its centre inside her true box),
/// the camera rising from a side view to straight above her, then holding there.
struct RisingView {
  int on_her = 0;          // frames her box was on her
  int followed = 0;        // of them, by her colours alone
  int followed_off = 0;    // frames followed by colour but off her
  bool at_the_end = true;  // still reported after the hold above her
};

RisingView rise_over_her(PersonTrackerConfig config) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  PersonTracker people(DetectorSpec{}, config);
  RisingView out;
  const int rise = 40, hold = 30;
  for (int k = 0; k < rise + hold; ++k) {
    const double elevation = deg_to_rad(15.0 + 74.0 * std::min(1.0, static_cast<double>(k) / rise));
    const double range = 7.0;
    const CameraPose pose = looking_at(middle_of(scene.actor), range * std::cos(elevation), 0.4, range * std::sin(elevation));
    const Shot shot = render(renderer, pose, scene);
    people.update(shot.image);
    const auto her = people.target();
    const bool on_her = her && shot.truth && shot.truth->contains(cv::Point2d(her->box.x + her->box.width / 2, her->box.y + her->box.height / 2));
    out.on_her += on_her ? 1 : 0;
    if (her && her->followed > 0) ++(on_her ? out.followed : out.followed_off);
    if (k == rise + hold - 1) out.at_the_end = her.has_value();
  }
  return out;
}

TEST(PersonTracker, FollowsHerByHerColoursWhereTheDetectorCannotSeeAPerson) {
  // From above, no people detector knows a person; her colours against the ground's
  // keep her a few frames more (a runner passing under a drone), then she is given up.
  PersonTrackerConfig detector_only;
  detector_only.follow_frames = 0;
  const RisingView without = rise_over_her(detector_only);
  const RisingView with = rise_over_her(PersonTrackerConfig{});
  EXPECT_EQ(without.followed, 0);
  EXPECT_GT(with.followed, 5);
  EXPECT_EQ(with.followed_off, 0) << "every frame followed was on her";
  EXPECT_GE(with.on_her, without.on_her + 10) << "frames on her: " << with.on_her << " against " << without.on_her;
  EXPECT_FALSE(with.at_the_end) << "followed for follow_frames at most";
}

TEST(PersonTracker, CatchesUpWithARunnerAFullSearchFoundFramesAgo) {
  // 4.5 m/s across a still camera's view, 9 m away: a full-frame search merged
  // reacquire_delay (6) frames after its picture is about a box's width behind her.
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  const CameraPose pose = looking_at(Vec3(0, 0, 0.9), 9.0, 0.0, 2.0);
  PersonTracker people(DetectorSpec{});
  int on_her = 0;
  for (int k = 0; k < 24; ++k) {
    scene.actor.feet = Vec3(0, -3.0 + 0.3 * k, 0);
    scene.actor.heading = std::numbers::pi / 2.0;
    scene.actor.stride_phase = 0.8 * k;
    const Shot shot = render(renderer, pose, scene);
    people.update(shot.image);
    const auto her = people.target();
    if (her && shot.truth && iou(her->box, *shot.truth) > 0.4) ++on_her;
  }
  EXPECT_GE(on_her, 12) << "tracked from soon after the first full search";
}

TEST(PersonTracker, RefusesAnImageThatIsNotBgr) {
  PersonTracker people(DetectorSpec{});
  EXPECT_THROW(people.update(cv::Mat(360, 640, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  PersonTrackerConfig bad;
  bad.reacquire_delay = 0;
  EXPECT_THROW(PersonTracker(DetectorSpec{}, bad), std::invalid_argument);
}

TEST(ActorPerception, TwoCamerasFixTheActorWhereSheIs) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  scene.actor.feet = Vec3(3.0, -2.0, 0.0);
  const Vec3 middle = middle_of(scene.actor);
  const std::vector<CameraPose> poses{looking_at(middle, 9.0, 0.4, 3.0), looking_at(middle, 7.0, 2.2, 2.0)};
  std::vector<cv::Mat> frames(2);
  for (std::size_t i = 0; i < 2; ++i) renderer.render(poses[i], scene, frames[i]);
  // The call sheet puts her a metre off: the cameras find her where she really is.
  hil::ActorPerception perception(CameraModel{}, scene.actor.height, middle + Vec3(1.0, 0.0, 0.0));
  // A box around the image centre points along the camera's axis.
  const ActorRay axis = ray_through(CameraModel{}, poses[0], cv::Rect2d(418, 210, 20, 60));
  EXPECT_LT((axis.direction.normalized() - CameraFrame(poses[0]).forward).norm(), 1e-9);
  EXPECT_GT(axis.angular_height, 0.0);
  EXPECT_FALSE(perception.tracking());
  // Ten frames of each camera (a track counts from its second hit; a camera the call sheet
  // misled finds her by its full-frame search, merged a few frames later).
  for (int k = 0; k < 10; ++k) perception.observe(0.1 * k, frames, poses);
  ASSERT_TRUE(perception.tracking());
  const auto now = perception.forecast(0.9, 2.0, 2, Vec3::Zero());
  ASSERT_EQ(now.size(), 2U);
  EXPECT_LT((now[0].position - middle).head<2>().norm(), 0.25) << "triangulated from the two frames";
  EXPECT_GE(perception.figures().fusion.triangulated, 1U);
}

TEST(ForecastJudge, AnEstimateNearerABystanderThanHerIsAnIdentitySwitch) {
  hil::ForecastJudge judge;
  const Vec3 her(0.0, 0.0, 0.9), him(3.0, 0.0, 0.9);
  EXPECT_FALSE(judge.add(0.0, Vec3(0.2, 0, 0), 2, Vec3::Zero(), her, {him}));
  EXPECT_FALSE(judge.add(0.1, Vec3(1.4, 0, 0), 2, Vec3::Zero(), her, {him})) << "off her, but nearer her than him";
  EXPECT_TRUE(judge.add(0.2, Vec3(2.5, 0, 0), 2, Vec3::Zero(), her, {him}));
  EXPECT_FALSE(judge.add(0.3, Vec3(0.8, 0, 0), 2, Vec3::Zero(), her, {Vec3(0.6, 0, 0.9)})) << "within 1 m of her: hers";
  EXPECT_EQ(judge.figures().identity_switches, 1U);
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


}  // namespace
}  // namespace cinemesh
