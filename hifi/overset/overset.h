// Overset (chimera) assembly of a composite mesh: which cells are solved (field), which are
// interpolated from another component grid (fringe, the receptors) and which are switched off
// (hole), and the interpolation stencils of the receptors.
//
// Model. The composite is one Mesh assembled from the blocks of all component grids (a
// Cartesian background, one body-fitted grid per body); blocks of different components are
// not connected, and a component's outer side that overlaps another grid carries the patch
// name "overset". Each component has a priority (higher wins as donor; the background is the
// lowest) and each body component carries its wall polygons, which cut holes in the OTHER
// components. Assembly, per call:
//   1. hole cutting: a cell whose centre is inside a wall polygon of another component
//      (Polygon::contains) is a hole;
//   2. overlap minimisation: a cell c of a component L whose centre lies in a non-hole cell e
//      of a higher-priority component H, at a distance δ_e from H's overset boundary with
//          δ_e ≥ max((n_f + 2 + m) h_e + (n_f + 1.5 + m) h_c,  f δ_max(H)),   h = √V,
//      becomes a hole (n_f fringe layers, m = overlap_margin_cells, f = overlap_fraction,
//      δ_max(H) the largest δ in H: its thickness). The first bound makes both fringes find
//      field donors: the receptors of L (within n_f L-cells of its holes) have bilinear
//      stencils in H beyond H's own n_f fringe layers, and H's fringe has stencils in L outside
//      L's fringe. The second keeps the overlap a fixed physical width under refinement: with
//      an overlap of a few cells, which shrinks with h, the coupled solution of an elliptic
//      problem amplifies the O(h²) error of linear interpolation like 1/overlap and converges
//      at first order only (Chesshire & Henshaw, J. Comput. Phys. 90 (1990) 1–64; the
//      convergence study of docs/overset.md shows it for this assembly);
//   3. fringe: the n_f layers of non-hole cells around holes, and the n_f layers inward of
//      each overset patch;
//   4. donor search (DonorSearch): for each fringe cell, the cell containing its centre in the other
//      components, highest priority first (equal priority: smaller donor cell first), found by
//      a stencil walk in the donor block's (i, j) cells seeded by the previous assembly's donor,
//      with a uniform bucket grid over cell bounding boxes (built once, queried through the
//      component's rigid pose) where there is no seed or the walk leaves the block.
//      Stencils containing holes are rejected; stencils without fringe cells are preferred over
//      the first one found (a fringe donor makes the receptor depend on
//      another receptor; it is counted in the statistics);
//   5. weights: bilinear in the quadrilateral of the 4 donor-block cell centres around the
//      point (the bilinear map inverted by Newton); where no such quadrilateral exists (next to
//      a wall or a block edge) least-squares linear over the donor cell and its two rings of
//      face neighbours, weighted by 1/r². Both reproduce linear fields exactly and sum to 1.
// Fringe cells without an acceptable stencil are orphans, returned with their location.
//
// Moving grids: move_component rebuilds a component's geometry as the rigid image X_WG of a
// reference mesh; distances to the overset boundary and cell sizes are invariant under it, so
// the assembler computes them once.
//
// Limits: 2D; rigid motion only; the walk works within one block (a multi-block component
// falls back to the bucket search across its block seams); translation-periodic blocks are
// searched as if not periodic; equal priorities get no overlap minimisation between them.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "hifi/linalg/csr_matrix.h"
#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/grid/mesh.h"
#include "hifi/grid/polygon.h"

namespace panto::hifi {

/// Cell type; the integer values are the codes written to output files.
enum class CellType : std::int8_t {
  hole = 0,    ///< not solved; its value is meaningless
  field = 1,   ///< solved by the discretisation
  fringe = 2,  ///< receptor: interpolated from a donor stencil of another component
};

struct OversetComponent {
  std::string name;
  int priority = 0;  ///< higher wins as donor; the background is the lowest
};

struct OversetOptions {
  std::string overset_patch = "overset";  ///< patch name of a component's overlapping outer side
  int fringe_layers = 2;                  ///< n_f: layers around holes and inward of overset patches
  bool minimise_overlap = true;           ///< step 2 of the assembly
  double overlap_margin_cells = 0.5;      ///< m in the overlap-minimisation bound
  /// f in the overlap-minimisation bound: the overlap is at least this fraction of the covering
  /// grid's thickness (0 = as few cells as the stencils need).
  double overlap_fraction = 0.5;
  bool walk = true;                       ///< false: bucket search for every point (a check of the walk)
  int max_walk_steps = 400;               ///< a longer walk falls back to the bucket search
};

/// A fringe cell for which no acceptable donor stencil exists.
struct Orphan {
  int cell = -1;
  Eigen::Vector2d x_m;  ///< its centre
};

struct OversetStats {
  int n_field = 0, n_fringe = 0, n_hole = 0, n_orphan = 0;
  int n_interpolated_donors = 0;  ///< receptors whose stencil contains another fringe cell
  int n_least_squares = 0;        ///< receptors with least-squares (not bilinear) weights
  int n_walks = 0;                ///< point locations done by walking
  int n_bucket_searches = 0;      ///< point locations done with the bucket grid
  int max_walk_steps = 0;
  double time_s = 0;              ///< wall time of the assembly
};

/// The result of one assembly. Receptors are the fringe cells that have a stencil, ascending;
/// receptor k interpolates φ[receptor[k]] = Σ_{s ∈ [stencil_offset[k], stencil_offset[k+1])}
/// stencil_weight[s] φ[stencil_cell[s]].
struct OversetAssembly {
  std::vector<CellType> type;          ///< per cell
  std::vector<int> component;          ///< per cell: the component grid it belongs to
  std::vector<int> receptor;
  std::vector<int> donor_component;    ///< per receptor
  std::vector<int> donor_cell;         ///< per receptor: the cell containing the receptor centre
  std::vector<int> stencil_offset;     ///< receptor.size() + 1 entries
  std::vector<int> stencil_cell;
  std::vector<double> stencil_weight;
  std::vector<Orphan> orphans;
  OversetStats stats;

  /// Cell-type codes for output: 0 hole, 1 field, 2 fringe.
  std::vector<int> type_codes() const;
  /// φ_r = Σ w φ_d for every receptor, in receptor order (with interpolated donors this is one
  /// Gauss–Seidel sweep of the receptor equations).
  void interpolate(std::vector<double>& phi) const;
  void interpolate(std::vector<Eigen::Vector2d>& u) const;
  /// Appends the rows of the cells that are not solved by the discretisation: receptor r gives
  /// φ_r − Σ w_i φ_i = 0; a hole or an orphan h gives φ_h = frozen[h] (0 without `frozen`).
  /// The caller writes the rows of the field cells.
  void append_rows(std::vector<Eigen::Triplet<double>>& triplets, Eigen::VectorXd& rhs,
                   const std::vector<double>* frozen = nullptr) const;
};

/// M with the rows of the cells the discretisation does not solve replaced: receptor r gives
/// x_r − Σ w x_d = 0 (diagonal 1), a hole h gives x_h = b_h (diagonal 1, no entries).
CsrMatrix with_overset_rows(const CsrMatrix& M, const OversetAssembly& a);
/// The same into R, reusing its storage.
void with_overset_rows(const CsrMatrix& M, const OversetAssembly& a, CsrMatrix& R);
/// The right-hand side of those rows: 0 for receptors, the present value x_h for holes.
void set_overset_rhs(const OversetAssembly& a, const std::vector<double>& x, std::vector<double>& b);

/// Multicolour groups for Gauss–Seidel sweeps of an overset matrix A (with_overset_rows of a
/// matrix with the mesh's pattern, `mesh_rows`): no row of a group reads another row of it.
/// `mesh_colour`, a colouring of the mesh's face graph (greedy_colouring of mesh_rows, per
/// cell), already separates every coupling but a receptor's to its donors, whatever the cell
/// types: receptors whose row reads a donor of their colour, or whose colour a receptor that
/// has them as donor shares, take the lowest colour none of their donors, face neighbours and
/// such receptors has. The result is the greedy colouring's where no receptor conflicts, and
/// costs a pass over the receptors' stencils instead of building A + Aᵀ as
/// greedy_colouring_nonsymmetric of A does: a moving body's donors change each step, and so
/// does the colouring (its cost: docs/performance_notes.md, BM_Colouring).
Colouring overset_colouring(const CsrMatrix& A, const OversetAssembly& a, const RowPattern& mesh_rows,
                            const std::vector<int>& mesh_colour);

// κ of OversetCoarseOperator: each receptor tied to its donors half as strongly as to its own
// grid, and its true row scaled by κ s_r. Weaker links leave the grids too loosely coupled on
// the coarse levels, stronger ones let the stand-in stray from the true receptor rows; with
// flexible GMRES and the K-cycle 0.5 takes the fewest pressure iterations of the values tried
// (docs/overset.md, the pressure solve's history; docs/performance_notes.md).
constexpr double kOversetLinkFactor = 0.5;

/// The symmetric stand-in for the overset pressure matrix from which the multigrid takes its
/// coarse levels. The true matrix (with_overset_rows) couples the component grids only through
/// the receptor rows x_r − Σ w x_d = 0, which are not symmetric; a hierarchy built from the
/// field rows alone (each grid with Dirichlet values at its fringe) never couples the grids
/// on its coarse levels, and the Krylov solver has to carry every error that crosses a fringe.
/// Here each receptor keeps its face couplings inside its own grid and is tied to each of its
/// donors by a symmetric link −ℓ_rd = −κ s_r |w_d| / Σ|w|, s_r the sum of the receptor's
/// kept face couplings: a Laplacian on the grids glued at their fringes, an M-matrix, so the
/// aggregation can pair receptors with their donors and the coarse levels span all grids.
/// Faces to holes are dropped; hole rows are identity rows without couplings.
///
/// The pattern depends on the mesh and the assembly only (`build`, once per assembly); `fill`
/// writes the values of a given face matrix into it, so the hierarchy can be set up from the
/// geometric coefficients and updated with each pressure matrix.
class OversetCoarseOperator {
 public:
  void build(const Mesh& mesh, const OversetAssembly& a);
  /// Values from a symmetric face matrix (off-diagonal per internal face, diagonal per cell;
  /// the diagonal is used for field rows only) and the link factor κ.
  void fill(const std::vector<double>& off, const std::vector<double>& diag, double link_factor);
  /// Values from the geometric face coefficients −|S|²/(S·d), the field diagonals made
  /// slightly dominant, and each receptor's links equal (κ s_r / its number of donors): the
  /// matrix the aggregates are chosen from. Rigid motion leaves the coefficients as they are,
  /// and without the interpolation weights the matrix changes only where a receptor's donors
  /// or a cell's type do (OversetPressureHierarchy keeps the hierarchy while no type changes).
  void fill_geometric(const Mesh& mesh, double link_factor);
  const CsrMatrix& matrix() const { return M_; }
  /// The scale of each receptor's row in the stand-in (per receptor, after `fill`): the true
  /// receptor rows x_r − Σ w x_d = b_r are multiplied by it, so that the residuals the
  /// multigrid restricts from them are in the units of the field rows beside them.
  const std::vector<double>& receptor_scale() const { return receptor_scale_; }
  /// Multiplies the receptor rows of A (with_overset_rows) by receptor_scale().
  void scale_receptor_rows(CsrMatrix& A) const;

 private:
  void fill_values(const std::vector<double>& off, const std::vector<double>& diag, double link_factor,
                   bool equal_links);
  CsrMatrix M_;
  const OversetAssembly* a_ = nullptr;
  std::vector<int> face_slot_owner_, face_slot_neighbour_;  ///< per internal face, −1: dropped
  std::vector<int> link_slot_rd_, link_slot_dr_;            ///< per stencil entry
  std::vector<double> face_sum_;                            ///< per receptor, work
  std::vector<double> work_off_, work_diag_;                // work of fill_geometric
  std::vector<int> work_start_, work_cols_, work_fill_;  // work of `build`
  std::vector<char> work_solved_;
  RowPattern mesh_rows_;  ///< the mesh's rows sorted by column (build; the topology's, kept)
  std::vector<double> receptor_scale_;
};

/// A composite mesh and the component of each of its blocks.
struct CompositeMesh {
  Mesh mesh;
  std::vector<int> block_component;
};

/// Assembles the blocks of all components into one mesh (blocks listed per component).
/// Throws InputError if blocks of two components end up connected (coincident unnamed sides).
CompositeMesh composite_mesh(const std::vector<std::vector<StructuredBlock>>& blocks_per_component);

/// Sets the geometry of component `component` in `mesh` (cell centres, faces, patch faces,
/// block nodes) to the rigid image X_WG of the same cells in `reference`, the mesh at the pose
/// in which the component's grid was generated. Cell areas and interpolation weights are
/// invariant. `mesh` and `reference` must have the same blocks.
void move_component(const Mesh& reference, const std::vector<int>& block_component, int component,
                    const Eigen::Isometry2d& X_WG, Mesh& mesh);

/// The polygon moved rigidly by X_WG.
Polygon transformed(const Polygon& polygon_G, const Eigen::Isometry2d& X_WG);

/// Assembles overset systems for one composite topology. Construction precomputes what rigid
/// motion does not change (adjacency, overset-boundary distances, cell sizes, the fringe layers
/// along overset patches).
class OversetAssembler {
 public:
  /// Throws InputError if block_component does not have one entry per mesh block in
  /// [0, components.size()), or fringe_layers < 1.
  OversetAssembler(const Mesh& mesh, std::vector<int> block_component, std::vector<OversetComponent> components,
                   OversetOptions options = {});

  /// walls_W[k]: the wall polygons of component k in its current position (may be empty).
  /// `mesh` is the composite at the current poses; `previous`, if given, seeds the donor walks.
  /// Throws InputError if walls_W does not have one entry per component.
  OversetAssembly assemble(const Mesh& mesh, const std::vector<std::vector<Polygon>>& walls_W,
                           const OversetAssembly* previous = nullptr) const;

  int component_of_cell(int cell) const { return cell_component_[std::size_t(cell)]; }
  /// Distance of the cell centre from its component's overset boundary, m (∞ without one).
  double overset_distance_m(int cell) const { return delta_m_[std::size_t(cell)]; }
  const std::vector<OversetComponent>& components() const { return components_; }
  const OversetOptions& options() const { return options_; }

 private:
  std::vector<int> block_component_;
  std::vector<OversetComponent> components_;
  OversetOptions options_;
  int n_cells_ = 0;
  std::vector<int> cell_component_, cell_block_;
  std::vector<int> adjacency_offset_, adjacency_;  ///< face neighbours, CSR
  std::vector<double> delta_m_, h_m_;
  std::vector<double> thickness_m_;                ///< per component: largest delta_m_
  std::vector<char> overset_fringe_;               ///< within fringe_layers of an overset patch
  std::vector<std::vector<int>> component_blocks_;
  struct Search;  ///< bucket grids and pose anchors, in the frame of the construction mesh
  std::shared_ptr<const Search> search_;
  friend class DonorSearch;
};

/// Largest donor stencil: a cell, its face neighbours and theirs (least squares).
constexpr int kMaxDonorStencil = 16;

/// Interpolation at a point from the cells of one component grid:
/// φ(p) ≈ Σ_{k < n} weight[k] φ[cell[k]], Σ weight = 1, exact for linear φ.
struct DonorStencil {
  bool valid = false;          ///< false: no acceptable stencil
  bool least_squares = false;  ///< least-squares (not bilinear) weights
  int n = 0;
  int n_fringe = 0;            ///< fringe cells among cell[0, n)
  std::array<int, kMaxDonorStencil> cell{};
  std::array<double, kMaxDonorStencil> weight{};
};

/// Steps 4–5 of the assembly for any point: locating a point in a component grid at its
/// current pose, and the interpolation stencil there, given the cells' types (holes are never
/// in a stencil). The assembly uses it for its receptors; samplers of the flow on other points
/// use it so that a point is interpolated by the same rule as a receptor.
///
/// It references the assembler, `mesh` and `type` (it copies none of them): they must outlive
/// it, and `mesh` must not move while it is used (the component poses are read at construction).
/// The const member functions may be called from several threads at once (with distinct
/// `stats`, or none).
class DonorSearch {
 public:
  /// `mesh`: the assembler's composite at the current poses; `type`: one entry per cell.
  DonorSearch(const OversetAssembler& assembler, const Mesh& mesh, const std::vector<CellType>& type);

  /// False if p_W lies outside the bounding box of component k's grid: no cell of k contains it.
  bool may_contain(int component, const Eigen::Vector2d& p_W) const;
  /// The cell of component k whose quadrilateral contains p_W (edges included), or −1. A
  /// stencil walk in the (i, j) cells of `seed`'s block when `seed` is a cell of k (a previous
  /// answer for a nearby point), else, or where the walk leaves the block, the bucket grid.
  /// With trust_overset_exit a walk leaving through an overset side answers −1 at once: use it
  /// only where a false "outside" is harmless (the walk is greedy; a concave block can fool it).
  /// Counts walks and bucket searches in `stats` if given.
  int locate(int component, const Eigen::Vector2d& p_W, int seed, bool trust_overset_exit,
             OversetStats* stats = nullptr) const;
  /// The stencil at p_W in the grid of `donor_cell`, a cell that contains p_W (locate): the
  /// bilinear weights in a quadrilateral of 4 block-cell centres around p_W without holes
  /// (fewest fringe cells first); else least squares over the donor cell and its two rings of
  /// face neighbours, field cells only, then any non-hole cells. Invalid if none exists.
  DonorStencil stencil(int donor_cell, const Eigen::Vector2d& p_W) const;

 private:
  void block_ij(int cell, int& block, int& i, int& j) const;
  int walk(int seed, const Eigen::Vector2d& p_W, bool& left_through_overset, OversetStats* stats) const;
  int bucket_find(int component, const Eigen::Vector2d& p_W, OversetStats* stats) const;
  bool least_squares_at(int donor_cell, const Eigen::Vector2d& p_W, bool field_only, DonorStencil& s) const;

  const OversetAssembler& as_;
  const Mesh& mesh_;
  const std::vector<CellType>& type_;
  std::vector<Eigen::Isometry2d> X_RW_;  ///< per component: world → construction-mesh frame
};

}  // namespace panto::hifi
