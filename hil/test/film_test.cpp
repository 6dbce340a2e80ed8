// The film: rendered frames of two cameras, one losing the actor, cut by the
// director into the videos, the contact sheet and cuts.csv.

#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/hil/film.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace cinemesh::hil {
namespace {

TEST(Film, CutsTheCamerasIntoVideosASheetAndACsv) {
  const auto dir = std::filesystem::temp_directory_path() / ("cinemesh_film_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const CameraRenderer renderer(CameraModel{}, {});
  PersonTracker front_people(DetectorSpec{}), side_people(DetectorSpec{});
  DynamicScene scene;
  const Vec3 middle = scene.actor.feet + Vec3(0, 0, scene.actor.height / 2.0);
  const CameraModel model;
  Film film(dir, 2, 10.0, cv::Size(model.width, model.height));
  // Camera 0 films her from the front until it turns away at 12 s; camera 1 from the side.
  std::vector<cv::Mat> frames(2);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    const CameraPose front{Vec3(8, 0, 2), t < 12.0 ? std::numbers::pi : 0.0, -0.1, 0.0};
    const CameraPose side{Vec3(0, 8, 2), -std::numbers::pi / 2, -0.1, 0.0};
    renderer.render(front, scene, frames[0]);
    renderer.render(side, scene, frames[1]);
    front_people.update(frames[0], expected_person_box(model, front, middle, scene.actor.height));
    side_people.update(frames[1], expected_person_box(model, side, middle, scene.actor.height));
    const std::vector<CameraView> views{view_from_frame(0, frames[0], front_people.target(), 1.0),
                                        view_from_frame(1, frames[1], side_people.target(), 0.0)};
    film.add(t, frames, views, {{views[0].sees_actor, false}, {true, false}});
  }
  const FilmFigures figures = film.finish(20.0);
  ASSERT_GE(figures.cuts.size(), 3U);
  EXPECT_EQ(figures.cuts.front().camera, 0) << "the front view scores best";
  for (const Cut& c : figures.cuts) {
    if (c.forced || &c == &figures.cuts.back()) continue;
    EXPECT_GE(c.end_s - c.start_s, 3.0 - 1e-9);
    EXPECT_LE(c.end_s - c.start_s, 8.0 + 1e-9);
  }
  EXPECT_EQ(figures.shots_off_length, 0);
  EXPECT_EQ(figures.forced_cuts, static_cast<int>(std::count_if(figures.cuts.begin(), figures.cuts.end(),
                                                                [](const Cut& c) { return c.forced; })));
  EXPECT_EQ(figures.cuts.back().camera, 1) << "camera 0 lost her at 12 s";
  EXPECT_DOUBLE_EQ(figures.live_actor_visible_pct, 100.0);
  for (const char* file : {"live_cut.mp4", "cameras.mp4", "shots.png", "cuts.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  std::ifstream csv(dir / "cuts.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "start_s,end_s,camera,score");
  cv::VideoCapture live((dir / "live_cut.mp4").string());
  ASSERT_TRUE(live.isOpened());
  // Live from the second frame on: a camera's track of her counts from its second hit.
  EXPECT_EQ(static_cast<int>(live.get(cv::CAP_PROP_FRAME_COUNT)), 200);
  EXPECT_EQ(static_cast<int>(live.get(cv::CAP_PROP_FRAME_WIDTH)), model.width);
  const cv::Mat sheet = cv::imread((dir / "shots.png").string());
  EXPECT_EQ(sheet.cols, 4 * model.width / 2) << "four shots a row at half size";
  std::filesystem::remove_all(dir);
}

TEST(Film, ScoresAFrameByTheActorOtherDronesAndTheAngle) {
  const CameraRenderer renderer(CameraModel{}, {});
  DynamicScene scene;
  cv::Mat frame;
  const CameraPose pose{Vec3(8, 0, 2), std::numbers::pi, -0.1, 0.0};
  renderer.render(pose, scene, frame);
  TrackedPerson her;  // as the camera's tracker found her in this frame
  her.box = cv::Rect2d(410, 180, 40, 120);
  her.score = 0.8;
  her.hits = 5;
  const CameraView front = view_from_frame(3, frame, her, 1.0);
  EXPECT_EQ(front.camera, 3);
  EXPECT_TRUE(front.sees_actor);
  EXPECT_GT(front.quality, 0.5);
  EXPECT_LT(view_from_frame(3, frame, her, -1.0).quality, front.quality) << "from behind";
  TrackedPerson lost = her;
  lost.misses = 1;
  EXPECT_FALSE(view_from_frame(3, frame, lost, 1.0).sees_actor) << "not found in this very frame";
  EXPECT_FALSE(view_from_frame(3, frame, std::nullopt, 1.0).sees_actor);
  scene.drones = {Vec3(6.5, 0.3, 2.0)};  // a drone just in front of the camera
  renderer.render(pose, scene, frame);
  EXPECT_LT(view_from_frame(3, frame, her, 1.0).quality, 0.5 * front.quality) << "another drone in the shot";
  EXPECT_FALSE(view_from_frame(3, cv::Mat(), her, 1.0).sees_actor);
}

}  // namespace
}  // namespace cinemesh::hil
