#include "hifi/grid/grid_gen.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

void check_finite_positive(const std::string& field, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw InputError(field, num(v), "must be finite and > 0");
}

// Bisection of an increasing f on [lo, hi] with f(lo) ≤ 0 ≤ f(hi), to the last bit.
template <class F>
double bisect(F f, double lo, double hi) {
  for (int it = 0; it < 2000; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Fraction of the length in the first cell of the one-sided tanh distribution:
// 1 + tanh(δ(ξ − 1))/tanh δ written as sinh(δξ)/(cosh(δ(1 − ξ)) sinh δ), free of cancellation.
double tanh_one_sided(double delta, double xi) {
  return std::sinh(delta * xi) / (std::cosh(delta * (1 - xi)) * std::sinh(delta));
}

// Vinokur's two-sided u(ξ) = ½[1 + tanh(δ(ξ − ½))/tanh(δ/2)] = sinh(δξ)/(2 cosh(δ(ξ − ½)) sinh(δ/2)).
double tanh_two_sided_u(double delta, double xi) {
  return std::sinh(delta * xi) / (2 * std::cosh(delta * (xi - 0.5)) * std::sinh(delta / 2));
}

// Points and derivative of the cubic Hermite curve with end points p, q and end tangents tp, tq.
struct Hermite {
  Vec p, tp, q, tq;
  Vec at(double t) const {
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p + (t3 - 2 * t2 + t) * tp + (-2 * t3 + 3 * t2) * q + (t3 - t2) * tq;
  }
  Vec d(double t) const {
    const double t2 = t * t;
    return (6 * t2 - 6 * t) * p + (3 * t2 - 4 * t + 1) * tp + (-6 * t2 + 6 * t) * q + (3 * t2 - 2 * t) * tq;
  }
  // Arclength from a to b by 5-point Gauss–Legendre.
  double length(double a, double b) const {
    static constexpr double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
    static constexpr double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891, 0.2369268850561891};
    const double m = 0.5 * (a + b), h = 0.5 * (b - a);
    double s = 0;
    for (int k = 0; k < 5; ++k) s += w[k] * d(m + h * x[k]).norm();
    return s * h;
  }
};

// Inverts the arclength of a Hermite curve: table on kTable subintervals, then Newton.
class ArclengthParam {
 public:
  static constexpr int kTable = 64;
  explicit ArclengthParam(const Hermite& c) : c_(c), s_(kTable + 1, 0.0) {
    for (int k = 0; k < kTable; ++k) s_[k + 1] = s_[k] + c_.length(t(k), t(k + 1));
  }
  double total() const { return s_.back(); }
  Vec point_at_arclength(double s) const {
    const int k = std::clamp(int(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1, 0, kTable - 1);
    double tt = t(k) + (s - s_[k]) / (s_[k + 1] - s_[k]) * (t(k + 1) - t(k));
    for (int it = 0; it < 8; ++it) {
      const double speed = c_.d(tt).norm();
      if (speed == 0) break;
      const double step = (s_[k] + c_.length(t(k), tt) - s) / speed;
      tt = std::clamp(tt - step, t(k), t(k + 1));
      if (std::abs(step) < 1e-16) break;
    }
    return c_.at(tt);
  }

 private:
  static double t(int k) { return double(k) / kTable; }
  Hermite c_;
  std::vector<double> s_;
};

std::vector<double> axis_nodes(const std::string& axis, double a, double b, int n, const AxisSpacing& sp) {
  std::vector<double> x(std::size_t(n) + 1);
  const double span = b - a;
  if (!sp.cluster_at_m) {
    for (int k = 0; k <= n; ++k) x[std::size_t(k)] = a + span * k / n;
    x.back() = b;
    return x;
  }
  const double c = *sp.cluster_at_m, h = sp.min_spacing_m;
  if (!(c >= a && c <= b))
    throw InputError(axis + "_spacing.cluster_at_m", num(c), "must be in [" + num(a) + ", " + num(b) + "]");
  if (!(h > 0) || !(h < span / n))
    throw InputError(axis + "_spacing.min_spacing_m", num(h),
                     "must be > 0 and < the uniform spacing " + num(span / n));
  const double tol = 1e-12 * span;
  if (c - a <= tol || b - c <= tol) {
    const auto s = stretched_distribution(span, n, h);
    for (int k = 0; k <= n; ++k)
      x[std::size_t(k)] = c - a <= tol ? a + s[std::size_t(k)] : b - s[std::size_t(n - k)];
    x.front() = a;
    x.back() = b;
    return x;
  }
  const double left = c - a, right = b - c;
  int best_k = -1;
  double best_r = std::numeric_limits<double>::infinity();
  for (int k = 2; k <= n - 2; ++k) {
    if (h * k >= left || h * (n - k) >= right) continue;
    const double r = std::max(geometric_growth_ratio(left, k, h), geometric_growth_ratio(right, n - k, h));
    if (r < best_r) best_r = r, best_k = k;
  }
  if (best_k < 0)
    throw InputError(axis + "_spacing.min_spacing_m", num(h),
                     "leaves no split of the " + std::to_string(n) + " cells about " + num(c) +
                         " with both sides growing away from it (needs ≥ 2 cells a side)");
  const auto sl = stretched_distribution(left, best_k, h), sr = stretched_distribution(right, n - best_k, h);
  for (int k = 0; k <= best_k; ++k) x[std::size_t(k)] = c - sl[std::size_t(best_k - k)];
  for (int k = 1; k <= n - best_k; ++k) x[std::size_t(best_k + k)] = c + sr[std::size_t(k)];
  x.front() = a;
  x[std::size_t(best_k)] = c;
  x.back() = b;
  return x;
}

Vec corner(const StructuredBlock& b, int i, int j, int k) {
  static constexpr int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
  return b.node(i + di[k], j + dj[k]);
}

// End-tangent lengths of the O-grid i-lines as fractions of |Q − P|. Full-length tangents
// keep neighbouring lines parallel far from the wall, which concentrates a corner's fan in one
// cell; these shorter ones gave the smallest growth ratios over square and bar sections.
constexpr double kWallTangent = 0.4, kOuterTangent = 0.5;

// Point at chord arclength s along the closed curve through pts (cum: cumulative chord lengths,
// cum[n] = total), by Catmull–Rom interpolation with chord-length tangents.
Vec closed_curve_at(const std::vector<Vec>& pts, const std::vector<double>& cum, double s) {
  const int n = int(pts.size());
  const double total = cum[std::size_t(n)];
  s = std::fmod(std::fmod(s, total) + total, total);
  const int k = std::clamp(int(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1, 0, n - 1);
  auto P = [&](int q) { return pts[std::size_t(((q % n) + n) % n)]; };
  auto len = [&](int q) { return (P(q + 1) - P(q)).norm(); };
  const double h0 = len(k - 1), h1 = len(k), h2 = len(k + 1);
  const Vec m0 = (P(k + 1) - P(k - 1)) / (h0 + h1) * h1, m1 = (P(k + 2) - P(k)) / (h1 + h2) * h1;
  const double t = (s - cum[std::size_t(k)]) / h1, t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * P(k) + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * P(k + 1) + (t3 - t2) * m1;
}

// The Hermite i-lines leave the wall along the normals, so at a convex corner the cell on the
// corner line widens with height while its neighbours stay parallel. Along each layer j the
// nodes are moved toward the wall's arclength fractions of the layer's own length, by a weight
// w = d/(d + Δ) that grows with the height d of the layer (Δ: mean wall spacing): the corner
// excess is shared out by all cells of the layer, which fans the lines, and the near-wall
// layers, where w ≪ 1, stay orthogonal. Both distributions are increasing, so their blend is.
void redistribute_layers(StructuredBlock& b, const std::vector<double>& sigma_wall, double wall_spacing_m) {
  const int n = b.ni;
  const double wall_length = [&] {
    double l = 0;
    for (int i = 0; i < n; ++i) l += (b.node(i + 1 == n ? 0 : i + 1, 0) - b.node(i, 0)).norm();
    return l;
  }();
  std::vector<Vec> pts(static_cast<std::size_t>(n));
  std::vector<double> cum(static_cast<std::size_t>(n) + 1);
  for (int j = 1; j < b.nj; ++j) {
    double height = 0;
    for (int i = 0; i < n; ++i) {
      pts[std::size_t(i)] = b.node(i, j);
      height += (b.node(i, j) - b.node(i, 0)).norm() / n;
    }
    cum[0] = 0;
    for (int i = 0; i < n; ++i) cum[std::size_t(i) + 1] = cum[std::size_t(i)] + (pts[std::size_t((i + 1) % n)] - pts[std::size_t(i)]).norm();
    const double total = cum[std::size_t(n)], w = height / (height + wall_spacing_m);
    for (int i = 1; i < n; ++i) {
      const double target = total * sigma_wall[std::size_t(i)] / wall_length;
      b.node(i, j) = closed_curve_at(pts, cum, (1 - w) * cum[std::size_t(i)] + w * target);
    }
  }
}

}  // namespace

double geometric_growth_ratio(double length_m, int n, double first_m) {
  check_finite_positive("length_m", length_m);
  check_finite_positive("first_m", first_m);
  if (n < 1) throw InputError("n", std::to_string(n), "must be >= 1");
  const double q = length_m / first_m;
  if (n == 1) {
    if (std::abs(q - 1) > 1e-12)
      throw InputError("first_m", num(first_m), "must equal length_m = " + num(length_m) + " for n = 1");
    return 1;
  }
  // Σ_{k<n} r^k = q; the sum form stays accurate near r = 1.
  auto f = [&](double r) {
    double s = 0, p = 1;
    for (int k = 0; k < n; ++k) s += p, p *= r;
    return s - q;
  };
  if (q == n) return 1;
  if (q > n) return bisect(f, 1.0, std::pow(q, 1.0 / (n - 1)) * (1 + 1e-15));
  return bisect(f, 0.0, 1.0);
}

int cells_for_growth_ratio(double length_m, double first_m, double growth_ratio) {
  check_finite_positive("length_m", length_m);
  check_finite_positive("first_m", first_m);
  if (!(growth_ratio > 1) || !std::isfinite(growth_ratio))
    throw InputError("growth_ratio", num(growth_ratio), "must be finite and > 1");
  if (length_m <= first_m) return 1;
  // first (r^n − 1)/(r − 1) ≥ length.
  int n = int(std::ceil(std::log1p(length_m * (growth_ratio - 1) / first_m) / std::log(growth_ratio) - 1e-9));
  n = std::max(n, 1);
  while (first_m * (std::pow(growth_ratio, n) - 1) / (growth_ratio - 1) < length_m * (1 - 1e-12)) ++n;
  return n;
}

double max_growth_ratio(const std::vector<double>& s_m) {
  double g = 1;
  for (std::size_t k = 0; k + 2 < s_m.size(); ++k) {
    const double a = s_m[k + 1] - s_m[k], b = s_m[k + 2] - s_m[k + 1];
    g = std::max(g, std::max(a / b, b / a));
  }
  return g;
}

std::vector<double> stretched_distribution(double length_m, int n, double first_m, Stretching stretching) {
  check_finite_positive("stretched_distribution.length_m", length_m);
  if (n < 2) throw InputError("stretched_distribution.n", std::to_string(n), "must be >= 2 to prescribe a first cell size");
  if (!(first_m > 0) || !(first_m < length_m))
    throw InputError("stretched_distribution.first_m", num(first_m), "must be in (0, length_m = " + num(length_m) + ")");
  std::vector<double> s(std::size_t(n) + 1, 0.0);
  if (stretching == Stretching::geometric) {
    const double r = geometric_growth_ratio(length_m, n, first_m);
    double d = first_m;
    for (int k = 1; k <= n; ++k) s[std::size_t(k)] = s[std::size_t(k - 1)] + d, d *= r;
  } else {
    const double target = first_m / length_m;
    if (!(target < 1.0 / n))
      throw InputError("stretched_distribution.first_m", num(first_m),
                       "must be < length_m/n = " + num(length_m / n) + " for tanh stretching");
    // tanh_one_sided(δ, 1/n) falls from 1/n (δ → 0) to 0 (δ → ∞).
    const double delta = bisect([&](double d) { return target - tanh_one_sided(d, 1.0 / n); }, 1e-9, 700.0);
    for (int k = 1; k < n; ++k) s[std::size_t(k)] = length_m * tanh_one_sided(delta, double(k) / n);
  }
  s.back() = length_m;
  return s;
}

std::vector<double> stretched_distribution_two_sided(double length_m, int n, double first_m, double last_m) {
  check_finite_positive("stretched_distribution_two_sided.length_m", length_m);
  if (n < 3) throw InputError("stretched_distribution_two_sided.n", std::to_string(n), "must be >= 3");
  for (auto [field, v] : {std::pair{"first_m", first_m}, std::pair{"last_m", last_m}})
    if (!(v > 0) || !(v < length_m))
      throw InputError(std::string("stretched_distribution_two_sided.") + field, num(v),
                       "must be in (0, length_m = " + num(length_m) + ")");
  if (!(first_m + last_m < length_m))
    throw InputError("stretched_distribution_two_sided.first_m + last_m", num(first_m + last_m),
                     "must be < length_m = " + num(length_m));
  const double d0 = first_m / length_m, d1 = last_m / length_m;
  const double B = 1 / (n * std::sqrt(d0 * d1));
  if (!(B > 1))
    throw InputError("stretched_distribution_two_sided.first_m × last_m", num(first_m * last_m),
                     "must be < (length_m/n)² = " + num(length_m * length_m / (double(n) * n)) +
                         " (tanh clusters toward the ends)");
  // Vinokur's estimate: sinh δ/δ = B, A = √(Δ1/Δ0).
  double delta = bisect([&](double d) { return std::sinh(d) / d - B; }, 1e-9, 700.0);
  double A = std::sqrt(d1 / d0);
  const double h = 1.0 / n;
  auto first = [&](double dl, double a) {
    const double u = tanh_two_sided_u(dl, h);
    return u / (a + (1 - a) * u);
  };
  auto last = [&](double dl, double a) {  // 1 − s(1 − h) = A u(h)/(A + (1 − A) u(1 − h))
    return a * tanh_two_sided_u(dl, h) / (a + (1 - a) * tanh_two_sided_u(dl, 1 - h));
  };
  // Newton on (ln δ, ln A) for the exact end sizes, residuals in logarithms.
  auto residual = [&](double ld, double la) {
    return Eigen::Vector2d(std::log(first(std::exp(ld), std::exp(la)) / d0),
                           std::log(last(std::exp(ld), std::exp(la)) / d1));
  };
  double ld = std::log(delta), la = std::log(A);
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector2d F = residual(ld, la);
    if (F.norm() < 1e-15) break;
    const double e = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (residual(ld + e, la) - residual(ld - e, la)) / (2 * e);
    J.col(1) = (residual(ld, la + e) - residual(ld, la - e)) / (2 * e);
    Eigen::Vector2d step = J.fullPivLu().solve(-F);
    double lambda = 1;
    while (lambda > 1e-4 && residual(ld + lambda * step[0], la + lambda * step[1]).norm() >= F.norm()) lambda /= 2;
    if (lambda <= 1e-4) break;
    ld += lambda * step[0];
    la += lambda * step[1];
  }
  delta = std::exp(ld);
  A = std::exp(la);
  PANTO_CHECK(std::abs(first(delta, A) / d0 - 1) < 1e-9 && std::abs(last(delta, A) / d1 - 1) < 1e-9,
              "two-sided tanh did not reach the end sizes");
  std::vector<double> s(std::size_t(n) + 1, 0.0);
  for (int k = 1; k < n; ++k) {
    const double u = tanh_two_sided_u(delta, double(k) / n);
    s[std::size_t(k)] = length_m * u / (A + (1 - A) * u);
  }
  s.back() = length_m;
  return s;
}

StructuredBlock cartesian_block(double x0_m, double x1_m, double y0_m, double y1_m, int ni, int nj,
                                const AxisSpacing& x_spacing, const AxisSpacing& y_spacing,
                                const std::array<std::string, 4>& side_patch) {
  if (!(x1_m > x0_m) || !std::isfinite(x1_m - x0_m))
    throw InputError("cartesian_block.x1_m", num(x1_m), "must be finite and > x0_m = " + num(x0_m));
  if (!(y1_m > y0_m) || !std::isfinite(y1_m - y0_m))
    throw InputError("cartesian_block.y1_m", num(y1_m), "must be finite and > y0_m = " + num(y0_m));
  if (ni < 1) throw InputError("cartesian_block.ni", std::to_string(ni), "must be >= 1");
  if (nj < 1) throw InputError("cartesian_block.nj", std::to_string(nj), "must be >= 1");
  const auto x = axis_nodes("x", x0_m, x1_m, ni, x_spacing);
  const auto y = axis_nodes("y", y0_m, y1_m, nj, y_spacing);
  StructuredBlock b;
  b.name = "cartesian";
  b.ni = ni;
  b.nj = nj;
  b.side_patch = side_patch;
  b.nodes.resize(std::size_t(ni + 1) * std::size_t(nj + 1));
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) b.node(i, j) = Vec(x[std::size_t(i)], y[std::size_t(j)]);
  return b;
}

OGrid o_grid(const Polygon& body_in, int n_around, int n_radial, double first_cell_height_m,
             double outer_radius_m, const OGridOptions& options) {
  body_in.validate("o_grid.body");
  if (n_around < 3) throw InputError("o_grid.n_around", std::to_string(n_around), "must be >= 3");
  if (n_radial < 2) throw InputError("o_grid.n_radial", std::to_string(n_radial), "must be >= 2");
  check_finite_positive("o_grid.first_cell_height_m", first_cell_height_m);
  check_finite_positive("o_grid.outer_radius_m", outer_radius_m);
  if (!(options.max_growth_ratio > 1))
    throw InputError("o_grid.max_growth_ratio", num(options.max_growth_ratio), "must be > 1");

  Polygon body = body_in;
  if (body.signed_area() < 0) std::reverse(body.points.begin(), body.points.end());
  const Vec c = body.centroid();
  double r_body = 0;
  for (const Vec& p : body.points) r_body = std::max(r_body, (p - c).norm());
  if (!(outer_radius_m > r_body))
    throw InputError("o_grid.outer_radius_m", num(outer_radius_m),
                     "must exceed the largest distance " + num(r_body) + " from the body centroid to the body");

  // With j pointing away from the body, counter-clockwise cells need i to run clockwise
  // around it: wall node i is resampled point −i.
  const Polygon wall = body.resample_by_arclength(n_around, true, options.corner_clustering);
  std::vector<double> sigma(std::size_t(n_around), 0.0);
  for (int i = 1; i < n_around; ++i)
    sigma[std::size_t(i)] = sigma[std::size_t(i - 1)] + (wall.point(-i) - wall.point(1 - i)).norm();
  const double wall_length = wall.perimeter();
  const Vec p0 = wall.point(0) - c;
  const double theta0 = std::atan2(p0.y(), p0.x());

  OGrid out;
  StructuredBlock& b = out.block;
  b.name = options.name;
  b.ni = n_around;
  b.nj = n_radial;
  b.periodic_i = true;
  b.side_patch = {"", "", options.wall_patch, options.farfield_patch};
  b.nodes.resize(std::size_t(n_around + 1) * std::size_t(n_radial + 1));
  out.growth_ratio_min = std::numeric_limits<double>::infinity();
  double longest_line = 0;
  for (int i = 0; i < n_around; ++i) {
    const Vec P = wall.point(-i);
    const double theta = theta0 - 2 * std::numbers::pi * sigma[std::size_t(i)] / wall_length;
    const Vec e_r(std::cos(theta), std::sin(theta));
    const Vec Q = c + outer_radius_m * e_r;
    const double L = (Q - P).norm();
    const ArclengthParam line(Hermite{P, kWallTangent * L * wall.outward_normal_at(-i), Q, kOuterTangent * L * e_r});
    const double S = line.total();
    if (!(first_cell_height_m * n_radial < S))
      throw InputError("o_grid.first_cell_height_m", num(first_cell_height_m),
                       "× n_radial = " + num(first_cell_height_m * n_radial) + " must be < the line length " +
                           num(S) + " from wall node " + std::to_string(i) + " to the outer circle");
    const double r = geometric_growth_ratio(S, n_radial, first_cell_height_m);
    out.growth_ratio_min = std::min(out.growth_ratio_min, r);
    out.growth_ratio_max = std::max(out.growth_ratio_max, r);
    longest_line = std::max(longest_line, S);
    const auto s = stretched_distribution(S, n_radial, first_cell_height_m);
    b.node(i, 0) = P;
    for (int j = 1; j < n_radial; ++j) b.node(i, j) = line.point_at_arclength(s[std::size_t(j)]);
    b.node(i, n_radial) = Q;
  }
  redistribute_layers(b, sigma, wall_length / n_around);
  for (int j = 0; j <= n_radial; ++j) b.node(n_around, j) = b.node(0, j);
  out.growth_ratio_ok = out.growth_ratio_max <= options.max_growth_ratio;
  out.n_radial_for_growth_limit = cells_for_growth_ratio(longest_line, first_cell_height_m, options.max_growth_ratio);

  const BlockQuality q = quality(b);
  if (q.inverted_cells > 0 || !(q.min_area_m2 > 0))
    throw InputError("o_grid.body", std::to_string(body.size()) + " points",
                     "gives " + std::to_string(q.inverted_cells) +
                         " inverted cells with the algebraic O-grid (body too concave or outer_radius_m " +
                         num(outer_radius_m) + " too small)");
  return out;
}

double first_cell_height_for_yplus(double yplus, double U_mps, double L_m, double nu_m2ps) {
  check_finite_positive("yplus", yplus);
  check_finite_positive("U_mps", U_mps);
  check_finite_positive("L_m", L_m);
  check_finite_positive("nu_m2ps", nu_m2ps);
  const double Re = U_mps * L_m / nu_m2ps;
  const double Cf = 0.026 * std::pow(Re, -1.0 / 7.0);
  const double u_tau_mps = U_mps * std::sqrt(Cf / 2);
  return yplus * nu_m2ps / u_tau_mps;
}

std::vector<double> cell_areas_m2(const StructuredBlock& b) {
  std::vector<double> a(std::size_t(b.cells()));
  for (int j = 0; j < b.nj; ++j)
    for (int i = 0; i < b.ni; ++i)
      a[std::size_t(i + b.ni * j)] = 0.5 * cross(corner(b, i, j, 2) - corner(b, i, j, 0), corner(b, i, j, 3) - corner(b, i, j, 1));
  return a;
}

BlockQuality quality(const StructuredBlock& b) {
  PANTO_CHECK(b.nodes.size() == std::size_t(b.ni + 1) * std::size_t(b.nj + 1), "block node count");
  BlockQuality q;
  q.min_area_m2 = std::numeric_limits<double>::infinity();
  q.max_aspect_ratio = 1;
  q.max_growth_ratio = 1;
  const auto areas = cell_areas_m2(b);
  for (double a : areas) q.min_area_m2 = std::min(q.min_area_m2, a);
  for (int j = 0; j < b.nj; ++j)
    for (int i = 0; i < b.ni; ++i) {
      Vec p[4];
      for (int k = 0; k < 4; ++k) p[k] = corner(b, i, j, k);
      bool inverted = false;
      for (int k = 0; k < 4; ++k) {
        const Vec to_next = p[(k + 1) % 4] - p[k], to_prev = p[(k + 3) % 4] - p[k];
        if (cross(to_next, to_prev) <= 0) inverted = true;
        const double cos_angle = std::clamp(to_next.dot(to_prev) / (to_next.norm() * to_prev.norm()), -1.0, 1.0);
        q.max_skew_deg = std::max(q.max_skew_deg, std::abs(std::acos(cos_angle) * 180 / std::numbers::pi - 90));
      }
      q.inverted_cells += inverted;
      const double li = 0.5 * ((p[1] - p[0]).norm() + (p[2] - p[3]).norm());
      const double lj = 0.5 * ((p[3] - p[0]).norm() + (p[2] - p[1]).norm());
      q.max_aspect_ratio = std::max(q.max_aspect_ratio, std::max(li, lj) / std::min(li, lj));
    }
  auto ratio = [&](double a, double c) { q.max_growth_ratio = std::max(q.max_growth_ratio, std::max(a / c, c / a)); };
  for (int j = 0; j <= b.nj; ++j) {
    for (int i = 0; i + 1 < b.ni; ++i)
      ratio((b.node(i + 1, j) - b.node(i, j)).norm(), (b.node(i + 2, j) - b.node(i + 1, j)).norm());
    if (b.periodic_i && b.ni > 1)
      ratio((b.node(b.ni, j) - b.node(b.ni - 1, j)).norm(), (b.node(1, j) - b.node(0, j)).norm());
  }
  for (int i = 0; i <= b.ni; ++i)
    for (int j = 0; j + 1 < b.nj; ++j)
      ratio((b.node(i, j + 1) - b.node(i, j)).norm(), (b.node(i, j + 2) - b.node(i, j + 1)).norm());
  return q;
}

void write_vts(const StructuredBlock& b, const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) throw IoError("cannot write VTK file " + path.string());
  const std::string extent = "0 " + std::to_string(b.ni) + " 0 " + std::to_string(b.nj) + " 0 0";
  f << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"StructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <StructuredGrid WholeExtent=\"" << extent << "\">\n"
    << "    <Piece Extent=\"" << extent << "\">\n"
    << "      <CellData Scalars=\"cell_area_m2\">\n"
    << "        <DataArray type=\"Float64\" Name=\"cell_area_m2\" format=\"ascii\">\n";
  f << std::setprecision(17);
  for (double a : cell_areas_m2(b)) f << "          " << a << "\n";
  f << "        </DataArray>\n"
    << "      </CellData>\n"
    << "      <Points>\n"
    << "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec& p : b.nodes) f << "          " << p.x() << " " << p.y() << " 0\n";
  f << "        </DataArray>\n"
    << "      </Points>\n"
    << "    </Piece>\n"
    << "  </StructuredGrid>\n"
    << "</VTKFile>\n";
  if (!f) throw IoError("failed writing VTK file " + path.string());
}

}  // namespace panto::hifi
