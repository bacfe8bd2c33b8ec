// Plain-data 2D flow fields on structured curvilinear blocks, possibly overlapping (overset).
//
// A block is an ni × nj array of nodes with coordinates (x_m, y_m), node index i + ni·j.
// Cells are the (ni-1) × (nj-1) quadrilaterals between nodes. Each cell has a type
// (field / fringe / hole, as an overset assembler writes it); hole cells carry no data and
// are neither drawn nor entered by streamlines. Blocks later in the list lie on top:
// a component grid follows the background grid it is overset on. Fields live on nodes or
// cells. Nothing here knows of a CFD solver: a hifi run or a test fills these structs.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace panto::render {

enum class FieldLocation { kNode, kCell };

enum class CellType : std::int8_t { kHole = 0, kField = 1, kFringe = 2 };

struct Field2D {
  std::string name;  ///< e.g. "u_mps", "p_Pa"; the name ends in its unit
  FieldLocation location = FieldLocation::kNode;
  std::vector<double> values;
};

struct Block2D {
  std::string name;
  int ni = 0, nj = 0;          ///< nodes in i and j
  std::vector<double> x_m;     ///< node x, size ni·nj
  std::vector<double> y_m;     ///< node y, size ni·nj
  std::vector<CellType> cell_type;  ///< size (ni-1)(nj-1), or empty: every cell is a field cell
  std::vector<Field2D> fields;

  int node(int i, int j) const { return i + ni * j; }
  int cell(int i, int j) const { return i + (ni - 1) * j; }
  int cells() const { return (ni - 1) * (nj - 1); }
  CellType type(int ci, int cj) const {
    return cell_type.empty() ? CellType::kField : cell_type[static_cast<std::size_t>(cell(ci, cj))];
  }
  bool has(const std::string& field_name) const;
  /// Throws panto::InputError naming the block, the field and the fields present.
  const Field2D& field(const std::string& field_name) const;
  /// Adds or replaces a field.
  void set_field(Field2D f);
  /// Throws panto::InputError for inconsistent sizes (names block, member, size, expected).
  void validate() const;
};

/// Overset set of blocks; later blocks are drawn over earlier ones.
struct Grid2D {
  std::vector<Block2D> blocks;
  /// Bounding box (xmin, ymin, xmax, ymax) over all nodes.
  Eigen::Vector4d bounds_m() const;
};

/// Regular Cartesian block over [x0, x1] × [y0, y1] with ni × nj nodes.
Block2D make_cartesian_block(const std::string& name, double x0_m, double x1_m, double y0_m,
                             double y1_m, int ni, int nj);

/// Node values of a field: cell values are averaged over the non-hole cells around a node.
std::vector<double> node_values(const Block2D& block, const Field2D& field);

/// From node or cell velocity fields `u_name`, `v_name` adds node fields
/// "velocity_magnitude_mps", "vorticity_1ps" (ω = ∂v/∂x − ∂u/∂y) and
/// "q_criterion_1ps2" (Q = ½(‖Ω‖² − ‖S‖²) = −½(u_x² + 2 u_y v_x + v_y²), Hunt et al. 1988).
/// Derivatives: second-order central differences in (i, j), one-sided at block edges,
/// mapped to (x, y) with the inverse Jacobian of the curvilinear mapping.
void add_derived_fields(Block2D& block, const std::string& u_name = "u_mps",
                        const std::string& v_name = "v_mps");

}  // namespace panto::render
