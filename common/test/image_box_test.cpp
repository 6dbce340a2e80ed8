#include "cinemesh/common/image_box.hpp"

#include <gtest/gtest.h>

namespace cinemesh {
namespace {

TEST(BoxUnderClick, TakesTheBoxHoldingTheClickAndOfTwoTheNearerCentre) {
  const std::vector<ImageBox> boxes = {{100, 50, 40, 100}, {120, 50, 60, 100}};
  EXPECT_EQ(box_under_click(boxes, 125.0, 100.0), 0u) << "in both: 5 px from the first centre, 25 from the second";
  EXPECT_EQ(box_under_click(boxes, 165.0, 100.0), 1u) << "in the second only";
  EXPECT_EQ(box_under_click(boxes, 100.0, 150.0), 0u) << "a corner is inside";
}

TEST(BoxUnderClick, IsEmptyWhenNoBoxHoldsTheClick) {
  const std::vector<ImageBox> boxes = {{100, 50, 40, 100}};
  EXPECT_EQ(box_under_click(boxes, 99.0, 100.0), std::nullopt) << "left of the box";
  EXPECT_EQ(box_under_click(boxes, 120.0, 151.0), std::nullopt) << "below it";
  EXPECT_EQ(box_under_click({}, 0.0, 0.0), std::nullopt) << "nobody in the image";
}

}  // namespace
}  // namespace cinemesh
