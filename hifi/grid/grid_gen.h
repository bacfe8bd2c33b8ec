// Algebraic generation of structured blocks: 1-D stretching functions, stretched Cartesian
// blocks, body-fitted O-grids around a polygon, block quality metrics and a VTK writer.
//
// Everything here is algebraic (no elliptic or hyperbolic PDE solve), so it is fast and
// deterministic but relies on the body being convex or mildly concave; o_grid checks its
// result and refuses to return inverted cells.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hifi/grid/polygon.h"
#include "hifi/grid/structured_block.h"

namespace panto::hifi {

// ---------------------------------------------------------------------------------------------
// 1-D distributions

enum class Stretching {
  geometric,  ///< Δ_k = Δ_0 r^k, r from Δ_0 (exact first size)
  tanh,       ///< Vinokur (1983) one-sided tanh, δ solved for the exact first size
};

/// Node distances 0 = s_0 < s_1 < … < s_n = length_m with s_1 = first_m.
/// Geometric: r solves first_m (r^n − 1)/(r − 1) = length_m (r < 1 if first_m > length_m/n).
/// tanh: s(ξ) = L [1 + tanh(δ(ξ − 1))/tanh δ], ξ = k/n, with δ > 0 solved so that s(1/n) =
/// first_m; needs first_m < length_m/n. Reference: M. Vinokur, "On one-dimensional stretching
/// functions for finite-difference calculations", J. Comput. Phys. 50 (1983) 215–234.
/// First size and total length are exact to rounding. Throws InputError if n < 2,
/// first_m ∉ (0, length_m) or (tanh) first_m ≥ length_m/n.
std::vector<double> stretched_distribution(double length_m, int n, double first_m,
                                           Stretching stretching = Stretching::geometric);

/// Two-sided Vinokur tanh distribution with first cell first_m at s = 0 and last cell last_m at
/// s = length_m: u(ξ) = ½[1 + tanh(δ(ξ − ½))/tanh(δ/2)], s = L u/(A + (1 − A) u); Vinokur's
/// closed-form (δ, A) are refined by Newton so both end sizes are exact to rounding.
/// Throws InputError if n < 3, a size is not in (0, length_m) or first_m + last_m ≥ length_m.
std::vector<double> stretched_distribution_two_sided(double length_m, int n, double first_m, double last_m);

/// Ratio r of the geometric distribution of n cells over length_m starting with first_m.
double geometric_growth_ratio(double length_m, int n, double first_m);
/// Smallest number of geometric cells covering length_m from first_m with ratio ≤ growth_ratio.
int cells_for_growth_ratio(double length_m, double first_m, double growth_ratio);
/// Achieved growth ratio of a distribution: max over neighbouring cells of the larger size
/// over the smaller (1 for uniform).
double max_growth_ratio(const std::vector<double>& s_m);

// ---------------------------------------------------------------------------------------------
// Cartesian blocks

/// Node spacing along one axis of a Cartesian block.
struct AxisSpacing {
  /// Coordinate the nodes cluster toward (a node is placed there); empty = uniform.
  std::optional<double> cluster_at_m;
  /// Size of the cells next to cluster_at_m, m.
  double min_spacing_m = 0;

  static AxisSpacing uniform() { return {}; }
  static AxisSpacing clustered(double at_m, double min_spacing_m) { return {at_m, min_spacing_m}; }
};

/// Default patches of a Cartesian block with the flow along +x.
inline const std::array<std::string, 4> kCartesianPatches = {"inlet", "outlet", "slip", "slip"};

/// Block [x0_m, x1_m] × [y0_m, y1_m] of ni × nj cells. A clustered axis uses geometric
/// stretching away from cluster_at_m on each side of it, the cells split between the two
/// sides so that their growth ratios are as equal as possible (one-sided when cluster_at_m is
/// an end). Throws InputError for an empty range, ni or nj < 1, cluster_at_m outside the
/// range or a min_spacing_m that is not smaller than the uniform spacing.
StructuredBlock cartesian_block(double x0_m, double x1_m, double y0_m, double y1_m, int ni, int nj,
                                const AxisSpacing& x_spacing = {}, const AxisSpacing& y_spacing = {},
                                const std::array<std::string, 4>& side_patch = kCartesianPatches);

// ---------------------------------------------------------------------------------------------
// O-grids

struct OGridOptions {
  std::string name = "o_grid";            ///< block name
  std::string wall_patch = "wall";        ///< side 2 (j-min, on the body)
  std::string farfield_patch = "farfield";  ///< side 3 (j-max, the outer circle)
  double corner_clustering = 1;           ///< see Polygon::resample_by_arclength
  double max_growth_ratio = 1.2;          ///< radial growth ratio the result is checked against
};

/// An O-grid and what was achieved.
struct OGrid {
  StructuredBlock block;
  double growth_ratio_min = 0;     ///< smallest radial geometric ratio over the i-lines
  double growth_ratio_max = 0;     ///< largest one; compare with OGridOptions::max_growth_ratio
  bool growth_ratio_ok = false;    ///< growth_ratio_max ≤ max_growth_ratio
  /// n_radial needed for growth_ratio_max ≤ max_growth_ratio on the longest line.
  int n_radial_for_growth_limit = 0;
};

/// Body-fitted O-grid of n_around × n_radial cells: periodic in i, j = 0 on the body, j =
/// n_radial on the circle of outer_radius_m about the body's area centroid.
///
/// Method (algebraic): the body is resampled by arclength to n_around nodes keeping its sharp
/// corners; i runs clockwise around the body (so that cells are counter-clockwise with j
/// outward) and wall node 0 is the first sharp corner. Outer node i sits at the same fraction
/// of the circle's circumference as wall node i of the body's, starting at the polar angle of
/// wall node 0. Each i-line is the cubic Hermite curve from wall node P (tangent along
/// n = Polygon::outward_normal_at, the bisector at a corner) to outer node Q (tangent along
/// e_r, radial), so it leaves the wall orthogonally and meets the far field radially. Nodes
/// are at arclengths of a geometric distribution along the curve with first size
/// first_cell_height_m. Each layer j ≥ 1 is then redistributed along itself toward the wall's
/// arclength fractions, by a weight d/(d + Δ) of its height d over the mean wall spacing Δ:
/// this fans the lines at convex corners, and leaves near-wall layers (d ≪ Δ) orthogonal.
/// The first cell height is first_cell_height_m up to that small shift.
///
/// Range: bodies star-shaped about their centroid with outer_radius_m a few body sizes; the
/// result is checked and InputError is thrown if any cell is inverted (strongly concave
/// bodies need an elliptic smoother, which is not here).
OGrid o_grid(const Polygon& body, int n_around, int n_radial, double first_cell_height_m,
             double outer_radius_m, const OGridOptions& options = {});

/// Wall-normal height of the first cell for a target y⁺ on a flat plate of length L_m:
///   Re = U L/ν,  C_f = 0.026 Re^(−1/7)  (turbulent flat plate, F. M. White, Fluid Mechanics),
///   u_τ = U √(C_f/2),  y = y⁺ ν/u_τ.
/// An estimate for setting up grids; the y⁺ reached depends on the local wall shear.
double first_cell_height_for_yplus(double yplus, double U_mps, double L_m, double nu_m2ps);

// ---------------------------------------------------------------------------------------------
// Quality

struct BlockQuality {
  double min_area_m2 = 0;       ///< smallest cell area (shoelace)
  double max_aspect_ratio = 0;  ///< max over cells of the longer over the shorter mean side length
  double max_skew_deg = 0;      ///< max over cell corners of |corner angle − 90°|
  double max_growth_ratio = 0;  ///< max ratio of neighbouring edge lengths along grid lines
  int inverted_cells = 0;       ///< cells with a non-positive corner (triangle) area
};

/// Quality of a block; growth ratios wrap around the seam of a periodic_i block.
BlockQuality quality(const StructuredBlock& block);

/// Cell areas (shoelace), m², cell (i, j) at i + ni j.
std::vector<double> cell_areas_m2(const StructuredBlock& block);

/// Writes the block as an ASCII VTK XML StructuredGrid (.vts, z = 0) with the cell area as
/// cell data, for inspection in ParaView. Throws IoError if the file cannot be written.
void write_vts(const StructuredBlock& block, const std::filesystem::path& path);

}  // namespace panto::hifi
