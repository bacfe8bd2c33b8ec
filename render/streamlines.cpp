#include "render/streamlines.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "core/error.h"

namespace panto::render {

std::string to_string(StreamlineStop stop) {
  switch (stop) {
    case StreamlineStop::kLeftGrid: return "left_grid";
    case StreamlineStop::kHole: return "hole";
    case StreamlineStop::kStagnation: return "stagnation";
    case StreamlineStop::kMaxSteps: return "max_steps";
    case StreamlineStop::kMaxLength: return "max_length";
    case StreamlineStop::kSeedOutside: return "seed_outside";
  }
  return "?";
}

template <int Dim>
double Streamline<Dim>::length_m() const {
  double s = 0.0;
  for (std::size_t k = 1; k < points_m.size(); ++k) s += (points_m[k] - points_m[k - 1]).norm();
  return s;
}
template struct Streamline<2>;
template struct Streamline<3>;

// ---------------------------------------------------------------------------------------
// 2D point location

struct VelocitySampler2D::Impl {
  struct BlockData {
    const Block2D* block = nullptr;
    std::vector<double> u, v;  // node values
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int nbx = 1, nby = 1;
    double bin_dx = 1, bin_dy = 1;
    std::vector<std::vector<int>> bins;  // cell indices per bin
    std::vector<double> cell_size;
  };
  std::vector<BlockData> blocks;

  // Local coordinates (s, t) of p in cell c by Newton on the bilinear map.
  static bool locate_in_cell(const BlockData& b, int c, const Eigen::Vector2d& p, double& s, double& t) {
    const Block2D& blk = *b.block;
    const int ci = c % (blk.ni - 1), cj = c / (blk.ni - 1);
    const int n0 = blk.node(ci, cj), n1 = blk.node(ci + 1, cj), n2 = blk.node(ci + 1, cj + 1),
              n3 = blk.node(ci, cj + 1);
    const double X[4] = {blk.x_m[n0], blk.x_m[n1], blk.x_m[n2], blk.x_m[n3]};
    const double Y[4] = {blk.y_m[n0], blk.y_m[n1], blk.y_m[n2], blk.y_m[n3]};
    const double xmin = std::min({X[0], X[1], X[2], X[3]}), xmax = std::max({X[0], X[1], X[2], X[3]});
    const double ymin = std::min({Y[0], Y[1], Y[2], Y[3]}), ymax = std::max({Y[0], Y[1], Y[2], Y[3]});
    const double pad = 1e-9 * (xmax - xmin + ymax - ymin);
    if (p.x() < xmin - pad || p.x() > xmax + pad || p.y() < ymin - pad || p.y() > ymax + pad) return false;
    s = 0.5;
    t = 0.5;
    for (int it = 0; it < 12; ++it) {
      const double fx = (1 - s) * (1 - t) * X[0] + s * (1 - t) * X[1] + s * t * X[2] + (1 - s) * t * X[3] - p.x();
      const double fy = (1 - s) * (1 - t) * Y[0] + s * (1 - t) * Y[1] + s * t * Y[2] + (1 - s) * t * Y[3] - p.y();
      const double xs = (1 - t) * (X[1] - X[0]) + t * (X[2] - X[3]);
      const double xt = (1 - s) * (X[3] - X[0]) + s * (X[2] - X[1]);
      const double ys = (1 - t) * (Y[1] - Y[0]) + t * (Y[2] - Y[3]);
      const double yt = (1 - s) * (Y[3] - Y[0]) + s * (Y[2] - Y[1]);
      const double det = xs * yt - xt * ys;
      if (det == 0.0) return false;
      const double ds = (fx * yt - fy * xt) / det;
      const double dt = (fy * xs - fx * ys) / det;
      s -= ds;
      t -= dt;
      if (std::abs(ds) + std::abs(dt) < 1e-12) break;
    }
    constexpr double kEps = 1e-9;
    return s >= -kEps && s <= 1 + kEps && t >= -kEps && t <= 1 + kEps;
  }

  // Cell of block b holding p (−1 if none), trying the hint and its neighbours first.
  static int find_cell(const BlockData& b, const Eigen::Vector2d& p, int hint, double& s, double& t) {
    const Block2D& blk = *b.block;
    if (p.x() < b.x0 || p.x() > b.x1 || p.y() < b.y0 || p.y() > b.y1) return -1;
    const int nci = blk.ni - 1, ncj = blk.nj - 1;
    if (hint >= 0) {
      if (locate_in_cell(b, hint, p, s, t)) return hint;
      const int hi = hint % nci, hj = hint / nci;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ci = hi + di, cj = hj + dj;
          if ((di == 0 && dj == 0) || ci < 0 || cj < 0 || ci >= nci || cj >= ncj) continue;
          if (locate_in_cell(b, ci + nci * cj, p, s, t)) return ci + nci * cj;
        }
    }
    const int bx = std::clamp(static_cast<int>((p.x() - b.x0) / b.bin_dx), 0, b.nbx - 1);
    const int by = std::clamp(static_cast<int>((p.y() - b.y0) / b.bin_dy), 0, b.nby - 1);
    for (int c : b.bins[static_cast<std::size_t>(bx + b.nbx * by)])
      if (locate_in_cell(b, c, p, s, t)) return c;
    return -1;
  }
};

VelocitySampler2D::VelocitySampler2D(const Grid2D& grid, const std::string& u_name,
                                     const std::string& v_name)
    : impl_(std::make_unique<Impl>()) {
  for (const Block2D& blk : grid.blocks) {
    blk.validate();
    Impl::BlockData b;
    b.block = &blk;
    b.u = node_values(blk, blk.field(u_name));
    b.v = node_values(blk, blk.field(v_name));
    b.x0 = *std::min_element(blk.x_m.begin(), blk.x_m.end());
    b.x1 = *std::max_element(blk.x_m.begin(), blk.x_m.end());
    b.y0 = *std::min_element(blk.y_m.begin(), blk.y_m.end());
    b.y1 = *std::max_element(blk.y_m.begin(), blk.y_m.end());
    const int n_cells = blk.cells();
    const double aspect = std::max(1e-12, (b.x1 - b.x0)) / std::max(1e-12, (b.y1 - b.y0));
    b.nbx = std::clamp(static_cast<int>(std::sqrt(n_cells * aspect)), 1, 4096);
    b.nby = std::clamp(static_cast<int>(n_cells / double(b.nbx)), 1, 4096);
    b.bin_dx = std::max(1e-300, (b.x1 - b.x0) / b.nbx);
    b.bin_dy = std::max(1e-300, (b.y1 - b.y0) / b.nby);
    b.bins.resize(static_cast<std::size_t>(b.nbx * b.nby));
    b.cell_size.resize(static_cast<std::size_t>(n_cells));
    for (int cj = 0; cj < blk.nj - 1; ++cj)
      for (int ci = 0; ci < blk.ni - 1; ++ci) {
        const int n[4] = {blk.node(ci, cj), blk.node(ci + 1, cj), blk.node(ci + 1, cj + 1), blk.node(ci, cj + 1)};
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for (int k : n) {
          xmin = std::min(xmin, blk.x_m[k]);
          xmax = std::max(xmax, blk.x_m[k]);
          ymin = std::min(ymin, blk.y_m[k]);
          ymax = std::max(ymax, blk.y_m[k]);
        }
        const int c = blk.cell(ci, cj);
        b.cell_size[c] = std::sqrt(std::max(1e-300, (xmax - xmin) * (ymax - ymin)));
        const int bx0 = std::clamp(static_cast<int>((xmin - b.x0) / b.bin_dx), 0, b.nbx - 1);
        const int bx1 = std::clamp(static_cast<int>((xmax - b.x0) / b.bin_dx), 0, b.nbx - 1);
        const int by0 = std::clamp(static_cast<int>((ymin - b.y0) / b.bin_dy), 0, b.nby - 1);
        const int by1 = std::clamp(static_cast<int>((ymax - b.y0) / b.bin_dy), 0, b.nby - 1);
        for (int by = by0; by <= by1; ++by)
          for (int bx = bx0; bx <= bx1; ++bx) b.bins[static_cast<std::size_t>(bx + b.nbx * by)].push_back(c);
      }
    impl_->blocks.push_back(std::move(b));
  }
}

VelocitySampler2D::~VelocitySampler2D() = default;
VelocitySampler2D::VelocitySampler2D(VelocitySampler2D&&) noexcept = default;

VelocitySampler2D::Sample VelocitySampler2D::sample(const Eigen::Vector2d& p, Hint& hint) const {
  Sample out;
  if (hint.last_cell.size() != impl_->blocks.size()) hint.last_cell.assign(impl_->blocks.size(), -1);
  for (std::size_t k = impl_->blocks.size(); k-- > 0;) {
    const Impl::BlockData& b = impl_->blocks[k];
    double s = 0, t = 0;
    const int c = Impl::find_cell(b, p, hint.last_cell[k], s, t);
    if (c < 0) continue;
    hint.last_cell[k] = c;
    const Block2D& blk = *b.block;
    const int ci = c % (blk.ni - 1), cj = c / (blk.ni - 1);
    if (blk.type(ci, cj) == CellType::kHole) {
      out.status = Status::kHole;  // a lower block may still cover it
      continue;
    }
    const int n0 = blk.node(ci, cj), n1 = blk.node(ci + 1, cj), n2 = blk.node(ci + 1, cj + 1),
              n3 = blk.node(ci, cj + 1);
    const double w0 = (1 - s) * (1 - t), w1 = s * (1 - t), w2 = s * t, w3 = (1 - s) * t;
    out.velocity_mps = {w0 * b.u[n0] + w1 * b.u[n1] + w2 * b.u[n2] + w3 * b.u[n3],
                        w0 * b.v[n0] + w1 * b.v[n1] + w2 * b.v[n2] + w3 * b.v[n3]};
    if (!out.velocity_mps.allFinite()) {
      out.status = Status::kHole;
      continue;
    }
    out.status = Status::kOk;
    out.cell_size_m = b.cell_size[c];
    return out;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Integration, shared by 2D and 3D

namespace {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

// Field adaptor result: unit direction (or failure with a stop reason) and cell size.
template <int Dim>
struct Direction {
  bool ok = false;
  StreamlineStop stop = StreamlineStop::kLeftGrid;
  Vec<Dim> dir = Vec<Dim>::Zero();
  double cell_size_m = 0.0;
};

// Longest step, in local cell sizes: the RK stages then sample every cell the step crosses,
// so a line cannot jump over a hole or a body one cell thick.
constexpr double kMaxStepCells = 1.0;

template <int Dim, class Field>
void integrate(Field& field, const Vec<Dim>& seed, double sign, const StreamlineOptions& opt,
               std::vector<Vec<Dim>>& points, StreamlineStop& stop) {
  Direction<Dim> d0 = field(seed);
  if (!d0.ok) {
    stop = d0.stop;
    return;
  }
  double h = opt.initial_step_m > 0 ? opt.initial_step_m : 0.25 * d0.cell_size_m;
  double length = 0.0;
  Vec<Dim> x = seed;
  Direction<Dim> k1 = d0;  // direction at x, carried over from the accepted step
  for (int step = 0; step < opt.max_steps; ++step) {
    const double cell = k1.cell_size_m;
    const double tol = opt.tolerance_m > 0 ? opt.tolerance_m : 1e-3 * cell;
    const double h_min = 1e-3 * cell;
    h = std::min(h, kMaxStepCells * cell);
    // One RK4 step of h from x with first stage k1; false if a stage leaves the field.
    auto rk4 = [&](const Vec<Dim>& x0, const Vec<Dim>& d1, double hh, Vec<Dim>& x_out,
                   StreamlineStop& why) {
      const Direction<Dim> a = field(x0 + 0.5 * hh * sign * d1);
      if (!a.ok) return why = a.stop, false;
      const Direction<Dim> b = field(x0 + 0.5 * hh * sign * a.dir);
      if (!b.ok) return why = b.stop, false;
      const Direction<Dim> c = field(x0 + hh * sign * b.dir);
      if (!c.ok) return why = c.stop, false;
      x_out = x0 + hh * sign / 6.0 * (d1 + 2.0 * a.dir + 2.0 * b.dir + c.dir);
      return true;
    };
    bool accepted = false;
    StreamlineStop why = StreamlineStop::kLeftGrid;
    while (!accepted) {
      Vec<Dim> x_full, x_half, x_two;
      bool ok = rk4(x, k1.dir, h, x_full, why) && rk4(x, k1.dir, 0.5 * h, x_half, why);
      Direction<Dim> km;
      if (ok) {
        km = field(x_half);
        ok = km.ok;
        if (!ok) why = km.stop;
      }
      ok = ok && rk4(x_half, km.dir, 0.5 * h, x_two, why);
      if (!ok) {
        if (h <= h_min) {
          stop = why;
          return;
        }
        h = std::max(h_min, 0.25 * h);
        continue;
      }
      const double err = (x_two - x_full).norm() / 15.0;
      if (err > tol && h > h_min) {
        h = std::max(h_min, h * std::max(0.2, 0.9 * std::pow(tol / err, 0.2)));
        continue;
      }
      const Vec<Dim> x_new = x_two + (x_two - x_full) / 15.0;
      k1 = field(x_new);
      if (k1.ok) {
        x = x_new;
      } else {  // the correction may step just outside, or onto a stagnation point
        x = x_two;
        k1 = field(x);
        if (!k1.ok) {
          points.push_back(x);
          stop = k1.stop;
          return;
        }
      }
      length += h;
      points.push_back(x);
      accepted = true;
      h *= err > 0 ? std::clamp(0.9 * std::pow(tol / err, 0.2), 0.5, 2.0) : 2.0;
    }
    if (length >= opt.max_length_m) {
      stop = StreamlineStop::kMaxLength;
      return;
    }
  }
  stop = StreamlineStop::kMaxSteps;
}

template <int Dim, class Field>
Streamline<Dim> trace_one(Field& field, const Vec<Dim>& seed, const StreamlineOptions& opt) {
  Streamline<Dim> line;
  if (!field(seed).ok) return line;
  std::vector<Vec<Dim>> up, down;
  integrate<Dim>(field, seed, +1.0, opt, down, line.stop_downstream);
  if (opt.both_directions)
    integrate<Dim>(field, seed, -1.0, opt, up, line.stop_upstream);
  else
    line.stop_upstream = StreamlineStop::kMaxSteps;
  line.points_m.reserve(up.size() + 1 + down.size());
  line.points_m.insert(line.points_m.end(), up.rbegin(), up.rend());
  line.points_m.push_back(seed);
  line.points_m.insert(line.points_m.end(), down.begin(), down.end());
  return line;
}

}  // namespace

std::vector<Streamline2D> trace_streamlines(const Grid2D& grid, const std::vector<Eigen::Vector2d>& seeds_m,
                                            const StreamlineOptions& options, const std::string& u_name,
                                            const std::string& v_name) {
  const VelocitySampler2D sampler(grid, u_name, v_name);
  std::vector<Streamline2D> lines(seeds_m.size());
  // Lines are independent and the sampler is read-only: trace them on all cores; each line
  // is the same whatever the thread count.
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t n; (n = next++) < seeds_m.size();) {
      const Eigen::Vector2d& seed = seeds_m[n];
      VelocitySampler2D::Hint hint;
      auto field = [&](const Eigen::Vector2d& p) {
        Direction<2> d;
        const auto s = sampler.sample(p, hint);
        if (s.status != VelocitySampler2D::Status::kOk) {
          d.stop = s.status == VelocitySampler2D::Status::kHole ? StreamlineStop::kHole : StreamlineStop::kLeftGrid;
          return d;
        }
        const double speed = s.velocity_mps.norm();
        if (speed < options.min_speed_mps) {
          d.stop = StreamlineStop::kStagnation;
          return d;
        }
        d.ok = true;
        d.dir = s.velocity_mps / speed;
        d.cell_size_m = s.cell_size_m;
        return d;
      };
      lines[n] = trace_one<2>(field, seed, options);
    }
  };
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(threads, seeds_m.size()); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return lines;
}

std::vector<Streamline3D> trace_streamlines(const UniformGrid3D& grid, const std::vector<Eigen::Vector3d>& seeds_m,
                                            const StreamlineOptions& options, const std::string& u_name,
                                            const std::string& v_name, const std::string& w_name) {
  const Field3D& fu = grid.field(u_name);
  const Field3D& fv = grid.field(v_name);
  const Field3D& fw = grid.field(w_name);
  const double cell = grid.spacing_m.minCoeff();
  auto field = [&](const Eigen::Vector3d& p) {
    Direction<3> d;
    Eigen::Vector3d u;
    if (!grid.sample(fu, p, u[0]) || !grid.sample(fv, p, u[1]) || !grid.sample(fw, p, u[2])) {
      d.stop = StreamlineStop::kLeftGrid;
      return d;
    }
    const double speed = u.norm();
    if (speed < options.min_speed_mps) {
      d.stop = StreamlineStop::kStagnation;
      return d;
    }
    d.ok = true;
    d.dir = u / speed;
    d.cell_size_m = cell;
    return d;
  };
  std::vector<Streamline3D> lines;
  for (const Eigen::Vector3d& seed : seeds_m) lines.push_back(trace_one<3>(field, seed, options));
  return lines;
}

std::vector<Eigen::Vector2d> seeds_on_line(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, int n) {
  std::vector<Eigen::Vector2d> s;
  for (int k = 0; k < n; ++k) s.push_back(a_m + (b_m - a_m) * (n == 1 ? 0.5 : double(k) / (n - 1)));
  return s;
}

std::vector<Eigen::Vector3d> seeds_on_line_3d(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, int n) {
  std::vector<Eigen::Vector3d> s;
  for (int k = 0; k < n; ++k) s.push_back(a_m + (b_m - a_m) * (n == 1 ? 0.5 : double(k) / (n - 1)));
  return s;
}

std::vector<Eigen::Vector2d> seeds_on_grid(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m, int nx, int ny) {
  std::vector<Eigen::Vector2d> s;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      s.emplace_back(lo_m.x() + (hi_m.x() - lo_m.x()) * (i + 0.5) / nx, lo_m.y() + (hi_m.y() - lo_m.y()) * (j + 0.5) / ny);
  return s;
}

}  // namespace panto::render
