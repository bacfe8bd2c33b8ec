#include "render/field2d.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace panto::render {
namespace {

// A sheared, rotated, stretched block: the derivatives must be mapped through the Jacobian.
Block2D curvilinear_block(int n) {
  Block2D b = make_cartesian_block("curvy", -1, 1, -1, 1, n, n);
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    const double xi = b.x_m[k], eta = b.y_m[k];
    b.x_m[k] = 1.3 * xi + 0.4 * eta + 0.05 * std::sin(2.0 * xi);
    b.y_m[k] = -0.3 * xi + 0.9 * eta + 0.04 * eta * eta;
  }
  return b;
}

// For a linear velocity field the differences are exact on any grid, so ω and Q are exact to
// rounding: solid-body rotation u = Ω ẑ × x has ω = 2Ω, Q = Ω².
TEST(DerivedFields, SolidBodyRotationOnACurvilinearGrid) {
  constexpr double kOmega_1ps = 3.0;
  Block2D b = curvilinear_block(21);
  Field2D u{"u_mps", FieldLocation::kNode, {}}, v{"v_mps", FieldLocation::kNode, {}};
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    u.values.push_back(-kOmega_1ps * b.y_m[k]);
    v.values.push_back(kOmega_1ps * b.x_m[k]);
  }
  b.fields = {u, v};
  add_derived_fields(b);
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    EXPECT_NEAR(b.field("vorticity_1ps").values[k], 2 * kOmega_1ps, 1e-10);
    EXPECT_NEAR(b.field("q_criterion_1ps2").values[k], kOmega_1ps * kOmega_1ps, 1e-10);
    EXPECT_NEAR(b.field("velocity_magnitude_mps").values[k], kOmega_1ps * std::hypot(b.x_m[k], b.y_m[k]), 1e-12);
  }
}

// Pure strain u = (a x, −a y): ω = 0, Q = −a².
TEST(DerivedFields, PureStrainHasNegativeQ) {
  constexpr double kA_1ps = 2.0;
  Block2D b = curvilinear_block(15);
  Field2D u{"u_mps", FieldLocation::kNode, {}}, v{"v_mps", FieldLocation::kNode, {}};
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    u.values.push_back(kA_1ps * b.x_m[k]);
    v.values.push_back(-kA_1ps * b.y_m[k]);
  }
  b.fields = {u, v};
  add_derived_fields(b);
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    EXPECT_NEAR(b.field("vorticity_1ps").values[k], 0.0, 1e-10);
    EXPECT_NEAR(b.field("q_criterion_1ps2").values[k], -kA_1ps * kA_1ps, 1e-10);
  }
}

TEST(Block2D, CellValuesAverageToNodesSkippingHoles) {
  Block2D b = make_cartesian_block("b", 0, 2, 0, 1, 3, 2);  // two cells
  b.cell_type = {CellType::kField, CellType::kHole};
  const Field2D f{"p_Pa", FieldLocation::kCell, {4.0, 100.0}};
  const std::vector<double> n = node_values(b, f);
  EXPECT_DOUBLE_EQ(n[b.node(0, 0)], 4.0);
  EXPECT_DOUBLE_EQ(n[b.node(1, 0)], 4.0);  // the hole cell does not count
  EXPECT_TRUE(std::isnan(n[b.node(2, 0)]));
}

TEST(Block2D, ErrorsNameBlockFieldAndExpectation) {
  Block2D b = make_cartesian_block("background", 0, 1, 0, 1, 4, 4);
  b.fields.push_back({"u_mps", FieldLocation::kNode, std::vector<double>(5)});
  try {
    b.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "block \"background\".u_mps = 5 values: expected 16");
  }
  try {
    b.field("p_Pa");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p_Pa"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("u_mps"), std::string::npos);
  }
}

}  // namespace
}  // namespace panto::render
