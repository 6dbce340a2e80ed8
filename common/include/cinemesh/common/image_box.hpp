#pragma once
/// @file
/// Rectangles in a camera image, and which of them a click lands on: the console, the
/// onboard tracker and the bench all answer "whom did the operator click?" the same way.

#include <cstddef>
#include <optional>
#include <vector>

namespace cinemesh {

/// An axis-aligned rectangle in image pixels (origin top left, y down).
struct ImageBox {
  double x = 0.0;       ///< Left edge [px].
  double y = 0.0;       ///< Top edge [px].
  double width = 0.0;   ///< [px].
  double height = 0.0;  ///< [px].
};

/// The index of the box that holds the pixel (@p x, @p y), edges included; of several
/// that do, the one whose centre is nearest (people overlap in a crowd, and the click
/// is aimed at someone's middle). Empty when no box holds it.
std::optional<std::size_t> box_under_click(const std::vector<ImageBox>& boxes, double x, double y);

}  // namespace cinemesh
