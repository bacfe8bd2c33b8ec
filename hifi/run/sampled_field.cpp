#include "hifi/run/sampled_field.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/vtk.h"
#include "hifi/linalg/csr_matrix.h"
#include "hifi/flow/derived_fields.h"

namespace panto::hifi {

namespace {

using Vec = Eigen::Vector2d;

constexpr int kMaxRasterPoints = 65536;  // per direction

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// A wall polygon with its bounding box, so most points skip the winding test.
struct Wall {
  Eigen::AlignedBox2d box;
  const Polygon* polygon = nullptr;
};

// The stencils a row of points found, appended to the sampler's arrays in row order.
struct RowResult {
  std::vector<int> count, cell;
  std::vector<double> weight;
  OversetStats stats;
  int n_least_squares = 0;
};

}  // namespace

void RasterSpec::validate(const std::string& what) const {
  if (!(std::isfinite(x0_m) && std::isfinite(x1_m) && x0_m < x1_m))
    throw InputError(what + ".x_m", "[" + g17(x0_m) + ", " + g17(x1_m) + "]", "expected finite x0 < x1");
  if (!(std::isfinite(y0_m) && std::isfinite(y1_m) && y0_m < y1_m))
    throw InputError(what + ".y_m", "[" + g17(y0_m) + ", " + g17(y1_m) + "]", "expected finite y0 < y1");
  if (nx < 1 || ny < 1 || nx > kMaxRasterPoints || ny > kMaxRasterPoints)
    throw InputError(what + ".points", "[" + std::to_string(nx) + ", " + std::to_string(ny) + "]",
                     "expected 1 to " + std::to_string(kMaxRasterPoints) + " points along x and y");
}

FieldSampler::FieldSampler(RasterSpec spec, const OversetAssembler& assembler)
    : spec_(spec), assembler_(assembler) {
  spec_.validate("raster");
  const auto& comps = assembler_.components();
  order_.resize(comps.size());
  for (std::size_t k = 0; k < comps.size(); ++k) order_[k] = int(k);
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return comps[std::size_t(a)].priority > comps[std::size_t(b)].priority; });
  const auto n = std::size_t(spec_.size());
  mask_.assign(n, SampleMask::uncovered);
  owner_.assign(n, -1);
  offset_.assign(n + 1, 0);
  last_cell_.assign(n * comps.size(), -1);
}

// A walk that leaves a component through an overset face has the point outside that face's
// line; if every node of the component lies inside the line of every one of its overset faces
// (an O-grid's outer circle), the point is outside the component, and the bucket search that
// would confirm it is skipped. Rigid motion keeps the property: computed once.
std::vector<char> FieldSampler::supporting_overset_sides(const Mesh& mesh) const {
  const std::size_t nc = assembler_.components().size();
  std::vector<char> trust(nc, 0);
  const Patch* patch = mesh.patch(assembler_.options().overset_patch);
  if (!patch) return trust;
  std::vector<Eigen::AlignedBox2d> box(nc);
  std::vector<std::vector<int>> blocks(nc);
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) {
    const auto k = std::size_t(assembler_.component_of_cell(mesh.block_offset[b]));
    blocks[k].push_back(int(b));
    for (const auto& x : mesh.blocks[b].nodes) box[k].extend(x);
  }
  std::vector<char> has_face(nc, 0);
  trust.assign(nc, 1);
  for (std::size_t f = 0; f < patch->size(); ++f) {
    const auto k = std::size_t(assembler_.component_of_cell(patch->cell[f]));
    has_face[k] = 1;
    if (!trust[k]) continue;
    const Vec n = patch->Sf[f].normalized();
    const double tol = 1e-9 * box[k].sizes().norm();
    for (int b : blocks[k]) {
      for (const auto& x : mesh.blocks[std::size_t(b)].nodes)
        if ((x - patch->Cf[f]).dot(n) > tol) {
          trust[k] = 0;
          break;
        }
      if (!trust[k]) break;
    }
  }
  for (std::size_t k = 0; k < nc; ++k) trust[k] = trust[k] && has_face[k];
  return trust;
}

void FieldSampler::update(const Mesh& mesh, const OversetAssembly& assembly,
                          const std::vector<std::vector<Polygon>>& walls_W) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& comps = assembler_.components();
  const std::size_t nc = comps.size();
  if (walls_W.size() != nc)
    throw InputError("sampler walls", std::to_string(walls_W.size()) + " lists",
                     "expected one per component (" + std::to_string(nc) + ")");
  PANTO_CHECK(assembly.type.size() == std::size_t(mesh.n_cells), "the assembly is not one of this mesh");
  if (trust_exit_.empty()) trust_exit_ = supporting_overset_sides(mesh);
  live_ = assembly.type;
  for (const Orphan& o : assembly.orphans) live_[std::size_t(o.cell)] = CellType::hole;
  const DonorSearch search(assembler_, mesh, live_);

  std::vector<Wall> walls;
  for (const auto& list : walls_W)
    for (const auto& poly : list) {
      Wall w;
      for (const auto& x : poly.points) w.box.extend(x);
      w.polygon = &poly;
      walls.push_back(w);
    }

  const int nx = spec_.nx, ny = spec_.ny;
  std::vector<RowResult> rows(static_cast<std::size_t>(ny));
  parallel_for(0, ny, [&](int j) {
    RowResult& row = rows[std::size_t(j)];
    row.count.assign(std::size_t(nx), 0);
    std::vector<int> row_cell(nc, -1);  // per component: the cell found for the previous point of the row
    for (int i = 0; i < nx; ++i) {
      const auto k = std::size_t(spec_.index(i, j));
      const Vec p = spec_.point_m(i, j);
      owner_[k] = -1;
      bool in_body = false;
      for (const Wall& w : walls)
        if (w.box.contains(p) && w.polygon->contains(p)) {
          in_body = true;
          break;
        }
      if (in_body) {
        mask_[k] = SampleMask::body;
        continue;
      }
      DonorStencil best;
      int best_cell = -1, best_owner = -1;
      for (std::size_t g = 0; g < order_.size() && best_owner < 0;) {
        std::size_t g_end = g;
        while (g_end < order_.size() &&
               comps[std::size_t(order_[g_end])].priority == comps[std::size_t(order_[g])].priority)
          ++g_end;
        for (std::size_t h = g; h < g_end; ++h) {
          const int H = order_[h];
          int& cached = last_cell_[k * nc + std::size_t(H)];
          if (!search.may_contain(H, p)) {
            cached = -1;
            continue;
          }
          const int seed = cached >= 0 ? cached : row_cell[std::size_t(H)];
          const int e = search.locate(H, p, seed, trust_exit_[std::size_t(H)], &row.stats);
          cached = e;
          if (e >= 0) row_cell[std::size_t(H)] = e;
          if (e < 0 || live_[std::size_t(e)] == CellType::hole) continue;
          if (best_owner >= 0 && !(mesh.V[std::size_t(e)] < mesh.V[std::size_t(best_cell)])) continue;
          const DonorStencil s = search.stencil(e, p);
          if (!s.valid) continue;
          best = s;
          best_cell = e;
          best_owner = H;
        }
        g = g_end;
      }
      if (best_owner < 0) {
        mask_[k] = SampleMask::uncovered;
        continue;
      }
      mask_[k] = SampleMask::flow;
      owner_[k] = best_owner;
      row.count[std::size_t(i)] = best.n;
      row.n_least_squares += best.least_squares;
      for (int s = 0; s < best.n; ++s) {
        row.cell.push_back(best.cell[std::size_t(s)]);
        row.weight.push_back(best.weight[std::size_t(s)]);
      }
    }
  }, /*chunk=*/4);

  stats_ = SamplerStats{};
  offset_.assign(std::size_t(spec_.size()) + 1, 0);
  cell_.clear();
  weight_.clear();
  for (int j = 0; j < ny; ++j) {
    const RowResult& row = rows[std::size_t(j)];
    for (int i = 0; i < nx; ++i) {
      const auto k = std::size_t(spec_.index(i, j));
      offset_[k + 1] = offset_[k] + row.count[std::size_t(i)];
    }
    cell_.insert(cell_.end(), row.cell.begin(), row.cell.end());
    weight_.insert(weight_.end(), row.weight.begin(), row.weight.end());
    stats_.n_walks += row.stats.n_walks;
    stats_.n_bucket_searches += row.stats.n_bucket_searches;
    stats_.max_walk_steps = std::max(stats_.max_walk_steps, row.stats.max_walk_steps);
    stats_.n_least_squares += row.n_least_squares;
  }
  for (const SampleMask m : mask_) {
    stats_.n_flow += m == SampleMask::flow;
    stats_.n_body += m == SampleMask::body;
    stats_.n_uncovered += m == SampleMask::uncovered;
  }
  stats_.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void FieldSampler::sample(const std::vector<double>& phi, std::vector<double>& out) const {
  PANTO_CHECK(!live_.empty(), "FieldSampler::sample before update");
  PANTO_CHECK(phi.size() == live_.size(), "cell field of another mesh");
  out.resize(mask_.size());
  for (std::size_t k = 0; k < mask_.size(); ++k) {
    double v = 0;
    for (int s = offset_[k]; s < offset_[k + 1]; ++s) v += weight_[std::size_t(s)] * phi[std::size_t(cell_[std::size_t(s)])];
    out[k] = v;
  }
}

std::vector<double> FieldSampler::sample(const std::vector<double>& phi) const {
  std::vector<double> out;
  sample(phi, out);
  return out;
}

// ---------------------------------------------------------------------------------------------

const SampledField* SampledFrame::field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

SampledFrame sample_flow(const FieldSampler& sampler, double time_s, long step, const std::vector<double>& u,
                         const std::vector<double>& v, const std::vector<double>& p,
                         const std::vector<Eigen::Matrix2d>& grad_U) {
  PANTO_CHECK(u.size() == v.size() && u.size() == p.size() && u.size() == grad_U.size(),
              "flow fields of different sizes");
  std::vector<double> vort, Q;
  derived_fields(grad_U, vort, Q);
  SampledFrame f;
  f.time_s = time_s;
  f.step = step;
  f.spec = sampler.spec();
  f.mask = sampler.mask();
  for (const auto& [name, cells] : {std::pair<const char*, const std::vector<double>*>{"u_mps", &u},
                                    {"v_mps", &v},
                                    {"p_m2ps2", &p},
                                    {"vorticity_1ps", &vort},
                                    {"Q_1ps2", &Q}})
    f.fields.push_back({name, sampler.sample(*cells)});
  std::vector<double> owner(sampler.owner().begin(), sampler.owner().end());
  f.fields.push_back({"owner", std::move(owner)});
  return f;
}

SampledFrame sample_flow(const FieldSampler& sampler, const FlowSolver& flow, long step) {
  return sample_flow(sampler, flow.time_s(), step, flow.u(), flow.v(), flow.p(), flow.velocity_gradient());
}

void write_sampled_frame(const std::filesystem::path& path, const SampledFrame& frame) {
  const RasterSpec& s = frame.spec;
  s.validate("sampled frame raster");
  PANTO_CHECK(frame.mask.size() == std::size_t(s.size()), "frame mask size");
  std::vector<VtiField> fields;
  for (const auto& f : frame.fields) {
    if (f.name == "mask") throw InputError("sampled frame field name", "\"mask\"", "expected a name other than the mask's");
    fields.push_back({f.name, f.values, f.name == "owner" ? VtiType::int8 : VtiType::float32});
  }
  std::vector<double> mask(frame.mask.size());
  for (std::size_t k = 0; k < mask.size(); ++k) mask[k] = double(int(frame.mask[k]));
  fields.push_back({"mask", std::move(mask), VtiType::uint8});
  write_vti(path, s.point_m(0, 0), {s.dx_m(), s.dy_m()}, s.nx, s.ny, fields,
            {{"TimeValue", {frame.time_s}}, {"step", {double(frame.step)}}, {"window_m", {s.x0_m, s.x1_m, s.y0_m, s.y1_m}}});
}

SampledFrame read_sampled_frame(const std::filesystem::path& path) {
  VtiImage img = read_vti(path);
  auto fail = [&](const std::string& what) { return InputError(path.string() + ": " + what); };
  const VtiMetadata* t = img.meta("TimeValue");
  const VtiMetadata* step = img.meta("step");
  const VtiMetadata* window = img.meta("window_m");
  if (!t || !step || !window || window->values.size() != 4)
    throw fail("expected FieldData TimeValue, step and window_m (4 values): not a sampled frame");
  SampledFrame f;
  f.time_s = t->values[0];
  f.step = long(step->values[0]);
  f.spec = {window->values[0], window->values[1], window->values[2], window->values[3], img.nx, img.ny};
  try {
    f.spec.validate("window_m");
  } catch (const InputError& e) {
    throw fail(e.what());
  }
  const double tol = 1e-9;
  if (std::abs(img.spacing_m.x() - f.spec.dx_m()) > tol * std::abs(f.spec.dx_m()) ||
      std::abs(img.spacing_m.y() - f.spec.dy_m()) > tol * std::abs(f.spec.dy_m()))
    throw fail("Spacing disagrees with window_m and the number of points");
  bool has_mask = false;
  for (auto& field : img.fields) {
    if (field.name == "mask") {
      has_mask = true;
      f.mask.resize(field.values.size());
      for (std::size_t k = 0; k < field.values.size(); ++k) {
        const double m = field.values[k];
        if (!(m == 0 || m == 1 || m == 2)) throw fail("mask[" + std::to_string(k) + "] = " + g17(m) + ": expected 0, 1 or 2");
        f.mask[k] = SampleMask(int(m));
      }
      continue;
    }
    f.fields.push_back({std::move(field.name), std::move(field.values)});
  }
  if (!has_mask) throw fail("no point array \"mask\": not a sampled frame");
  return f;
}

}  // namespace panto::hifi
