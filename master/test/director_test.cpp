// The director's rules on synthetic score streams: shot lengths, the live camera's
// decay and an idle camera's recovery, forced cuts, and the quality score itself.

#include "cinemesh/master/director.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace cinemesh {
namespace {

constexpr double kClear = std::numeric_limits<double>::infinity();  // no drone foreseen in the frame

/// Runs @p director at 10 Hz from 0 to @p end over views(t); returns the shots.
std::vector<Cut> direct(Director& director, double end, const std::function<std::vector<CameraView>(double)>& views) {
  for (int k = 0; k * 0.1 <= end + 1e-9; ++k) director.update(k * 0.1, views(k * 0.1));
  return director.finish(end);
}

TEST(Director, EveryShotLastsBetweenThreeAndEightSeconds) {
  Director director;
  const auto cuts = direct(director, 60.0, [](double) {
    return std::vector<CameraView>{{0, 0.8, true}, {1, 0.8, true}, {2, 0.8, true}};
  });
  ASSERT_GE(cuts.size(), 8U);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {  // the last one ends with the film
    EXPECT_GE(cuts[i].end_s - cuts[i].start_s, 3.0 - 1e-9) << i;
    EXPECT_LE(cuts[i].end_s - cuts[i].start_s, 8.0 + 1e-9) << i;
    EXPECT_NE(cuts[i].camera, cuts[i + 1].camera);
    EXPECT_DOUBLE_EQ(cuts[i].end_s, cuts[i + 1].start_s) << "no gap in the film";
  }
  EXPECT_DOUBLE_EQ(cuts.front().start_s, 0.0);
  EXPECT_DOUBLE_EQ(cuts.back().end_s, 60.0);
}

TEST(Director, ABetterCameraWaitsForTheMinimumShot) {
  Director director;
  const auto cuts = direct(director, 5.0, [](double t) {
    return std::vector<CameraView>{{0, 0.5, true}, {1, 1.0, t >= 1.0}};
  });
  ASSERT_EQ(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_NEAR(cuts[0].end_s, 3.0, 1e-9);
  EXPECT_EQ(cuts[1].camera, 1);
  EXPECT_DOUBLE_EQ(cuts[0].score, 0.5);
}

TEST(Director, PassesOverACameraADroneWillFlyIntoBeforeTheShortestShot) {
  // Camera 1 sees her best, but another drone is foreseen in its frame within 1 s;
  // camera 2, nearly as good and clear, gets the shot. Once camera 1 is clear it wins
  // at the next cut.
  Director director;
  const auto cuts = direct(director, 7.0, [](double t) {
    const double drone_in_one = t < 3.0 ? 1.0 : kClear;
    return std::vector<CameraView>{{0, 0.3, true}, {1, 1.0, true, drone_in_one}, {2, 0.8, true}};
  });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 2);
  EXPECT_NEAR(cuts[0].end_s, 3.0, 1e-9);
  EXPECT_EQ(cuts[1].camera, 1);
  // A spoilt camera is still better than none.
  Director alone;
  EXPECT_EQ(alone.update(0.0, {{0, 0.9, true, 0.5}, {1, 0.9, false}}), 0);
}

TEST(Director, APinnedCameraStaysLivePastTheLongestShotUntilReleased) {
  Director director;
  const auto views = [](double) { return std::vector<CameraView>{{0, 1.0, true}, {1, 0.2, true}, {2, 0.9, true}}; };
  for (int k = 0; k <= 10; ++k) director.update(k * 0.1, views(k * 0.1));  // camera 0 live, 1 s in
  director.pin(1);
  for (int k = 11; k <= 200; ++k) EXPECT_EQ(director.update(k * 0.1, views(k * 0.1)), 1) << "at " << k * 0.1 << " s";
  director.pin(std::nullopt);
  for (int k = 201; k <= 300; ++k) director.update(k * 0.1, views(k * 0.1));
  const std::vector<Cut> cuts = director.finish(30.0);
  ASSERT_GE(cuts.size(), 3U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_NEAR(cuts[0].end_s, 1.1, 1e-9) << "the pin cut the first shot short";
  EXPECT_TRUE(cuts[0].forced());
  EXPECT_EQ(cuts[0].ended_by, CutReason::Pinned);
  EXPECT_FALSE(cuts[0].pinned);
  EXPECT_EQ(cuts[1].camera, 1);
  EXPECT_TRUE(cuts[1].pinned);
  EXPECT_NEAR(cuts[1].end_s, 20.1, 1e-9) << "past max_shot_s while pinned; released, the rules cut it at once";
  EXPECT_FALSE(cuts[2].pinned);
  EXPECT_NE(cuts[2].camera, 1);
}

TEST(Director, APinnedCameraThatIsNotInTheViewsChangesNothing) {
  Director director;
  director.pin(5);
  EXPECT_EQ(director.update(0.0, {{0, 1.0, true}}), 0);
}

TEST(Director, LosingTheActorForcesACutAtOnce) {
  Director director;
  const auto cuts = direct(director, 6.0, [](double t) {
    return std::vector<CameraView>{{0, 1.0, t < 1.5}, {1, 0.4, true}};
  });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_NEAR(cuts[0].end_s, 1.5, 1e-9);
  EXPECT_TRUE(cuts[0].forced());
  EXPECT_EQ(cuts[0].ended_by, CutReason::LostActor);
  EXPECT_EQ(cuts[1].camera, 1);
  EXPECT_FALSE(cuts[1].forced());
}

TEST(Director, ADroneComingIntoTheLiveShotForcesACutToAClearCamera) {
  Director director;
  // Camera 0 is best until a drone flies into its frame at 1.2 s; camera 1 has a drone in
  // it from the start, camera 2 is clear and weaker.
  const auto cuts = direct(director, 6.0, [](double t) {
    const bool spoilt = t >= 1.2 - 1e-9;
    return std::vector<CameraView>{{0, spoilt ? 0.25 : 1.0, true, spoilt ? 0.0 : kClear}, {1, 0.3, true, 0.0}, {2, 0.2, true}};
  });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_NEAR(cuts[0].end_s, 1.2, 1e-9) << "cut at once, long before the 3 s minimum";
  EXPECT_EQ(cuts[0].ended_by, CutReason::DroneInShot);
  EXPECT_TRUE(cuts[0].forced());
  EXPECT_EQ(cuts[1].camera, 2) << "to the clear camera, not the one with a drone in it";
  EXPECT_STREQ(to_string(CutReason::DroneInShot), "drone-in-shot");
}

TEST(Director, ADroneInTheLiveShotIsKeptWhenNoOtherCameraIsClear) {
  Director director;
  const auto cuts = direct(director, 2.5, [](double t) {
    const double in_shot = t >= 1.0 ? 0.0 : kClear;
    return std::vector<CameraView>{{0, 1.0, true, in_shot}, {1, 0.3, true, 0.0}};
  });
  ASSERT_EQ(cuts.size(), 1U) << "no clear camera to cut to: the live one stays, as before the minimum";
  EXPECT_EQ(cuts[0].camera, 0);
}

TEST(Director, TheFilmOpensOnACameraClearOfOtherDronesIfOneComesSoon) {
  // The team at its start: every camera sees another drone until camera 1's clears at 0.8 s.
  Director director;
  const auto cuts = direct(director, 5.0, [](double t) {
    return std::vector<CameraView>{{0, 0.3, true, 0.0}, {1, 0.2, true, t >= 0.8 - 1e-9 ? kClear : 0.0}};
  });
  ASSERT_FALSE(cuts.empty());
  EXPECT_NEAR(cuts[0].start_s, 0.8, 1e-9) << "waited for the clear camera";
  EXPECT_EQ(cuts[0].camera, 1);
  // None clears: the best camera opens the film after the wait.
  Director waiting;
  const auto late = direct(waiting, 5.0, [](double) { return std::vector<CameraView>{{0, 0.3, true, 0.0}, {1, 0.2, true, 0.0}}; });
  ASSERT_FALSE(late.empty());
  EXPECT_NEAR(late[0].start_s, kOpeningWaitS, 1e-9);
  EXPECT_EQ(late[0].camera, 0);
}

TEST(Director, StaysOnTheOnlyCameraThatSeesTheActor) {
  Director director;
  const auto cuts = direct(director, 20.0, [](double) {
    return std::vector<CameraView>{{0, 0.3, true}, {1, 0.0, false}};
  });
  ASSERT_EQ(cuts.size(), 1U) << "no camera to cut to";
  EXPECT_EQ(cuts[0].camera, 0);
  Director nobody;
  EXPECT_FALSE(nobody.update(0.0, {{0, 0.9, false}}).has_value()) << "no live camera before anyone sees the actor";
}

TEST(Director, TheLiveScoreDecaysExponentiallyUntilAnotherIsBetter) {
  // Live 1.0 against 0.6, any gain enough: 1.0 * exp(-t / 10) falls below 0.6 at t = 10 ln(1 / 0.6) = 5.11 s.
  Director director(DirectorConfig{3.0, 8.0, 10.0, 2.0, 0.0, 0.5});
  const auto cuts = direct(director, 12.0, [](double) {
    return std::vector<CameraView>{{0, 1.0, true}, {1, 0.6, true}};
  });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_NEAR(cuts[0].end_s, 10.0 * std::log(1.0 / 0.6), 0.1);
  // Camera 0 recovered while camera 1 was live and decaying: back to it after the shortest shot.
  ASSERT_GE(cuts.size(), 3U);
  EXPECT_EQ(cuts[2].camera, 0);
  EXPECT_NEAR(cuts[1].end_s - cuts[1].start_s, 3.0, 0.1 + 1e-9);
}

TEST(Director, ShotQualityWeighsTheActorOtherDronesAndThePrior) {
  EXPECT_DOUBLE_EQ(shot_quality(1.0, 0.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(shot_quality(0.0, 0.0, 0.0), 0.0) << "no actor, no shot";
  EXPECT_NEAR(shot_quality(1.0, 0.015, 0.0), 0.075, 1e-12) << "a drone over 1.5 % of the frame";
  EXPECT_NEAR(shot_quality(1.0, 0.0001, 0.0), 0.3 / 1.02, 1e-12) << "a speck of a drone";
  EXPECT_DOUBLE_EQ(shot_quality(1.0, 0.0, 1.0), 0.5) << "the worst angle halves it";
  EXPECT_DOUBLE_EQ(shot_quality(0.5, 0.0, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(shot_quality(NAN, 0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(shot_quality(2.0, -1.0, -3.0), 1.0) << "clamped to [0, 1]";
}

TEST(Director, ACutGoesToACameraBringingANewShotType) {
  // Live camera 0 and camera 1 show her front, camera 2 her back, worse. The live shot
  // decays until camera 1 weighs clearly more; the cut then goes to camera 2, its new type
  // doubling its 0.6 past camera 1's 0.9. Not weighing the type, it goes to camera 1.
  const ShotType front{ShotDistance::Medium, ShotAngle::Front}, back{ShotDistance::Medium, ShotAngle::Back};
  const auto views = [&](double) {
    return std::vector<CameraView>{{0, 1.0, true, kClear, front}, {1, 0.9, true, kClear, front}, {2, 0.6, true, kClear, back}};
  };
  const double decayed = 15.0 * std::log(1.5 / 0.9);  // 1.0 exp(-t / 15) = 0.9 / 1.5
  DirectorConfig new_types;
  new_types.new_type = 1.0;
  Director weighing(new_types);
  const auto cuts = direct(weighing, 12.0, views);
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_EQ(cuts[1].camera, 2);
  EXPECT_EQ(cuts[0].ended_by, CutReason::Better);
  EXPECT_NEAR(cuts[0].end_s, decayed, 0.1 + 1e-9) << "a new type brings no cut sooner";
  Director paper;  // the type not weighed: the default
  const auto plain = direct(paper, 12.0, views);
  ASSERT_GE(plain.size(), 2U);
  EXPECT_EQ(plain[1].camera, 1);
  EXPECT_NEAR(plain[0].end_s, decayed, 0.1 + 1e-9);
}

TEST(Director, AShotTypeIsNewAgainOnlyAfterTheWindow) {
  // As above: camera 2's back view wins once by being new. Within a 60 s window it is
  // not new again, so the front cameras take turns; with a 5 s window it comes back.
  const ShotType front{ShotDistance::Medium, ShotAngle::Front}, back{ShotDistance::Medium, ShotAngle::Back};
  const auto views = [&](double) {
    return std::vector<CameraView>{{0, 1.0, true, kClear, front}, {1, 0.9, true, kClear, front}, {2, 0.6, true, kClear, back}};
  };
  const auto shots_of_two = [&](double window) {
    DirectorConfig rules;
    rules.new_type = 1.0;
    rules.new_type_window_s = window;
    Director director(rules);
    const auto cuts = direct(director, 40.0, views);
    return std::count_if(cuts.begin(), cuts.end(), [](const Cut& c) { return c.camera == 2; });
  };
  EXPECT_EQ(shots_of_two(60.0), 1);
  EXPECT_GE(shots_of_two(5.0), 2);
}

TEST(Director, RefusesImpossibleRules) {
  EXPECT_THROW(Director(DirectorConfig{5.0, 3.0, 4.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Director(DirectorConfig{0.0, 3.0, 4.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Director(DirectorConfig{3.0, 8.0, 0.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Director(DirectorConfig{3.0, 8.0, 15.0, 2.0, 0.5, 0.5, -1.0}), std::invalid_argument);
  Director director;
  EXPECT_THROW(director.update(0.0, {{-1, 0.5, true}}), std::invalid_argument);
}

TEST(Director, EveryShotSaysWhyItEnded) {
  Director director;  // shots of 3-8 s
  // Camera 0 is best until 10 s, then camera 1 is; camera 2 sees her, best, from 15 s to 20 s.
  const auto cuts = direct(director, 40.0, [](double t) {
    const bool third = t >= 15.0 && t < 20.0;
    return std::vector<CameraView>{{0, t < 10.0 ? 0.9 : 0.1, true}, {1, t < 10.0 ? 0.1 : 0.5, true}, {2, third ? 1.0 : 0.0, third}};
  });
  ASSERT_GE(cuts.size(), 3U);
  for (const Cut& c : cuts) {
    EXPECT_NE(c.ended_by, CutReason::None) << "a shot at " << c.start_s << " s";
    EXPECT_TRUE(c.forced() || c.end_s - c.start_s <= 8.0 + 1e-9 || &c == &cuts.back());
  }
  EXPECT_EQ(cuts.back().ended_by, CutReason::End);
  const bool lost = std::any_of(cuts.begin(), cuts.end(), [](const Cut& c) { return c.ended_by == CutReason::LostActor; });
  const bool longest = std::any_of(cuts.begin(), cuts.end(), [](const Cut& c) { return c.ended_by == CutReason::LongestShot; });
  EXPECT_TRUE(lost) << "camera 2 lost her while live";
  EXPECT_TRUE(longest) << "camera 0 was best for 10 s";
  for (int k = 0; k <= static_cast<int>(CutReason::DroneInShot); ++k) {
    ASSERT_TRUE(cut_reason(k).has_value());
    EXPECT_EQ(static_cast<int>(*cut_reason(k)), k);
  }
  EXPECT_FALSE(cut_reason(8).has_value());
  EXPECT_FALSE(cut_reason(-1).has_value());
  EXPECT_STREQ(to_string(CutReason::LongestShot), "longest-shot");
}

TEST(Director, TellsEachCutOnceAsItHappens) {
  Director director;
  EXPECT_FALSE(director.update(0.0, {{0, 0.9, false}}).has_value());
  EXPECT_FALSE(director.take_cut().has_value()) << "no camera sees her: no cut";
  director.update(0.1, {{0, 0.9, true}, {1, 0.5, true}});
  std::optional<CutEvent> first = director.take_cut();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->camera, 0);
  EXPECT_DOUBLE_EQ(first->t, 0.1);
  EXPECT_DOUBLE_EQ(first->score, 0.9);
  EXPECT_EQ(first->ended_by, CutReason::None);
  EXPECT_FALSE(director.take_cut().has_value()) << "told once";
  director.update(0.2, {{0, 0.9, true}, {1, 0.5, true}});
  EXPECT_FALSE(director.take_cut().has_value()) << "no cut on this update";
  director.update(0.3, {{0, 0.8, false}, {1, 0.5, true}});
  const std::optional<CutEvent> lost = director.take_cut();
  ASSERT_TRUE(lost.has_value());
  EXPECT_EQ(lost->camera, 1);
  EXPECT_EQ(lost->ended_by, CutReason::LostActor);
  EXPECT_NEAR(lost->ended_score, 0.9, 1e-9) << "the mean quality of camera 0's shot";
  director.finish(1.0);
  const std::optional<CutEvent> end = director.take_cut();
  ASSERT_TRUE(end.has_value());
  EXPECT_FALSE(end->camera.has_value()) << "the film is over";
  EXPECT_EQ(end->ended_by, CutReason::End);
}

TEST(Director, AShotThatStaysBestIsHeldPastTheMinimum) {
  Director director;  // shots of 3-8 s, a live camera's weight decaying over 15 s
  const auto cuts = direct(director, 30.0, [](double) { return std::vector<CameraView>{{0, 0.9, true}, {1, 0.7, true}}; });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_GT(cuts[0].end_s - cuts[0].start_s, 5.0) << "camera 1 is not clearly better: camera 0 holds";
  EXPECT_NE(cuts[0].ended_by, CutReason::Degraded);
  for (const Cut& c : cuts) EXPECT_LE(c.end_s - c.start_s, 8.0 + 1e-9);
}

TEST(Director, ADegradedShotIsCutAtOnceAfterTheMinimum) {
  Director director;
  // Camera 0's shot falls from 0.9 to 0.4 at 1 s; camera 1 holds 0.42: not clearly better
  // than camera 0 now, but better than a shot that has lost half its worth.
  const auto cuts = direct(director, 10.0, [](double t) {
    return std::vector<CameraView>{{0, t < 1.0 ? 0.9 : 0.4, true}, {1, 0.42, true}};
  });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_NEAR(cuts[0].end_s, 3.0, 1e-9) << "at the least length, not later";
  EXPECT_EQ(cuts[0].ended_by, CutReason::Degraded);
  EXPECT_FALSE(cuts[0].forced()) << "the rules held: a degraded shot is no forced cut";
}

TEST(Director, OnlyAClearlyBetterCameraEndsAGoodShotEarly) {
  DirectorConfig rules;
  rules.decay_s = 600.0;  // no decay: the scores alone
  Director director(rules);
  // Camera 1 is 40 % better than live camera 0 from 0.5 s: not enough; from 5 s 60 %: enough.
  const auto cuts = direct(director, 12.0, [](double t) {
    return std::vector<CameraView>{{0, 0.5, true}, {1, t < 0.5 ? 0.1 : (t < 5.0 ? 0.7 : 0.8), true}};
  });
  ASSERT_GE(cuts.size(), 2U);
  EXPECT_EQ(cuts[0].camera, 0);
  EXPECT_NEAR(cuts[0].end_s, 5.0, 1e-9);
  EXPECT_EQ(cuts[0].ended_by, CutReason::Better);
}

}  // namespace
}  // namespace cinemesh
