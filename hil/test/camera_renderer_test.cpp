// The camera renderer: projection of known points, and what the pixels show.

#include "cinemesh/hil/camera_renderer.hpp"

#include <gtest/gtest.h>

namespace cinemesh::hil {
namespace {

bool is(const cv::Mat& image, int u, int v, const cv::Scalar& colour, double tolerance = 1.0) {
  const cv::Vec3b& p = image.at<cv::Vec3b>(v, u);
  return std::abs(p[0] - colour[0]) <= tolerance && std::abs(p[1] - colour[1]) <= tolerance &&
         std::abs(p[2] - colour[2]) <= tolerance;
}

TEST(Projection, KnownPointsLandOnTheExpectedPixels) {
  const CameraModel model;
  const CameraPose pose{Vec3(0, 0, 2), 0.0, 0.0, 0.0};  // at 2 m facing +x, level
  const auto centre = project(model, pose, Vec3(10, 0, 2));
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x, 428.0, 1e-9);
  EXPECT_NEAR(centre->y, 240.0, 1e-9);
  // 1 m to the left (+y) at 10 m: fx * 0.1 left of centre; 1 m up: fy * 0.1 above.
  const auto left_up = project(model, pose, Vec3(10, 1, 3));
  ASSERT_TRUE(left_up);
  EXPECT_NEAR(left_up->x, 428.0 - model.fx() * 0.1, 1e-9);
  EXPECT_NEAR(left_up->y, 240.0 - model.fy() * 0.1, 1e-9);
  EXPECT_NEAR(model.fx(), 537.0, 1e-9);  // the Bebop 2 stream's intrinsics
  EXPECT_NEAR(model.fy(), 527.0, 1e-9);
  // The image edge is the half field of view.
  const auto edge = project(model, pose, Vec3(10, -10 * std::tan(model.horizontal_fov / 2.0), 2));
  EXPECT_NEAR(edge->x, 856.0, 1e-9);
  EXPECT_FALSE(project(model, pose, Vec3(-1, 0, 2))) << "behind";
  EXPECT_FALSE(in_view(model, pose, Vec3(10, 10, 2))) << "outside the 77 degree field";
}

TEST(Projection, GimbalTiltAndPanMoveTheView) {
  const CameraModel model;
  // Tilted 30 degrees down, a point 30 degrees below the horizon is at the centre.
  const CameraPose down{Vec3(0, 0, 5), 0.0, deg_to_rad(-30.0), 0.0};
  const auto p = project(model, down, Vec3(10, 0, 5 - 10 * std::tan(deg_to_rad(30.0))));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, model.width / 2.0, 1e-6);
  EXPECT_NEAR(p->y, model.height / 2.0, 1e-6);
  // Facing north (yaw 90 deg) and panned 90 deg right: looking east.
  const CameraPose panned{Vec3(0, 0, 2), deg_to_rad(90.0), 0.0, deg_to_rad(90.0)};
  const auto q = project(model, panned, Vec3(10, 0, 2));
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->x, model.width / 2.0, 1e-6);
}

TEST(CameraRenderer, SkyGroundActorAndDepthOrder) {
  const CameraModel model;
  // A grey box 20 m ahead, 4 m wide, 6 m tall; the actor 10 m ahead, in front of it.
  const std::vector<Obstacle> world{Obstacle{"box", {OrientedBox{Vec3(20, 0, 3), Vec3(0.5, 2, 3), 0.0}}, 1.0}};
  const CameraRenderer renderer(model, world);
  const CameraPose pose{Vec3(0, 0, 1.5), 0.0, 0.0, 0.0};
  DynamicScene scene;
  scene.actor.feet = Vec3(10, 0, 0);
  cv::Mat image;
  renderer.render(pose, scene, image);
  ASSERT_EQ(image.cols, 856);
  ASSERT_EQ(image.rows, 480);
  EXPECT_TRUE(is(image, 5, 5, palette::kSky)) << "top-left is sky";
  // Straight down below the horizon, far from the box: ground (or a grid line).
  const cv::Vec3b ground = image.at<cv::Vec3b>(470, 5);
  EXPECT_GT(ground[1], ground[0]) << "ground is green";
  // Beside the actor but on the box: grey.
  const auto box = project(model, pose, Vec3(19.5, 1.5, 3.0));
  const cv::Vec3b b = image.at<cv::Vec3b>(static_cast<int>(box->y), static_cast<int>(box->x));
  EXPECT_NEAR(b[0], b[1], 15) << "grey: channels alike";
  EXPECT_GT(b[0], 70);

  // She covers her box and nothing else: the frame against one with her behind the camera.
  DynamicScene nobody = scene;
  nobody.actor.feet = Vec3(-10, 0, 0);
  cv::Mat empty, changed;
  renderer.render(pose, nobody, empty);
  cv::inRange(image - empty + (empty - image), cv::Scalar::all(1), cv::Scalar::all(255), changed);
  const auto her = person_box(model, CameraFrame(pose), scene.actor);
  ASSERT_TRUE(her.has_value());
  const cv::Rect inside = cv::Rect(*her) & cv::Rect(0, 0, image.cols, image.rows);
  EXPECT_GT(cv::countNonZero(changed(inside)), inside.area() / 4) << "she fills her box";
  EXPECT_EQ(cv::countNonZero(changed) - cv::countNonZero(changed(cv::Rect(*her + cv::Size2d(4, 4) - cv::Point2d(2, 2)) &
                                                                   cv::Rect(0, 0, image.cols, image.rows))),
            0)
      << "and nothing outside it (but her anti-aliased edge)";
  EXPECT_GT(her->height, 2.0 * her->width) << "an upright person";

  // Move the actor behind the box: she disappears from the image.
  scene.actor.feet = Vec3(30, 0, 0);
  renderer.render(pose, scene, image);
  EXPECT_EQ(cv::norm(image, empty, cv::NORM_INF), 0.0) << "hidden behind the box";
}

TEST(CameraRenderer, OtherDronesAppearAndAnEmptyViewIsSkyAndGround) {
  const CameraRenderer renderer(CameraModel{}, {});
  const CameraPose pose{Vec3(0, 0, 3), 0.0, 0.0, 0.0};
  DynamicScene scene;
  scene.actor.feet = Vec3(-10, 0, 0);  // behind the camera
  scene.drones.emplace_back(5, 0, 3);
  cv::Mat image;
  renderer.render(pose, scene, image);
  EXPECT_TRUE(is(image, 428, 240, palette::kDrone, 40.0)) << "the drone 5 m ahead at the centre";
  scene.drones.clear();
  renderer.render(pose, scene, image);
  EXPECT_TRUE(is(image, 320, 100, palette::kSky));
}

}  // namespace
}  // namespace cinemesh::hil
