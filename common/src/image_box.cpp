#include "cinemesh/common/image_box.hpp"

#include <cmath>

namespace cinemesh {

std::optional<std::size_t> box_under_click(const std::vector<ImageBox>& boxes, double x, double y) {
  std::optional<std::size_t> best;
  double best_distance = 0.0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const ImageBox& b = boxes[i];
    if (x < b.x || y < b.y || x > b.x + b.width || y > b.y + b.height) continue;
    const double distance = std::hypot(x - (b.x + b.width / 2.0), y - (b.y + b.height / 2.0));
    if (!best || distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace cinemesh
