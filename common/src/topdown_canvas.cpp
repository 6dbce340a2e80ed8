#include "cinemesh/common/topdown_canvas.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

namespace cinemesh {

TopDownCanvas::TopDownCanvas(const AlignedBox& bounds, int longest_side_px) : bounds_(bounds) {
  const double width_m = bounds.max.x() - bounds.min.x();
  const double height_m = bounds.max.y() - bounds.min.y();
  pixels_per_metre_ = longest_side_px / std::max(width_m, height_m);
  image_ = cv::Mat(static_cast<int>(height_m * pixels_per_metre_), static_cast<int>(width_m * pixels_per_metre_),
                   CV_8UC3, cv::Scalar(245, 245, 245));
}

cv::Point TopDownCanvas::to_pixel(const Vec3& p) const {
  return {static_cast<int>((p.x() - bounds_.min.x()) * pixels_per_metre_),
          static_cast<int>((bounds_.max.y() - p.y()) * pixels_per_metre_)};
}

void TopDownCanvas::draw_occupancy(const OccupancyGrid& occupancy) {
  const auto& dims = occupancy.dims();
  const double res = occupancy.resolution();
  for (int j = 0; j < dims[1]; ++j) {
    for (int i = 0; i < dims[0]; ++i) {
      float highest = 0.0F;
      for (int k = 0; k < dims[2]; ++k) highest = std::max(highest, occupancy.at(i, j, k));
      if (highest <= 0.0F) continue;
      const Vec3 corner = occupancy.origin() + res * Vec3(i, j, 0);
      const cv::Point a = to_pixel(corner);
      const cv::Point b = to_pixel(corner + Vec3(res, res, 0));
      const int shade = static_cast<int>(200.0F - 130.0F * highest);
      cv::rectangle(image_, cv::Rect(cv::Point(a.x, b.y), cv::Point(b.x, a.y)), cv::Scalar(shade, shade + 20, shade),
                    cv::FILLED);
    }
  }
}

void TopDownCanvas::draw_path(const std::vector<Vec3>& points, const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> pixels;
  pixels.reserve(points.size());
  for (const Vec3& p : points) pixels.push_back(to_pixel(p));
  if (pixels.size() >= 2) cv::polylines(image_, pixels, false, colour, thickness, cv::LINE_AA);
}

void TopDownCanvas::draw_dot(const Vec3& p, const cv::Scalar& colour, int radius_px) {
  cv::circle(image_, to_pixel(p), radius_px, colour, cv::FILLED, cv::LINE_AA);
}

void TopDownCanvas::draw_ring(const Vec3& p, const cv::Scalar& colour, int radius_px) {
  cv::circle(image_, to_pixel(p), radius_px, colour, 2, cv::LINE_AA);
}

void TopDownCanvas::add_legend(const std::string& label, const cv::Scalar& colour) { legend_.emplace_back(label, colour); }

void TopDownCanvas::set_title(const std::string& title) { title_ = title; }

void TopDownCanvas::save(const std::filesystem::path& file) const {
  cv::Mat out = image_.clone();
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  if (!title_.empty()) cv::putText(out, title_, {12, 28}, font, 0.7, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
  int y = 56;
  for (const auto& [label, colour] : legend_) {
    cv::rectangle(out, cv::Rect(12, y - 12, 24, 14), colour, cv::FILLED);
    cv::putText(out, label, {44, y}, font, 0.5, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
    y += 22;
  }
  const int bar = static_cast<int>(5.0 * pixels_per_metre_);
  const cv::Point end(out.cols - 20, out.rows - 20);
  cv::line(out, {end.x - bar, end.y}, end, cv::Scalar(20, 20, 20), 3);
  cv::putText(out, "5 m", {end.x - bar, end.y - 8}, font, 0.5, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  if (!cv::imwrite(file.string(), out)) throw std::runtime_error("cannot write picture " + file.string());
}

cv::Scalar TopDownCanvas::palette(int index) {
  static const cv::Scalar colours[] = {{200, 90, 20},  {30, 140, 230}, {60, 170, 60},  {180, 60, 180},
                                       {40, 40, 200},  {160, 160, 20}, {120, 80, 40},  {200, 120, 160},
                                       {90, 90, 90},   {20, 200, 200}};
  return colours[static_cast<std::size_t>(index) % std::size(colours)];
}

}  // namespace cinemesh
