#include "render/colormap.h"

#include <gtest/gtest.h>

namespace panto::render {
namespace {

TEST(Colormap, EndpointsAreThePublishedStops) {
  const Colormap viridis(ColormapKind::kViridis);
  EXPECT_EQ(viridis.at(0.0).r, 68);  // #440154
  EXPECT_EQ(viridis.at(0.0).b, 84);
  EXPECT_EQ(viridis.at(1.0).r, 253);  // #fde725
  EXPECT_EQ(viridis.at(1.0).g, 231);
  const Colormap coolwarm(ColormapKind::kCoolWarm);
  EXPECT_EQ(coolwarm.at(0.5).r, 221);  // neutral grey centre
  EXPECT_EQ(coolwarm.at(0.5).g, 221);
}

TEST(Colormap, ClampsOutOfRangeAndNan) {
  const Colormap c(ColormapKind::kInferno);
  EXPECT_EQ(c.at(-3.0).r, c.at(0.0).r);
  EXPECT_EQ(c.at(7.0).g, c.at(1.0).g);
  EXPECT_EQ(c.at(std::nan("")).b, c.at(0.0).b);
  EXPECT_EQ(c.table256().size(), 768u);
}

TEST(Colormap, ParseNamesTheBadValue) {
  EXPECT_EQ(parse_colormap("coolwarm"), ColormapKind::kCoolWarm);
  try {
    parse_colormap("jet");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"jet\""), std::string::npos);
  }
}

TEST(AutoRange, SymmetricForDivergingAndClipsOutliers) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i - 30.0);  // −30 … 70
  const ValueRange sym = auto_range(v, true);
  EXPECT_DOUBLE_EQ(sym.lo, -70.0);
  EXPECT_DOUBLE_EQ(sym.hi, 70.0);
  v.push_back(1e6);  // one outlier
  const ValueRange clipped = auto_range(v, false, 0.99);
  EXPECT_LT(clipped.hi, 71.0);
  const ValueRange constant = auto_range({2.0, 2.0}, false);
  EXPECT_DOUBLE_EQ(constant.hi - constant.lo, 1.0);
}

}  // namespace
}  // namespace panto::render
