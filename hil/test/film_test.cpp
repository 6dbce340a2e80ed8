// The film: the stack director's cuts applied to two cameras' frames, into the videos,
// the contact sheet and cuts.csv, judged against the truth of each live frame.

#include "cinemesh/hil/film.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "scratch.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace cinemesh::hil {
namespace {

const cv::Size kFrame(856, 480);

/// Two cameras' frames: camera 0 grey, camera 1 white.
std::vector<cv::Mat> two_frames() {
  return {cv::Mat(kFrame, CV_8UC3, cv::Scalar::all(90)), cv::Mat(kFrame, CV_8UC3, cv::Scalar::all(230))};
}

TEST(Film, FollowsTheDirectorsCutsIntoVideosASheetAndACsv) {
  const auto dir = testing::scratch_path("film");
  std::filesystem::create_directories(dir);
  Film film(dir, 2, 10.0, kFrame);
  const std::vector<cv::Mat> frames = two_frames();
  // The director: camera 0 from 0.5 s, camera 1 (better) from 5 s, camera 0 again when 1 lost her at 9 s.
  for (int k = 0; k <= 120; ++k) {
    const double t = 0.1 * k;
    if (k == 5) film.cut({t, 0, 0.8, ShotType{ShotDistance::Wide, ShotAngle::Front}, CutReason::None, 0.0, false});
    if (k == 50) film.cut({t, 1, 0.9, {}, CutReason::Better, 0.75, false});
    if (k == 90) film.cut({t, 0, 0.6, {}, CutReason::LostActor, 0.85, false});
    // The truth: camera 1 shows another drone from 8 s on.
    film.add(t, frames, {{true, false}, {true, t >= 8.0}});
  }
  EXPECT_EQ(film.live(), 0);
  const FilmFigures figures = film.finish(12.0);
  ASSERT_EQ(figures.cuts.size(), 3U);
  EXPECT_EQ(figures.cuts[0].camera, 0);
  EXPECT_NEAR(figures.cuts[0].start_s, 0.5, 1e-9);
  EXPECT_NEAR(figures.cuts[0].end_s, 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(figures.cuts[0].score, 0.75) << "the mean quality the director sent with the next cut";
  EXPECT_EQ(figures.cuts[0].ended_by, CutReason::Better);
  EXPECT_EQ(figures.cuts[1].camera, 1);
  EXPECT_EQ(figures.cuts[1].ended_by, CutReason::LostActor);
  EXPECT_TRUE(figures.cuts[1].forced());
  EXPECT_EQ(figures.cuts[2].ended_by, CutReason::End) << "the shoot's end closes the live shot";
  EXPECT_NEAR(figures.cuts[2].end_s, 12.0, 1e-9);
  EXPECT_EQ(figures.forced_cuts, 1);
  EXPECT_EQ(figures.shots_off_length, 0);
  ASSERT_TRUE(figures.cuts[0].type.has_value());
  EXPECT_EQ(to_string(*figures.cuts[0].type), "wide-front");
  EXPECT_DOUBLE_EQ(figures.shot_types_per_minute, 1.0) << "one shot of a known type in a film shorter than a minute";
  EXPECT_DOUBLE_EQ(figures.live_actor_visible_pct, 100.0);
  // Live frames from 0.5 s: 116; camera 1 live 5.0-8.9 s, a drone in it from 8 s: 10 frames.
  EXPECT_NEAR(figures.live_other_drone_pct, 100.0 * 10.0 / 116.0, 1e-9);
  for (const char* file : {"live_cut.mp4", "cameras.mp4", "shots.png", "cuts.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  std::ifstream csv(dir / "cuts.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "start_s,end_s,camera,score,ended_by,shot_type");
  EXPECT_EQ(first, "0.50,5.00,0,0.750,better,wide-front");
  cv::VideoCapture live((dir / "live_cut.mp4").string());
  ASSERT_TRUE(live.isOpened());
  EXPECT_EQ(static_cast<int>(live.get(cv::CAP_PROP_FRAME_COUNT)), 116);
  EXPECT_EQ(static_cast<int>(live.get(cv::CAP_PROP_FRAME_WIDTH)), kFrame.width);
  cv::Mat shown;
  for (int k = 0; k < 60; ++k) live.read(shown);  // 6.5 s: camera 1's white frame
  EXPECT_GT(cv::mean(shown)[0], 160.0) << "the live cut shows the live camera";
  const cv::Mat sheet = cv::imread((dir / "shots.png").string());
  EXPECT_EQ(sheet.cols, 4 * kFrame.width / 2) << "four shots a row at half size";
  EXPECT_EQ(sheet.rows, kFrame.height / 2) << "three shots: one row";
}

TEST(Film, CountsShotsOffTheRulesButNotForcedOrPinnedOnes) {
  Film film({}, 2, 10.0, kFrame);  // no folder: figures only
  film.cut({0.0, 0, 0.8, {}, CutReason::None, 0.0, false});
  film.cut({1.0, 1, 0.8, {}, CutReason::Better, 0.8, false});     // 1 s: off the 3-8 s rule
  film.cut({2.0, 0, 0.8, {}, CutReason::LostActor, 0.8, false});  // 1 s, forced
  film.cut({12.0, 1, 0.8, {}, CutReason::Better, 0.8, true});     // 10 s, pinned
  film.cut({13.0, 0, 0.8, {}, CutReason::LongestShot, 0.8, false});  // 1 s: off
  const FilmFigures figures = film.finish(14.0);
  ASSERT_EQ(figures.cuts.size(), 5U);
  EXPECT_EQ(figures.shots_off_length, 2);
  EXPECT_EQ(figures.forced_cuts, 1);
  // Lengths 1, 1, 10, 1 (the last, 1 s to the end, left out): mean 3.25, deviation 3.90.
  EXPECT_NEAR(figures.shot_length_cv, std::sqrt((3 * 2.25 * 2.25 + 6.75 * 6.75) / 4.0) / 3.25, 1e-9);
  EXPECT_TRUE(figures.cuts[2].pinned);
}

TEST(Film, RefusesACameraItDoesNotHave) {
  Film film({}, 2, 10.0, kFrame);
  EXPECT_THROW(film.cut({0.0, 2, 0.5, {}, CutReason::None, 0.0, false}), std::invalid_argument);
  EXPECT_THROW(film.add(0.0, {cv::Mat()}, {{}}), std::invalid_argument) << "one frame for two cameras";
  film.cut({0.0, 1, 0.5, {}, CutReason::None, 0.0, false});
  film.cut({1.0, std::nullopt, 0.0, {}, CutReason::End, 0.5, false});
  EXPECT_FALSE(film.live().has_value()) << "the film is over";
  EXPECT_EQ(film.finish(2.0).cuts.size(), 1U);
}

TEST(Film, CountsTheShotTypesOfEveryMinute) {
  Film film({}, 2, 10.0, kFrame);
  const ShotType close{ShotDistance::Close, ShotAngle::Front}, wide{ShotDistance::Wide, ShotAngle::Side},
      high{ShotDistance::Medium, ShotAngle::High};
  // 0-30 s close, 30-60 wide, 60-90 high, 90-120 close: every minute from a cut holds two types.
  film.cut({0.0, 0, 0.8, close, CutReason::None, 0.0, false});
  film.cut({30.0, 1, 0.8, wide, CutReason::Better, 0.8, false});
  film.cut({60.0, 0, 0.8, high, CutReason::Better, 0.8, false});
  film.cut({90.0, 1, 0.8, close, CutReason::Better, 0.8, false});
  EXPECT_DOUBLE_EQ(film.finish(120.0).shot_types_per_minute, 2.0);
}

}  // namespace
}  // namespace cinemesh::hil
