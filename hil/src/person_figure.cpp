#include "cinemesh/hil/person_figure.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cinemesh::hil {
namespace {
// Unity builds may put this file beside camera_renderer.cpp, whose helpers have the same
// names (shade, kShift): these get a namespace of their own.
namespace figure {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's polygon fill
constexpr double kSubpixel = 1 << kShift;
constexpr int kLimbSides = 8;
constexpr int kTorsoSides = 10;
constexpr int kHeadMeridians = 10;
constexpr int kHeadBands = 7;  // pole to pole
// Supersampling: up to 4 x 4 samples a pixel, fewer for a near person, within a budget of
// samples that keeps her under half a millisecond (4 x 4 up to about 80 px tall, 2 x 2 at 200).
constexpr double kSampleBudget = 1.0e5;

// Body measures [m] for a person 1.8 m tall (scaled with her height): adult averages, the
// torso as deep and broad as in a jacket (0.32 x 0.47 m at the chest). HOG's template,
// trained on INRIA pedestrians (many in coats), wants a body about a quarter of her height
// wide from every side: with a slim torso (0.23 x 0.41 m) the test's views were found in
// 92 % instead of 98 %, the side views the most often missed.
// Legs.
constexpr double kHipHalfSpacing = 0.095;
constexpr double kThigh = 0.43;
constexpr double kShin = 0.415;
constexpr double kAnkle = 0.08;  // ankle joint above the soles; hip joints 0.925 m high
// Above the hip joints.
constexpr double kShoulderJoint = 0.49;
constexpr double kShoulderHalfSpacing = 0.205;
constexpr double kUpperArm = 0.30;
constexpr double kForearm = 0.26;
constexpr double kHand = 0.17;
constexpr double kNeckBase = 0.53, kNeckTop = 0.70;
constexpr double kHeadCentre = 0.762;  // the top of the head 1.8 m above the soles
constexpr double kHeadUp = 0.113, kHeadAcross = 0.082, kHeadForward = 0.097;
// Walk cycle: peak swing of the thighs and arms [rad], knee bend in swing: a short, easy
// step. A long one (thighs +-0.4 rad, knees bending 0.75 rad) read less as a pedestrian to
// HOG (90 % of the views found instead of 98 %).
constexpr double kThighSwing = 0.24;
constexpr double kArmSwing = 0.40;
constexpr double kKneeSwingBend = 0.40;
constexpr double kKneeStanceBend = 0.08;
constexpr double kArmSpread = 0.10;  // arms hang a little away from the body [rad]
// The shirt (torso and sleeves) is lit evenly, as loose fabric in daylight looks: HOG's block
// normalisation turns even faint facet edges inside the torso into strong features that its
// template penalises (shaded like the rest, the views were found in 93 % instead of 98 %).
constexpr double kEvenLight = 0.9;

// The renderer's light and shading (camera_renderer.cpp), so that she is lit like the world.
cv::Scalar shade(const cv::Scalar& colour, const Vec3& normal) {
  const Vec3 light = Vec3(0.3, 0.5, 0.8).normalized();
  const double k = 0.55 + 0.45 * std::max(0.0, normal.dot(light));
  return {colour[0] * k, colour[1] * k, colour[2] * k};
}

struct Facet {
  std::vector<Vec3> corners;  // world, convex
  Vec3 centre;
  Vec3 normal;                // outward
  cv::Scalar colour;          // shaded
};

// One convex piece of her; pieces are sorted far to near, facets of a piece need no order.
struct Part {
  std::vector<Facet> facets;
  Vec3 centre;
};

// How a part is lit.
enum class Light { kShaded, kEven };

// Adds a facet, its normal turned away from @p inside (a point inside the convex part),
// which spares every primitive getting its winding right.
void add_facet(Part& part, std::vector<Vec3> corners, const Vec3& inside, const cv::Scalar& colour, Light light) {
  Vec3 normal = Vec3::Zero();  // Newell's method, about the first corner
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < corners.size(); ++i) {
    normal += (corners[i] - corners[0]).cross(corners[(i + 1) % corners.size()] - corners[0]);
    centre += corners[i];
  }
  if (normal.norm() < 1e-12) return;  // degenerate (a pole's sliver)
  centre /= static_cast<double>(corners.size());
  normal.normalize();
  if (normal.dot(centre - inside) < 0.0) normal = -normal;
  const cv::Scalar lit = light == Light::kEven ? colour * kEvenLight : shade(colour, normal);
  part.facets.push_back({std::move(corners), centre, normal, lit});
}

// An elliptical cross-section: centre and its two semi-axes as vectors.
struct Ring {
  Vec3 centre, a, b;
  std::vector<Vec3> points(int sides) const {
    std::vector<Vec3> out;
    out.reserve(sides);
    for (int k = 0; k < sides; ++k) {
      const double t = 2.0 * std::numbers::pi * k / sides;
      out.emplace_back(centre + std::cos(t) * a + std::sin(t) * b);
    }
    return out;
  }
};

// A tapered prism between two rings, with caps: torso sections, limbs, shoes.
Part frustum(const Ring& r0, const Ring& r1, int sides, const cv::Scalar& colour, Light light = Light::kShaded) {
  Part part;
  part.centre = (r0.centre + r1.centre) / 2.0;
  part.facets.reserve(sides + 2);
  std::vector<Vec3> p0 = r0.points(sides), p1 = r1.points(sides);
  for (int k = 0; k < sides; ++k) {
    const int next = (k + 1) % sides;
    add_facet(part, {p0[k], p0[next], p1[next], p1[k]}, part.centre, colour, light);
  }
  add_facet(part, std::move(p0), part.centre, colour, light);
  add_facet(part, std::move(p1), part.centre, colour, light);
  return part;
}

// A limb segment from @p p to @p q, its cross-section's first axis as near @p across as
// the segment allows; radii across and along that, at each end. It reaches @p overlap past
// both joints, so that bent joints show no gap.
Part limb(const Vec3& p, const Vec3& q, const Vec3& across, const Vec2& radii_p, const Vec2& radii_q, double overlap,
          const cv::Scalar& colour, Light light = Light::kShaded) {
  const Vec3 axis = (q - p).normalized();
  const Vec3 e1 = (across - across.dot(axis) * axis).normalized();
  const Vec3 e2 = axis.cross(e1);
  const Vec3 p0 = p - overlap * axis, q0 = q + overlap * axis;
  return frustum(Ring{p0, radii_p.x() * e1, radii_p.y() * e2}, Ring{q0, radii_q.x() * e1, radii_q.y() * e2},
                 kLimbSides, colour, light);
}

// The head: a faceted ellipsoid, hair on the crown, the sides above the ears and the back.
Part head(const Vec3& centre, const Vec3& forward, const Vec3& left, const Vec3& up, double scale,
          const PersonLook& look) {
  Part part;
  part.centre = centre;
  Vec3 grid[kHeadBands + 1][kHeadMeridians];
  for (int band = 0; band <= kHeadBands; ++band) {
    const double lat = -std::numbers::pi / 2.0 + std::numbers::pi * band / kHeadBands;
    for (int m = 0; m < kHeadMeridians; ++m) {
      const double lon = 2.0 * std::numbers::pi * m / kHeadMeridians;
      grid[band][m] = centre + scale * (kHeadForward * std::cos(lat) * std::cos(lon) * forward +
                                        kHeadAcross * std::cos(lat) * std::sin(lon) * left +
                                        kHeadUp * std::sin(lat) * up);
    }
  }
  const auto point = [&](int band, int meridian) { return grid[band][meridian]; };
  for (int band = 0; band < kHeadBands; ++band) {
    for (int m = 0; m < kHeadMeridians; ++m) {
      // Where on the head the facet is, as a direction: x forward, z up.
      const double lat = -std::numbers::pi / 2.0 + std::numbers::pi * (band + 0.5) / kHeadBands;
      const double lon = 2.0 * std::numbers::pi * (m + 0.5) / kHeadMeridians;
      const double x = std::cos(lat) * std::cos(lon), z = std::sin(lat);
      const bool hair = z > 0.5 || (x < 0.25 && z > 0.1) || (x < -0.3 && z > -0.55);
      const cv::Scalar& colour = hair ? look.hair : look.skin;
      const int next = (m + 1) % kHeadMeridians;
      std::vector<Vec3> corners;
      if (band > 0) corners.push_back(point(band, m));  // the poles are single corners
      corners.push_back(point(band, next));
      if (band + 1 < kHeadBands) corners.push_back(point(band + 1, next));
      corners.push_back(point(band + 1, m));
      add_facet(part, std::move(corners), centre, colour, Light::kShaded);
    }
  }
  return part;
}

// Her parts in the world, for one pose.
std::vector<Part> body(const PersonPose& pose) {
  const std::vector<PersonLook>& looks = person_looks();
  const int count = static_cast<int>(looks.size());
  const PersonLook& look = looks[((pose.look % count) + count) % count];
  if (!(pose.height > 0.0)) return {};  // nobody
  const double s = pose.height / 1.8;
  const double amplitude = std::clamp(pose.stride_amplitude, 0.0, 1.5);
  const double phi = pose.stride_phase;

  // Legs in her own frame (x forward, y left, z up), hips at height 0 to begin with.
  struct Leg {
    double side = 1.0;  // left +1, right -1
    Vec3 hip = Vec3::Zero(), knee = Vec3::Zero(), ankle = Vec3::Zero();
    double foot_pitch = 0.0;
  };
  Leg legs[2];
  for (int i = 0; i < 2; ++i) {
    Leg& leg = legs[i];
    leg.side = i == 0 ? 1.0 : -1.0;
    const double phase = phi + (i == 0 ? 0.0 : std::numbers::pi);
    const double thigh = amplitude * kThighSwing * std::sin(phase);  // forward of vertical
    // The knee bends most while the leg swings forward (cos > 0), and a little in stance.
    const double knee = amplitude * (kKneeStanceBend + kKneeSwingBend * std::max(0.0, std::cos(phase)));
    const double shin = thigh - knee;
    leg.hip = Vec3(0.0, leg.side * kHipHalfSpacing * s, 0.0);
    leg.knee = leg.hip + kThigh * s * Vec3(std::sin(thigh), 0.0, -std::cos(thigh));
    leg.ankle = leg.knee + kShin * s * Vec3(std::sin(shin), 0.0, -std::cos(shin));
    leg.foot_pitch = 0.5 * shin;  // toes up at heel strike, down at push-off
  }
  // The lower foot stands on the ground, and the point between the ankles is pose.feet.
  const double lowest = std::min(legs[0].ankle.z(), legs[1].ankle.z()) - kAnkle * s;
  const Vec3 shift(-(legs[0].ankle.x() + legs[1].ankle.x()) / 2.0, 0.0, -lowest);
  for (Leg& leg : legs) {
    leg.hip += shift;
    leg.knee += shift;
    leg.ankle += shift;
  }
  const double hips = shift.z();

  const Vec3 forward(std::cos(pose.heading), std::sin(pose.heading), 0.0);
  const Vec3 left(-forward.y(), forward.x(), 0.0);
  const Vec3 up = Vec3::UnitZ();
  const auto world = [&](const Vec3& local) {
    return Vec3(pose.feet + local.x() * forward + local.y() * left + local.z() * up);
  };
  // A point of her trunk: @p forward_of and @p above the middle between her hip joints [m at 1.8 m].
  const Vec3 pelvis(shift.x(), 0.0, hips);
  const auto trunk = [&](double forward_of, double above) { return world(pelvis + Vec3(forward_of, 0.0, above) * s); };
  const auto ring = [&](double above, double half_width, double half_depth) {
    return Ring{trunk(0.0, above), half_width * s * left, half_depth * s * forward};
  };

  std::vector<Part> parts;
  parts.reserve(20);
  for (const Leg& leg : legs) {
    const Vec3 hip = world(leg.hip), knee = world(leg.knee), ankle = world(leg.ankle);
    parts.push_back(limb(hip + 0.04 * s * up, knee, left, Vec2(0.089, 0.089) * s, Vec2(0.065, 0.067) * s, 0.02 * s,
                         look.trousers));
    parts.push_back(limb(knee, ankle, left, Vec2(0.063, 0.065) * s, Vec2(0.055, 0.057) * s, 0.03 * s, look.trousers));
    // The shoe, heel to toe, pitched with the foot.
    const Vec3 toe_dir = std::cos(leg.foot_pitch) * forward + std::sin(leg.foot_pitch) * up;
    const Vec3 shoe_up = -std::sin(leg.foot_pitch) * forward + std::cos(leg.foot_pitch) * up;
    const Vec3 heel = ankle - 0.07 * s * toe_dir - 0.04 * s * shoe_up;
    const Vec3 toe = ankle + 0.19 * s * toe_dir - 0.045 * s * shoe_up;
    parts.push_back(frustum(Ring{heel, 0.048 * s * left, 0.042 * s * shoe_up},
                            Ring{toe, 0.045 * s * left, 0.030 * s * shoe_up}, kLimbSides, look.shoes));
  }
  // Pelvis in trousers, then the shirt: belly, chest, the slope from the shoulders to the neck.
  parts.push_back(frustum(ring(-0.10, 0.196, 0.154), ring(0.07, 0.190, 0.147), kTorsoSides, look.trousers));
  parts.push_back(frustum(ring(0.02, 0.191, 0.150), ring(0.26, 0.196, 0.154), kTorsoSides, look.shirt, Light::kEven));
  parts.push_back(frustum(ring(0.26, 0.196, 0.154), ring(0.51, 0.236, 0.161), kTorsoSides, look.shirt, Light::kEven));
  parts.push_back(frustum(ring(0.51, 0.236, 0.161), ring(0.59, 0.127, 0.105), kTorsoSides, look.shirt, Light::kEven));
  parts.push_back(limb(trunk(0.0, kNeckBase), trunk(0.01, kNeckTop), left, Vec2(0.055, 0.060) * s,
                       Vec2(0.052, 0.056) * s, 0.0, look.skin));
  parts.push_back(head(trunk(0.015, kHeadCentre), forward, left, up, s, look));
  // Arms: each swings against the leg on its side; the elbow bends more with the arm forward.
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const double swing = -side * amplitude * kArmSwing * std::sin(phi);
    const double elbow_bend = 0.15 + 1.2 * std::max(0.0, swing);
    const auto direction = [&](double angle) {
      return Vec3(std::sin(angle) * std::cos(kArmSpread), side * std::sin(kArmSpread),
                  -std::cos(angle) * std::cos(kArmSpread));
    };
    const Vec3 shoulder_local = pelvis + Vec3(0.0, side * kShoulderHalfSpacing, kShoulderJoint) * s;
    const Vec3 elbow_local = shoulder_local + kUpperArm * s * direction(swing);
    const Vec3 wrist_local = elbow_local + kForearm * s * direction(swing + elbow_bend);
    const Vec3 fingers_local = wrist_local + kHand * s * direction(swing + elbow_bend);
    const Vec3 shoulder = world(shoulder_local), elbow = world(elbow_local), wrist = world(wrist_local);
    parts.push_back(limb(shoulder, elbow, left, Vec2(0.0525, 0.058) * s, Vec2(0.047, 0.047) * s, 0.03 * s, look.shirt,
                         Light::kEven));
    parts.push_back(limb(elbow, wrist, left, Vec2(0.044, 0.044) * s, Vec2(0.036, 0.038) * s, 0.02 * s, look.shirt,
                         Light::kEven));
    parts.push_back(limb(wrist, world(fingers_local), left, Vec2(0.024, 0.042) * s, Vec2(0.018, 0.036) * s, 0.0,
                         look.skin));
  }
  return parts;
}

// Projects a facet (clipped at the near plane) onto the image; false when nothing of it is
// in front of the camera.
bool project_facet(const CameraModel& model, const CameraFrame& frame, const Facet& facet, std::vector<Vec3>& scratch,
                   std::vector<Vec3>& clipped, std::vector<cv::Point2d>& pixels) {
  scratch.clear();
  for (const Vec3& p : facet.corners) scratch.push_back(frame.to_camera(p));
  clip_near(scratch, model.near, clipped);
  if (clipped.size() < 3) return false;
  const double fx = model.fx(), fy = model.fy();
  pixels.clear();
  for (const Vec3& c : clipped) {
    pixels.emplace_back(std::clamp(model.width / 2.0 + fx * c.x() / c.z(), -1e5, 1e5),
                        std::clamp(model.height / 2.0 + fy * c.y() / c.z(), -1e5, 1e5));
  }
  return true;
}

// Each pixel of @p coarse as an N x N block of @p fine (nearest neighbour, exactly).
template <int N>
void enlarge(const cv::Mat& coarse, cv::Mat& fine) {
  fine.create(coarse.rows * N, coarse.cols * N, CV_8UC3);
  const auto row_bytes = static_cast<std::size_t>(fine.cols) * 3;
  for (int y = 0; y < coarse.rows; ++y) {
    const uchar* in = coarse.ptr<uchar>(y);
    uchar* const first = fine.ptr<uchar>(y * N);
    uchar* out = first;
    for (int x = 0; x < coarse.cols; ++x, in += 3) {
      for (int j = 0; j < N; ++j, out += 3) std::copy_n(in, 3, out);
    }
    for (int k = 1; k < N; ++k) std::copy_n(first, row_bytes, fine.ptr<uchar>(y * N + k));
  }
}

// The mean of each N x N block of @p fine into @p coarse (rounded): a block of one colour
// gives that colour back exactly.
template <int N>
void reduce(const cv::Mat& fine, cv::Mat& coarse) {
  std::vector<int> sums(static_cast<std::size_t>(coarse.cols) * 3);
  for (int y = 0; y < coarse.rows; ++y) {
    std::fill(sums.begin(), sums.end(), 0);
    for (int k = 0; k < N; ++k) {
      const uchar* in = fine.ptr<uchar>(y * N + k);
      int* sum = sums.data();
      for (int x = 0; x < coarse.cols; ++x, sum += 3) {
        for (int j = 0; j < N; ++j, in += 3) sum[0] += in[0], sum[1] += in[1], sum[2] += in[2];
      }
    }
    uchar* out = coarse.ptr<uchar>(y);
    for (const int total : sums) *out++ = static_cast<uchar>((total + N * N / 2) / (N * N));
  }
}

// Draws @p faces (their corners end to end in @p corners) into @p view, N x N samples a pixel.
template <int N>
void fill_supersampled(const std::vector<cv::Point2d>& corners,
                       const std::vector<std::pair<std::size_t, cv::Scalar>>& faces, const cv::Point& origin,
                       cv::Mat& view) {
  cv::Mat fine;
  if constexpr (N > 1) {
    enlarge<N>(view, fine);
  } else {
    fine = view;
  }
  std::vector<cv::Point> points;
  std::size_t begin = 0;
  for (const auto& [end, colour] : faces) {
    points.clear();
    for (std::size_t i = begin; i < end; ++i) {
      // The fine pixel whose centre is image point p: (p - origin + 0.5) * N - 0.5.
      const double x = ((corners[i].x - origin.x + 0.5) * N - 0.5) * kSubpixel;
      const double y = ((corners[i].y - origin.y + 0.5) * N - 0.5) * kSubpixel;
      points.emplace_back(static_cast<int>(std::lround(std::clamp(x, -1e8, 1e8))),
                          static_cast<int>(std::lround(std::clamp(y, -1e8, 1e8))));
    }
    cv::fillConvexPoly(fine, points, colour, cv::LINE_8, kShift);
    begin = end;
  }
  if constexpr (N > 1) reduce<N>(fine, view);
}

}  // namespace figure
}  // namespace

const std::vector<PersonLook>& person_looks() {
  // BGR. Everyday clothes with enough contrast to grass and sky; trousers darker than tops,
  // as most people's are.
  static const std::vector<PersonLook> looks{
      // The actor: rust-red jacket, dark blue jeans, dark brown hair, off-white trainers.
      {{140, 170, 222}, {30, 42, 62}, {48, 58, 165}, {82, 52, 38}, {205, 212, 215}},
      // White shirt, black trousers, black hair, dark skin, brown shoes.
      {{62, 88, 128}, {22, 22, 26}, {218, 222, 224}, {36, 34, 34}, {32, 52, 78}},
      // Navy jumper, khaki chinos, blond hair, fair skin, dark brown shoes.
      {{150, 180, 230}, {110, 168, 205}, {92, 52, 40}, {98, 138, 160}, {30, 40, 55}},
      // Grey hoodie, black jeans, black hair, medium skin, grey trainers.
      {{98, 136, 196}, {25, 25, 30}, {125, 122, 120}, {42, 40, 40}, {130, 130, 135}},
      // Mustard top, charcoal trousers, auburn hair, light skin, black shoes.
      {{130, 165, 215}, {32, 52, 112}, {58, 148, 192}, {62, 60, 60}, {28, 28, 30}},
      // Light blue shirt, brown trousers, grey hair, tanned skin, brown shoes.
      {{88, 122, 175}, {150, 150, 150}, {190, 160, 120}, {42, 62, 88}, {36, 50, 70}},
  };
  return looks;
}

void draw_person(const CameraModel& model, const CameraFrame& frame, const PersonPose& pose, cv::Mat& image) {
  CV_Assert(image.type() == CV_8UC3);
  const std::vector<figure::Part> parts = figure::body(pose);
  // Painter's order of her parts: far first.
  std::vector<std::pair<double, const figure::Part*>> order;
  order.reserve(parts.size());
  for (const figure::Part& part : parts) order.emplace_back((part.centre - frame.origin).norm(), &part);
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

  // The front faces' outlines in the image, in drawing order: corners end to end.
  std::vector<cv::Point2d> corners;
  std::vector<std::pair<std::size_t, cv::Scalar>> faces;  // one past its last corner, colour
  corners.reserve(600);
  faces.reserve(160);
  std::vector<Vec3> scratch, clipped;
  std::vector<cv::Point2d> pixels;
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const auto& [distance, part] : order) {
    for (const figure::Facet& facet : part->facets) {
      if (facet.normal.dot(facet.centre - frame.origin) >= 0.0) continue;  // a back face
      if (!figure::project_facet(model, frame, facet, scratch, clipped, pixels)) continue;
      for (const cv::Point2d& p : pixels) {
        u0 = std::min(u0, p.x), v0 = std::min(v0, p.y), u1 = std::max(u1, p.x), v1 = std::max(v1, p.y);
      }
      corners.insert(corners.end(), pixels.begin(), pixels.end());
      faces.emplace_back(corners.size(), facet.colour);
    }
  }
  if (faces.empty()) return;
  // Only the pixels she covers are redrawn: her box, supersampled and averaged back, which
  // anti-aliases her outline and the edges between her faces alike (OpenCV's anti-aliased
  // fill leaves seams between neighbouring faces). Integer pixel centres, as in project().
  const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(u0)) - 1, static_cast<int>(std::floor(v0)) - 1),
                                cv::Point(static_cast<int>(std::ceil(u1)) + 2, static_cast<int>(std::ceil(v1)) + 2)) &
                       cv::Rect(0, 0, image.cols, image.rows);
  if (roi.empty()) return;
  cv::Mat view = image(roi);
  const double area = roi.area();
  if (area * 16 <= figure::kSampleBudget) {
    figure::fill_supersampled<4>(corners, faces, roi.tl(), view);
  } else if (area * 9 <= figure::kSampleBudget) {
    figure::fill_supersampled<3>(corners, faces, roi.tl(), view);
  } else if (area * 4 <= figure::kSampleBudget) {
    figure::fill_supersampled<2>(corners, faces, roi.tl(), view);
  } else {
    figure::fill_supersampled<1>(corners, faces, roi.tl(), view);  // she fills the frame: no smoothing needed
  }
}

std::optional<cv::Rect2d> person_box(const CameraModel& model, const CameraFrame& frame, const PersonPose& pose) {
  // Every facet, not only the front ones: together they have the same outline, and the box
  // does not depend on the culling.
  std::vector<Vec3> scratch, clipped;
  std::vector<cv::Point2d> pixels;
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  bool any = false;
  for (const figure::Part& part : figure::body(pose)) {
    for (const figure::Facet& facet : part.facets) {
      if (!figure::project_facet(model, frame, facet, scratch, clipped, pixels)) continue;
      any = true;
      for (const cv::Point2d& p : pixels) {
        u0 = std::min(u0, p.x), v0 = std::min(v0, p.y), u1 = std::max(u1, p.x), v1 = std::max(v1, p.y);
      }
    }
  }
  if (!any) return std::nullopt;
  return cv::Rect2d(u0, v0, u1 - u0, v1 - v0);
}

}  // namespace cinemesh::hil
