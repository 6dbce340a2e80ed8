// A drone's view of its own frame, as it sends it to the director: her, the angle, the
// other drones in the frame now and those foreseen to fly into it.

#include "cinemesh/onboard/shot_view.hpp"

#include "test_obstacles.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cinemesh {
namespace {

/// A camera 8 m east of her, looking at her; she walks east (towards it) at 1 m/s.
ShotViewInputs facing_her() {
  ShotViewInputs in;
  in.camera = 2;
  in.t = 10.0;
  const Vec3 her(0, 0, 0.9);
  in.pose = aimed_at(Vec3(8, 0, 2), her);
  in.own = Trajectory(10.0, 1.0, {Vec3(8, 0, 2)});
  in.actor = Trajectory(10.0, 1.0, {her, her + Vec3(1, 0, 0), her + Vec3(2, 0, 0), her + Vec3(3, 0, 0), her + Vec3(4, 0, 0)});
  in.actor_seen = 0.9;
  return in;
}

TEST(ShotView, HerFromTheFrontScoresBestAndUnseenScoresNothing) {
  const ShotViewInputs front = facing_her();
  const CameraView view = shot_view(front);
  EXPECT_EQ(view.camera, 2);
  EXPECT_TRUE(view.sees_actor);
  EXPECT_NEAR(view.quality, 0.9, 1e-9) << "seen from her front, no drone in the frame";
  EXPECT_TRUE(std::isinf(view.clear_ahead_s));
  ShotViewInputs behind = front;
  behind.actor = Trajectory(10.0, 1.0, {Vec3(0, 0, 0.9), Vec3(-1, 0, 0.9)});  // walking away from the camera
  EXPECT_NEAR(shot_view(behind).quality, 0.45, 1e-9) << "from behind: the prior halves it";
  ShotViewInputs standing = front;
  standing.actor = Trajectory(10.0, 1.0, {Vec3(0, 0, 0.9)});
  EXPECT_NEAR(shot_view(standing).quality, 0.675, 1e-9) << "no front to prefer";
  ShotViewInputs unseen = front;
  unseen.actor_seen.reset();
  EXPECT_FALSE(shot_view(unseen).sees_actor);
  EXPECT_DOUBLE_EQ(shot_view(unseen).quality, 0.0);
}

TEST(ShotView, APillarBetweenTheCameraAndHerMiddleHidesHerWhateverTheDetectorSays) {
  // The detector may find her legs and head beside a pillar; the shot still does not show her.
  const SignedDistanceField pillar(rasterize({testing::box(Vec3(4, 0, 1.5), Vec3(0.4, 0.4, 3.0))}, {Vec3(-2, -4, 0), Vec3(10, 4, 4)}, 0.2));
  ShotViewInputs in = facing_her();
  in.world = &pillar;
  EXPECT_TRUE(hidden_by_world(in));
  const CameraView hidden = shot_view(in);
  EXPECT_FALSE(hidden.sees_actor);
  EXPECT_DOUBLE_EQ(hidden.quality, 0.0);
  const SignedDistanceField beside(rasterize({testing::box(Vec3(4, 2, 1.5), Vec3(0.4, 0.4, 3.0))}, {Vec3(-2, -4, 0), Vec3(10, 4, 4)}, 0.2));
  in.world = &beside;
  EXPECT_FALSE(hidden_by_world(in));
  EXPECT_TRUE(shot_view(in).sees_actor);
  EXPECT_NEAR(shot_view(in).quality, 0.9, 1e-9);
  in.world = &pillar;
  in.actor.reset();
  EXPECT_FALSE(hidden_by_world(in)) << "no forecast: nothing to judge by";
}

TEST(ShotView, AnotherDroneInTheFrameSpoilsItNowAndItsNearnessCounts) {
  ShotViewInputs in = facing_her();
  in.others = {Trajectory(10.0, 1.0, {Vec3(3, 0.5, 1.5)})};  // between her and the camera
  EXPECT_GT(other_drones_share(in), 0.0);
  const CameraView spoilt = shot_view(in);
  EXPECT_LT(spoilt.quality, 0.3 * 0.9) << "even a speck costs 70 %";
  EXPECT_DOUBLE_EQ(spoilt.clear_ahead_s, 0.0);
  ShotViewInputs nearer = in;
  nearer.others = {Trajectory(10.0, 1.0, {Vec3(6, 0.3, 1.8)})};
  EXPECT_GT(other_drones_share(nearer), other_drones_share(in)) << "nearer covers more";
  ShotViewInputs behind_camera = in;
  behind_camera.others = {Trajectory(10.0, 1.0, {Vec3(12, 0, 2)})};
  EXPECT_DOUBLE_EQ(other_drones_share(behind_camera), 0.0) << "out of the frame";
  ShotViewInputs far = in;
  far.visible_range = 2.0;
  EXPECT_DOUBLE_EQ(other_drones_share(far), 0.0) << "beyond the visible range: a speck";
}

TEST(ShotView, ForeseesADroneFlyingIntoTheFrame) {
  ShotViewInputs in = facing_her();
  // A drone 10 m to the side of her, flying across the frame's line at 5 m/s: in it after about 2 s.
  in.others = {Trajectory(10.0, 1.0, {Vec3(3, 10, 1.5), Vec3(3, 5, 1.5), Vec3(3, 0, 1.5), Vec3(3, -5, 1.5)})};
  EXPECT_DOUBLE_EQ(other_drones_share(in), 0.0) << "not in the frame now";
  const double clear = foreseen_clear_s(in);
  EXPECT_GT(clear, 0.5);
  EXPECT_LE(clear, 2.0 + 1e-9);
  in.others = {Trajectory(10.0, 1.0, {Vec3(-3, 10, 1.5), Vec3(-3, 20, 1.5)})};  // flying away behind her
  EXPECT_TRUE(std::isinf(foreseen_clear_s(in)));
}

TEST(ShotView, ADroneJustOutsideTheFramesEdgeIsNotClear) {
  // Its middle a little beyond the right edge, 5 m ahead: its body, or its real position
  // beside where the trajectory has it, may be in the image.
  ShotViewInputs in = facing_her();
  const CameraFrame frame(in.pose);
  const auto beside_edge = [&](double beyond) {
    const double edge = in.model.width / 2.0 / in.model.fx();
    return frame.origin + 5.0 * (frame.forward + edge * frame.right) + beyond * frame.right;
  };
  in.others = {Trajectory(10.0, 1.0, {beside_edge(0.2)})};
  EXPECT_DOUBLE_EQ(other_drones_share(in), 0.0) << "its middle is not in the frame";
  EXPECT_DOUBLE_EQ(foreseen_clear_s(in), 0.0);
  in.others = {Trajectory(10.0, 1.0, {beside_edge(1.5)})};
  EXPECT_TRUE(std::isinf(foreseen_clear_s(in))) << "well clear of the edge";
}

TEST(ShotView, NamesTheShotTypeByHerShareOfTheFrameAndTheAngle) {
  const CameraModel model;  // 49 deg tall: she (1.7 m) fills half of it from 3.7 m, a quarter from 7.5 m
  const Vec3 her(0, 0, 0.9);
  const auto type = [&](const Vec3& camera, std::optional<double> heading) {
    return to_string(shot_type_of(model.vertical_fov, camera, her, 1.7, heading));
  };
  EXPECT_EQ(type(Vec3(1.5, 0, 1.2), 0.0), "close-front") << "she walks east, towards the camera";
  EXPECT_EQ(type(Vec3(-5, 0, 1.5), 0.0), "medium-back");
  EXPECT_EQ(type(Vec3(0, 8, 2), 0.0), "wide-side");
  EXPECT_EQ(type(Vec3(3, 0, 4), 0.0), "medium-high") << "from 45 degrees above her on";
  EXPECT_EQ(type(Vec3(-8, 0, 2), std::nullopt), "wide-side") << "no heading: no front";
  ShotViewInputs in = facing_her();
  ASSERT_TRUE(shot_view(in).type.has_value());
  EXPECT_EQ(to_string(*shot_view(in).type), "wide-front") << "8 m in front of her as she walks to the camera";
  in.actor.reset();
  EXPECT_FALSE(shot_view(in).type.has_value()) << "she is not known";
}

}  // namespace
}  // namespace cinemesh
