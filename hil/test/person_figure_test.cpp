// The person figure: OpenCV's HOG people detector finds her from a drone's viewpoints,
// where her box says; her box in front of and behind the camera; drawing is deterministic.

#include "cinemesh/hil/person_figure.hpp"

#include "cinemesh/hil/camera_renderer.hpp"  // the renderer's palette, for the backdrop

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

namespace cinemesh::hil {
namespace {

// Where the person sits in a HOG window (64 x 128 px), as fractions of the window: the
// medians over this figure's detections in 1000 views like those below (13 px left and
// right of her, 14 px above, 18 px below: she is 96 px tall in it, as INRIA's people are).
constexpr double kInsetLeft = 0.205, kInsetTop = 0.108, kInsetWidth = 0.59, kInsetHeight = 0.75;
// A search near the box where she is expected: a crop twice her box, scaled so that she is
// kSearchHeight px tall, and a few scales below that, through 110 down to 82 px (the range
// of 4 levels a step of 1.1 apart, at half the step: at 1.1 the figure was found in 88 % of
// 1000 views, at 1.05 in 98 %), OpenCV's grouping of at least 3 windows (finalThreshold 2).
constexpr double kSearchHeight = 110.0;
constexpr int kLevels = 7;
constexpr double kLevelStep = 1.05;

cv::Rect2d tight(const cv::Rect2d& window) {
  return {window.x + kInsetLeft * window.width, window.y + kInsetTop * window.height, kInsetWidth * window.width,
          kInsetHeight * window.height};
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double overlap = (a & b).area();
  const double joint = a.area() + b.area() - overlap;
  return joint > 0.0 ? overlap / joint : 0.0;
}

// A uniform number from the generator's raw output (std::uniform_real_distribution's
// sequence differs between standard libraries; this one does not).
double uniform(std::mt19937& rng, double low, double high) {
  return low + (high - low) * (static_cast<double>(rng()) / 4294967296.0);
}

// Fills a convex polygon given in world coordinates, clipped at the near plane.
void fill_world(const CameraModel& model, const CameraFrame& frame, const std::vector<Vec3>& polygon,
                const cv::Scalar& colour, cv::Mat& image) {
  std::vector<Vec3> camera, clipped;
  for (const Vec3& p : polygon) camera.push_back(frame.to_camera(p));
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const Vec3& a = camera[i];
    const Vec3& b = camera[(i + 1) % camera.size()];
    if (a.z() >= model.near) clipped.push_back(a);
    if ((a.z() >= model.near) != (b.z() >= model.near)) {
      clipped.emplace_back(a + (model.near - a.z()) / (b.z() - a.z()) * (b - a));
    }
  }
  if (clipped.size() < 3) return;
  std::vector<cv::Point> points;
  points.reserve(clipped.size());
  for (const Vec3& c : clipped) {
    points.emplace_back(static_cast<int>(std::lround((model.width / 2.0 + model.fx() * c.x() / c.z()) * 16.0)),
                        static_cast<int>(std::lround((model.height / 2.0 + model.fy() * c.y() / c.z()) * 16.0)));
  }
  cv::fillConvexPoly(image, points, colour, cv::LINE_AA, 4);
}

// The renderer's world behind her: sky, ground with its 5 m grid, and maybe a grey box.
cv::Mat backdrop(const CameraModel& model, const CameraFrame& frame, const std::optional<OrientedBox>& box) {
  cv::Mat image(model.height, model.width, CV_8UC3, palette::kSky);
  const Vec3& c = frame.origin;
  fill_world(model, frame,
             {Vec3(c.x() - 400, c.y() - 400, 0), Vec3(c.x() + 400, c.y() - 400, 0), Vec3(c.x() + 400, c.y() + 400, 0),
              Vec3(c.x() - 400, c.y() + 400, 0)},
             palette::kGround, image);
  // The 5 m grid, 1 px lines as the renderer draws them.
  const auto line = [&](Vec3 a, Vec3 b) {
    a = frame.to_camera(a), b = frame.to_camera(b);
    if (a.z() < model.near && b.z() < model.near) return;
    if (a.z() < model.near) a += (model.near - a.z()) / (b.z() - a.z()) * (b - a);
    if (b.z() < model.near) b += (model.near - b.z()) / (a.z() - b.z()) * (a - b);
    const auto pixel = [&](const Vec3& p) {
      const double u = std::clamp(model.width / 2.0 + model.fx() * p.x() / p.z(), -1e5, 1e5);
      const double v = std::clamp(model.height / 2.0 + model.fy() * p.y() / p.z(), -1e5, 1e5);
      return cv::Point(static_cast<int>(std::lround(u * 16.0)), static_cast<int>(std::lround(v * 16.0)));
    };
    cv::line(image, pixel(a), pixel(b), palette::kGrid, 1, cv::LINE_8, 4);
  };
  for (double k = -60.0; k <= 60.0; k += 5.0) {
    const double x = std::floor(c.x() / 5.0) * 5.0 + k, y = std::floor(c.y() / 5.0) * 5.0 + k;
    line(Vec3(x, c.y() - 60, 0), Vec3(x, c.y() + 60, 0));
    line(Vec3(c.x() - 60, y, 0), Vec3(c.x() + 60, y, 0));
  }
  if (box) {
    const auto corner = [&](double sx, double sy, double sz) {
      return Vec3(box->center + rotate_yaw(box->half_size.cwiseProduct(Vec3(sx, sy, sz)), box->yaw));
    };
    const Vec3 light = Vec3(0.3, 0.5, 0.8).normalized();
    for (int axis = 0; axis < 3; ++axis) {
      for (const double sign : {-1.0, 1.0}) {
        Vec3 n = Vec3::Zero();
        n[axis] = sign;
        const Vec3 normal = axis < 2 ? rotate_yaw(n, box->yaw) : n;
        if (normal.dot(box->center + normal * box->half_size[axis] - frame.origin) >= 0.0) continue;  // a back face
        std::vector<Vec3> face;
        for (const auto& [u, v] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
          Vec3 s;
          s[axis] = sign;
          s[(axis + 1) % 3] = u;
          s[(axis + 2) % 3] = v;
          face.push_back(corner(s.x(), s.y(), s.z()));
        }
        fill_world(model, frame, face, palette::kObstacle * (0.55 + 0.45 * std::max(0.0, normal.dot(light))), image);
      }
    }
  }
  return image;
}

// One drone's view of one person.
struct View {
  CameraPose camera;
  PersonPose person;
  std::optional<OrientedBox> box;
};

// Distance 6-15 m, camera 3-9 m up, aimed near her middle; any heading, stride and look;
// half the views with a grey box beside or behind her.
std::vector<View> drone_views(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<View> views;
  for (int i = 0; i < count; ++i) {
    View view;
    const double distance = uniform(rng, 6.0, 15.0), height = uniform(rng, 3.0, 9.0);
    const double bearing = uniform(rng, -std::numbers::pi, std::numbers::pi);  // from her to the camera
    view.person.feet = Vec3(uniform(rng, -20.0, 20.0), uniform(rng, -20.0, 20.0), 0.0);
    view.person.heading = uniform(rng, -std::numbers::pi, std::numbers::pi);
    view.person.stride_phase = uniform(rng, 0.0, 2.0 * std::numbers::pi);
    view.person.height = uniform(rng, 1.6, 1.9);
    view.person.look = static_cast<int>(rng() % person_looks().size());
    const Vec3 position = view.person.feet + Vec3(distance * std::cos(bearing), distance * std::sin(bearing), height);
    view.camera = aimed_at(position, view.person.feet + Vec3(0, 0, 0.9));
    view.camera.yaw += uniform(rng, -0.25, 0.25);  // not always in the middle of the image
    view.camera.tilt += uniform(rng, -0.12, 0.12);
    if (rng() % 2 == 0) {
      const double away = bearing + std::numbers::pi + uniform(rng, -1.4, 1.4);  // beside or behind her
      const double reach = uniform(rng, 2.5, 5.0);
      const Vec3 half(uniform(rng, 0.5, 1.5), uniform(rng, 0.5, 1.5), uniform(rng, 0.5, 1.5));
      view.box = OrientedBox{view.person.feet + Vec3(reach * std::cos(away), reach * std::sin(away), half.z()), half,
                             uniform(rng, 0.0, std::numbers::pi)};
    }
    views.push_back(view);
  }
  return views;
}

struct Detection {
  cv::Rect2d window;  // HOG's 64 x 128 window, in the image
  double weight = 0.0;
};

// HOG's people detector near the @p expected box: its grouped windows, in the image.
std::vector<Detection> detect_near(const cv::Mat& image, const cv::Rect2d& expected) {
  static const cv::HOGDescriptor hog = [] {
    cv::HOGDescriptor h;
    h.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
    h.nlevels = kLevels;
    return h;
  }();
  const double centre_x = expected.x + expected.width / 2.0, centre_y = expected.y + expected.height / 2.0;
  const double width = std::max(2.0 * expected.width, expected.height), height = 2.0 * expected.height;
  const cv::Point corner(static_cast<int>(std::floor(centre_x - width / 2.0)),
                         static_cast<int>(std::floor(centre_y - height / 2.0)));
  const cv::Point far_corner(static_cast<int>(std::ceil(centre_x + width / 2.0)),
                             static_cast<int>(std::ceil(centre_y + height / 2.0)));
  const cv::Rect crop = cv::Rect(corner, far_corner) & cv::Rect(0, 0, image.cols, image.rows);
  const double scale = kSearchHeight / expected.height;
  cv::Mat scaled;
  cv::resize(image(crop), scaled, cv::Size(), scale, scale, scale > 1.0 ? cv::INTER_LINEAR : cv::INTER_AREA);
  std::vector<cv::Rect> windows;
  std::vector<double> weights;
  hog.detectMultiScale(scaled, windows, weights, 0.0, cv::Size(8, 8), cv::Size(0, 0), kLevelStep, 2.0, false);
  std::vector<Detection> found;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    found.push_back({cv::Rect2d(crop.x + windows[i].x / scale, crop.y + windows[i].y / scale, windows[i].width / scale,
                                windows[i].height / scale),
                     i < weights.size() ? weights[i] : 0.0});
  }
  return found;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

TEST(PersonFigure, HogFindsHerFromADronesViewpoints) {
  const CameraModel model;
  const std::vector<View> views = drone_views(40, 20240601);
  int found = 0;
  std::vector<double> left, top, width, height, weights;
  for (const View& view : views) {
    const CameraFrame frame(view.camera);
    const std::optional<cv::Rect2d> box = person_box(model, frame, view.person);
    ASSERT_TRUE(box);
    ASSERT_TRUE((*box & cv::Rect2d(0, 0, model.width, model.height)) == *box) << "she is inside the image";
    cv::Mat image = backdrop(model, frame, view.box);
    draw_person(model, frame, view.person, image);
    double best = 0.0;
    std::optional<Detection> match;
    for (const Detection& d : detect_near(image, *box)) {
      if (const double overlap = iou(tight(d.window), *box); overlap > best) {
        best = overlap;
        match = d;
      }
    }
    if (best >= 0.5) {
      ++found;
      // How her box sits in the window, to check the insets above against.
      left.push_back((box->x - match->window.x) / match->window.width);
      top.push_back((box->y - match->window.y) / match->window.height);
      width.push_back(box->width / match->window.width);
      height.push_back(box->height / match->window.height);
      weights.push_back(match->weight);
    }
  }
  RecordProperty("found", found);
  std::printf("found %d of %zu; her box in the window: left %.3f top %.3f width %.3f height %.3f; median weight %.2f\n",
              found, views.size(), median(left), median(top), median(width), median(height), median(weights));
  EXPECT_GE(found, 36) << "HOG finds her in at least 90 % of the views";
  EXPECT_NEAR(median(left), kInsetLeft, 0.03);
  EXPECT_NEAR(median(top), kInsetTop, 0.03);
  EXPECT_NEAR(median(width), kInsetWidth, 0.05);
  EXPECT_NEAR(median(height), kInsetHeight, 0.05);
}

TEST(PersonFigure, BoxInFrontAndNothingBehindTheCamera) {
  const CameraModel model;
  const CameraFrame frame(CameraPose{Vec3(0, 0, 1.5), 0.0, 0.0, 0.0});  // level, facing +x
  PersonPose pose;
  pose.feet = Vec3(10, 0, 0);
  pose.stride_amplitude = 0.0;  // standing
  const std::optional<cv::Rect2d> box = person_box(model, frame, pose);
  ASSERT_TRUE(box);
  // Soles on the ground 1.5 m below the camera at 10 m, the top of her head 0.3 m above it.
  EXPECT_NEAR(box->y + box->height, model.height / 2.0 + model.fy() * 1.5 / 10.0, 2.0);
  EXPECT_NEAR(box->y, model.height / 2.0 - model.fy() * 0.3 / 10.0, 2.0);
  EXPECT_NEAR(box->x + box->width / 2.0, model.width / 2.0, 1.0) << "in the middle, facing the camera";
  EXPECT_GT(box->height, 2.2 * box->width) << "upright";

  cv::Mat image(model.height, model.width, CV_8UC3, palette::kSky);
  const cv::Mat sky = image.clone();
  draw_person(model, frame, pose, image);
  cv::Mat diff, changed;
  cv::absdiff(image, sky, diff);
  cv::transform(diff, changed, cv::Matx13f(1, 1, 1));  // any channel changed
  const cv::Rect frame_rect(0, 0, model.width, model.height);
  const cv::Rect inside = cv::Rect(*box) & frame_rect;
  const cv::Rect around = cv::Rect(inside.tl() - cv::Point(1, 1), inside.br() + cv::Point(2, 2)) & frame_rect;
  EXPECT_GT(cv::countNonZero(changed(inside)), inside.area() / 4) << "she fills her box";
  EXPECT_EQ(cv::countNonZero(changed), cv::countNonZero(changed(around))) << "and nothing outside it";

  // Behind the camera: no box, no pixel drawn.
  pose.feet = Vec3(-10, 0, 0);
  EXPECT_FALSE(person_box(model, frame, pose));
  cv::Mat untouched = sky.clone();
  draw_person(model, frame, pose, untouched);
  EXPECT_EQ(cv::norm(untouched, sky, cv::NORM_INF), 0.0);
  // Half behind: what is in front is drawn and boxed.
  pose.feet = Vec3(0.05, 0, 0);
  pose.heading = std::numbers::pi / 2.0;
  EXPECT_TRUE(person_box(model, frame, pose));
  draw_person(model, frame, pose, untouched);  // clipped, and no crash
  EXPECT_GT(cv::norm(untouched, sky, cv::NORM_INF), 0.0);
}

TEST(PersonFigure, DrawingIsDeterministicAndEveryLookDiffers) {
  const CameraModel model;
  const std::vector<View> views = drone_views(6, 7);
  for (const View& view : views) {
    const CameraFrame frame(view.camera);
    cv::Mat first = backdrop(model, frame, view.box), second = first.clone();
    draw_person(model, frame, view.person, first);
    draw_person(model, frame, view.person, second);
    EXPECT_EQ(cv::norm(first, second, cv::NORM_INF), 0.0);
  }
  const std::vector<PersonLook>& looks = person_looks();
  ASSERT_GE(looks.size(), 4u);
  const auto same = [](const PersonLook& a, const PersonLook& b) {
    return a.skin == b.skin && a.hair == b.hair && a.shirt == b.shirt && a.trousers == b.trousers && a.shoes == b.shoes;
  };
  for (std::size_t i = 1; i < looks.size(); ++i) {
    EXPECT_FALSE(same(looks[0], looks[i])) << "look " << i << " is the actor's";
  }
  // The look index wraps around.
  PersonPose a, b;
  a.feet = b.feet = Vec3(8, 0, 0);
  a.look = 1;
  b.look = 1 + static_cast<int>(looks.size());
  const CameraFrame frame(CameraPose{Vec3(0, 0, 3), 0.0, -0.2, 0.0});
  cv::Mat ia(model.height, model.width, CV_8UC3, palette::kGround), ib = ia.clone();
  draw_person(model, frame, a, ia);
  draw_person(model, frame, b, ib);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace cinemesh::hil
