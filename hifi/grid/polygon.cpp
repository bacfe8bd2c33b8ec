#include "hifi/grid/polygon.h"

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string xy(const Vec& p) { return "(" + num(p.x()) + ", " + num(p.y()) + ")"; }

int orientation(const Vec& a, const Vec& b, const Vec& c) {
  const double d = cross(b - a, c - a);
  return (d > 0) - (d < 0);
}

// c lies on segment ab, given that a, b, c are collinear.
bool within_box(const Vec& a, const Vec& b, const Vec& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share a point (touching and collinear overlap included).
bool segments_intersect(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && within_box(a, b, c)) return true;
  if (o2 == 0 && within_box(a, b, d)) return true;
  if (o3 == 0 && within_box(c, d, a)) return true;
  if (o4 == 0 && within_box(c, d, b)) return true;
  return false;
}

double segment_distance(const Vec& a, const Vec& b, const Vec& p) {
  const Vec ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

Vec edge_normal(const Vec& a, const Vec& b) {
  const Vec d = (b - a).normalized();
  return {d.y(), -d.x()};
}

void check_positive(const char* field, double value) {
  if (!(value > 0) || !std::isfinite(value))
    throw InputError(field, num(value), "must be finite and > 0");
}

void validate_impl(const std::vector<Vec>& pts, const std::string& what,
                   const std::function<std::string(int)>& label) {
  const int n = int(pts.size());
  if (n < 3)
    throw InputError(what + ": " + std::to_string(n) + " points: a polygon needs at least 3");
  for (int k = 0; k < n; ++k) {
    if (!pts[k].allFinite()) throw InputError(what + ": " + label(k) + " = " + xy(pts[k]) + ": must be finite");
    if (pts[k] == pts[(k + 1) % n])
      throw InputError(what + ": " + label(k) + " and " + label((k + 1) % n) + " coincide at " +
                       xy(pts[k]) + ": neighbouring points must differ");
  }
  for (int i = 0; i < n; ++i) {
    const Vec &a = pts[i], &b = pts[(i + 1) % n];
    // Neighbouring edges share a vertex; they only intersect otherwise if one folds back on
    // the other.
    const Vec& c = pts[(i + 2) % n];
    if (orientation(a, b, c) == 0 && (b - a).dot(c - b) < 0)
      throw InputError(what + ": outline folds back on itself at " + label((i + 1) % n) + " " +
                       xy(b) + ": expected a simple polygon");
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (segments_intersect(a, b, pts[j], pts[(j + 1) % n]))
        throw InputError(what + ": edge " + label(i) + "–" + label((i + 1) % n) + " crosses edge " +
                         label(j) + "–" + label((j + 1) % n) + ": expected a simple polygon");
    }
  }
  double area2 = 0;
  for (int k = 0; k < n; ++k) area2 += cross(pts[k], pts[(k + 1) % n]);
  if (area2 == 0) throw InputError(what + ": area = 0: expected a polygon enclosing an area");
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}


}  // namespace

const Eigen::Vector2d& Polygon::point(int k) const {
  const int n = size();
  PANTO_ASSERT(n > 0);
  return points[std::size_t(((k % n) + n) % n)];
}

Polygon Polygon::square(double side_m, const Eigen::Vector2d& centre_m, double angle_rad) {
  check_positive("square.side_m", side_m);
  const Eigen::Rotation2Dd R(angle_rad);
  const double h = side_m / 2;
  Polygon p;
  for (const Vec& c : {Vec(-h, -h), Vec(h, -h), Vec(h, h), Vec(-h, h)}) p.points.push_back(centre_m + R * c);
  return p;
}

Polygon Polygon::circle(double radius_m, const Eigen::Vector2d& centre_m, int n) {
  check_positive("circle.radius_m", radius_m);
  if (n < 3) throw InputError("circle.n", std::to_string(n), "must be >= 3");
  Polygon p;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    p.points.push_back(centre_m + radius_m * Vec(std::cos(t), std::sin(t)));
  }
  return p;
}

Polygon Polygon::rounded_rectangle(double width_m, double height_m, double corner_radius_m,
                                   const Eigen::Vector2d& centre_m, int n_per_corner) {
  check_positive("rounded_rectangle.width_m", width_m);
  check_positive("rounded_rectangle.height_m", height_m);
  const double r = corner_radius_m;
  if (!(r >= 0) || r > std::min(width_m, height_m) / 2)
    throw InputError("rounded_rectangle.corner_radius_m", num(r),
                     "must be in [0, min(width_m, height_m)/2 = " + num(std::min(width_m, height_m) / 2) + "]");
  const double hw = width_m / 2, hh = height_m / 2;
  Polygon p;
  if (r == 0) {
    for (const Vec& c : {Vec(-hw, -hh), Vec(hw, -hh), Vec(hw, hh), Vec(-hw, hh)}) p.points.push_back(centre_m + c);
    return p;
  }
  if (n_per_corner < 2)
    throw InputError("rounded_rectangle.n_per_corner", std::to_string(n_per_corner), "must be >= 2");
  // Arc centres, counter-clockwise from the lower right; each arc sweeps a quarter turn.
  const Vec centres[4] = {{hw - r, -hh + r}, {hw - r, hh - r}, {-hw + r, hh - r}, {-hw + r, -hh + r}};
  for (int c = 0; c < 4; ++c) {
    const double t0 = -std::numbers::pi / 2 + c * std::numbers::pi / 2;
    for (int k = 0; k < n_per_corner; ++k) {
      const double t = t0 + (std::numbers::pi / 2) * k / (n_per_corner - 1);
      const Vec q = centre_m + centres[c] + r * Vec(std::cos(t), std::sin(t));
      // A radius of half the shorter side leaves no straight edge between two arcs.
      if (!p.points.empty() && (q - p.points.back()).norm() <= 1e-14 * (width_m + height_m)) continue;
      p.points.push_back(q);
    }
  }
  if ((p.points.back() - p.points.front()).norm() <= 1e-14 * (width_m + height_m)) p.points.pop_back();
  return p;
}

Polygon Polygon::from_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("file", "'" + path.string() + "'", std::string("a readable file (") + std::strerror(errno) + ")");
  const std::string file = path.string();
  Polygon p;
  std::vector<int> line_of;
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = split_csv_line(t);
    const std::string where = file + ":" + std::to_string(line_no);
    if (!header_seen) {
      if (fields.size() != 2 || fields[0] != "x_m" || fields[1] != "y_m")
        throw InputError(where + ": header = \"" + t + "\": expected \"x_m,y_m\"");
      header_seen = true;
      continue;
    }
    if (fields.size() != 2)
      throw InputError(where + ": row = \"" + t + "\": expected 2 values (x_m,y_m), got " +
                       std::to_string(fields.size()));
    Vec q;
    for (int c = 0; c < 2; ++c) {
      const std::string& f = fields[std::size_t(c)];
      char* end = nullptr;
      const double v = f.empty() ? 0 : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || !std::isfinite(v))
        throw InputError(where + ": " + (c == 0 ? "x_m" : "y_m") + " = \"" + f + "\": expected a finite number");
      q[c] = v;
    }
    p.points.push_back(q);
    line_of.push_back(line_no);
  }
  if (!header_seen) throw InputError(file + ": no header row: expected \"x_m,y_m\"");
  if (p.points.size() > 1 && p.points.back() == p.points.front()) {
    p.points.pop_back();
    line_of.pop_back();
  }
  validate_impl(p.points, file, [&](int k) { return "line " + std::to_string(line_of[std::size_t(k)]); });
  if (p.signed_area() < 0) std::reverse(p.points.begin(), p.points.end());
  return p;
}

double Polygon::signed_area() const {
  double a2 = 0;
  for (int k = 0; k < size(); ++k) a2 += cross(point(k), point(k + 1));
  return a2 / 2;
}

double Polygon::area() const { return std::abs(signed_area()); }

double Polygon::perimeter() const {
  double l = 0;
  for (int k = 0; k < size(); ++k) l += (point(k + 1) - point(k)).norm();
  return l;
}

Eigen::Vector2d Polygon::centroid() const {
  // Relative to the first vertex, to keep the shoelace sums well-conditioned far from the origin.
  const Vec o = point(0);
  Vec c = Vec::Zero();
  double a2 = 0;
  for (int k = 0; k < size(); ++k) {
    const Vec p = point(k) - o, q = point(k + 1) - o;
    const double w = cross(p, q);
    a2 += w;
    c += w * (p + q);
  }
  PANTO_CHECK(a2 != 0, "centroid of a polygon with zero area");
  return o + c / (3 * a2);
}

bool Polygon::contains(const Eigen::Vector2d& p) const {
  int winding = 0;
  for (int k = 0; k < size(); ++k) {
    const Vec &a = point(k), &b = point(k + 1);
    const int o = orientation(a, b, p);
    if (o == 0 && within_box(a, b, p)) return true;
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && o > 0) ++winding;
    } else if (b.y() <= p.y() && o < 0) {
      --winding;
    }
  }
  return winding != 0;
}

double Polygon::signed_distance(const Eigen::Vector2d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < size(); ++k) d = std::min(d, segment_distance(point(k), point(k + 1), p));
  return contains(p) ? -d : d;
}

Eigen::Vector2d Polygon::outward_normal_at(int k) const {
  const Vec n_in = edge_normal(point(k - 1), point(k)), n_out = edge_normal(point(k), point(k + 1));
  const Vec s = n_in + n_out;
  // A 360° spike has opposite edge normals; the outward direction is then along the edge.
  if (s.norm() < 1e-12) return (point(k) - point(k - 1)).normalized();
  return s.normalized();
}

std::vector<int> Polygon::sharp_corners() const {
  const double max_turn = std::numbers::pi - kSharpCornerInteriorAngleDeg * std::numbers::pi / 180;
  std::vector<int> out;
  for (int k = 0; k < size(); ++k) {
    const Vec a = point(k) - point(k - 1), b = point(k + 1) - point(k);
    // For a counter-clockwise outline the interior angle is π minus the turn angle.
    const double turn = std::atan2(cross(a, b), a.dot(b));
    if (std::abs(turn) > max_turn) out.push_back(k);
  }
  return out;
}

Polygon Polygon::resample_by_arclength(int n, bool keep_corners, double corner_clustering) const {
  validate("resample_by_arclength: polygon");
  if (n < 3) throw InputError("resample_by_arclength.n", std::to_string(n), "must be >= 3");
  if (!(corner_clustering >= 1) || !std::isfinite(corner_clustering))
    throw InputError("resample_by_arclength.corner_clustering", num(corner_clustering), "must be finite and >= 1");
  std::vector<int> corners = keep_corners ? sharp_corners() : std::vector<int>{};
  if (int(corners.size()) > n)
    throw InputError("resample_by_arclength.n", std::to_string(n),
                     "must be >= the number of sharp corners (" + std::to_string(corners.size()) + ")");
  const int m = size();
  const int start = corners.empty() ? 0 : corners.front();
  // Arclength along the outline from vertex `start`: cum[q] at vertex start + q.
  std::vector<double> cum(std::size_t(m) + 1, 0.0);
  for (int q = 0; q < m; ++q) cum[std::size_t(q) + 1] = cum[std::size_t(q)] + (point(start + q + 1) - point(start + q)).norm();
  const double total = cum.back();
  auto at = [&](double s) -> Vec {
    const auto it = std::upper_bound(cum.begin(), cum.end(), s);
    const int q = std::clamp(int(it - cum.begin()) - 1, 0, m - 1);
    const double t = (s - cum[std::size_t(q)]) / (cum[std::size_t(q) + 1] - cum[std::size_t(q)]);
    return point(start + q) + std::clamp(t, 0.0, 1.0) * (point(start + q + 1) - point(start + q));
  };

  // Runs between consecutive corners: (first vertex offset from start, arclength start, length).
  struct Run { int vertex; double s0, length; int edges; };
  std::vector<Run> runs;
  if (corners.empty()) {
    runs.push_back({0, 0.0, total, n});
  } else {
    for (std::size_t r = 0; r < corners.size(); ++r) {
      const int v0 = (corners[r] - start + m) % m;
      const int v1 = r + 1 < corners.size() ? (corners[r + 1] - start + m) % m : m;
      runs.push_back({v0, cum[std::size_t(v0)], cum[std::size_t(v1)] - cum[std::size_t(v0)], 1});
    }
    // Largest-remainder allocation of the n edges, at least one per run.
    std::vector<double> ideal;
    int used = 0;
    for (Run& r : runs) {
      ideal.push_back(n * r.length / total);
      r.edges = std::max(1, int(std::floor(ideal.back())));
      used += r.edges;
    }
    while (used != n) {
      std::size_t best = 0;
      double best_gap = used < n ? -1e300 : 1e300;
      for (std::size_t r = 0; r < runs.size(); ++r) {
        const double gap = ideal[r] - runs[r].edges;
        if (used < n ? gap > best_gap : (runs[r].edges > 1 && gap < best_gap)) best = r, best_gap = gap;
      }
      runs[best].edges += used < n ? 1 : -1;
      used += used < n ? 1 : -1;
    }
  }

  const double a = corners.empty() ? 0.0 : (corner_clustering - 1) / (corner_clustering + 1);
  Polygon out;
  out.points.reserve(std::size_t(n));
  for (const Run& r : runs) {
    out.points.push_back(point(start + r.vertex));
    for (int q = 1; q < r.edges; ++q) {
      const double t = double(q) / r.edges;
      const double x = t - a * std::sin(2 * std::numbers::pi * t) / (2 * std::numbers::pi);
      out.points.push_back(at(r.s0 + r.length * x));
    }
  }
  PANTO_CHECK(out.size() == n, "resampled point count");
  return out;
}

void Polygon::validate(const std::string& what) const {
  validate_impl(points, what, [](int k) { return "point " + std::to_string(k); });
}

}  // namespace panto::hifi
