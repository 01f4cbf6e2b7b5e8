#include "strata/world/places.h"

#include <gtest/gtest.h>

#include <vector>

namespace strata {
namespace {

TEST(Places, FindPlaceByName) {
  const std::vector<Place> places = {{"kitchenette", {1.0, 2.0, 0.5}}, {"table", {4.0, 3.0, -1.0}}};
  const Place* t = find_place(places, "table");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->approach.x, 4.0);
  EXPECT_EQ(t->approach.phi, -1.0);
  EXPECT_EQ(find_place(places, "fridge"), nullptr);
  EXPECT_EQ(find_place({}, "table"), nullptr);
}

}  // namespace
}  // namespace strata
