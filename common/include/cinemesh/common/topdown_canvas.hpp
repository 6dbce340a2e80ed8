#pragma once
/// @file
/// Top-down pictures of the world (north up) for plan previews and run reports.

#include "cinemesh/common/occupancy_grid.hpp"

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cinemesh {

/// A BGR picture of the world seen from above, drawn in world coordinates.
class TopDownCanvas {
 public:
  /// Canvas over @p bounds' x-y extent; the longer side gets about @p longest_side_px pixels.
  TopDownCanvas(const AlignedBox& bounds, int longest_side_px = 1200);

  /// Shades every column by the highest occupancy in it (darker = more occupied).
  void draw_occupancy(const OccupancyGrid& occupancy);
  /// A polyline through @p points (z ignored).
  void draw_path(const std::vector<Vec3>& points, const cv::Scalar& colour, int thickness = 2);
  /// A filled dot of @p radius_px pixels at @p p.
  void draw_dot(const Vec3& p, const cv::Scalar& colour, int radius_px = 4);
  /// A ring of @p radius_px pixels at @p p.
  void draw_ring(const Vec3& p, const cv::Scalar& colour, int radius_px = 6);
  /// Adds a legend line: a colour swatch and its label.
  void add_legend(const std::string& label, const cv::Scalar& colour);
  /// Adds the title line at the top.
  void set_title(const std::string& title);

  /// Writes the picture (legend, title and a 5 m scale bar drawn on top). Throws on failure.
  void save(const std::filesystem::path& file) const;

  /// Distinct colour number @p index of a fixed palette.
  static cv::Scalar palette(int index);

 private:
  cv::Point to_pixel(const Vec3& p) const;

  AlignedBox bounds_;
  double pixels_per_metre_;
  cv::Mat image_;
  std::string title_;
  std::vector<std::pair<std::string, cv::Scalar>> legend_;
};

}  // namespace cinemesh
