// A closed simple polygon in the x–y plane: the cross-section of a body (pantograph bar,
// collector head, insulator) around which hifi builds body-fitted grids.
//
// Points are stored once (the closing edge points.back() → points.front() is implicit) and
// counter-clockwise, so the outward normal of edge a → b is (b − a) rotated by −90°.
// Sharp corners are vertices whose interior angle is below kSharpCornerInteriorAngleDeg or
// above 360° − kSharpCornerInteriorAngleDeg (re-entrant); grids keep them as nodes.
// Curved parts are polylines: a circle of n points is its inscribed n-gon.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::hifi {

/// A vertex is a sharp corner when its interior angle is below this (or, re-entrant, above
/// 360° minus this); smoother vertices are treated as samples of a curve.
constexpr double kSharpCornerInteriorAngleDeg = 160.0;

struct Polygon {
  std::vector<Eigen::Vector2d> points;  ///< vertices, m, counter-clockwise, not repeated at the end

  /// Square of side `side_m` centred at `centre_m`, rotated by `angle_rad` about its centre;
  /// the first vertex is the (−½, −½) corner before rotation.
  static Polygon square(double side_m, const Eigen::Vector2d& centre_m, double angle_rad = 0);
  /// Inscribed regular n-gon of a circle, first vertex at angle 0.
  static Polygon circle(double radius_m, const Eigen::Vector2d& centre_m, int n);
  /// Axis-aligned rectangle whose corners are quarter circles of `corner_radius_m`, each a
  /// polyline of `n_per_corner` ≥ 2 points (its two tangent points included).
  /// corner_radius_m = 0 gives the plain 4-point rectangle.
  static Polygon rounded_rectangle(double width_m, double height_m, double corner_radius_m,
                                   const Eigen::Vector2d& centre_m, int n_per_corner);
  /// Reads a CSV with the header row `x_m,y_m`, one point per row; '#' lines and blank lines
  /// are skipped, a closing point equal to the first is dropped, a clockwise outline is
  /// reversed. Throws InputError naming the file, line and value for a malformed row, and for
  /// fewer than 3 points, coincident neighbours or a self-intersecting outline.
  static Polygon from_csv(const std::filesystem::path& path);

  int size() const { return int(points.size()); }
  /// Vertex k with k taken modulo size(), so k = −1 is the last vertex.
  const Eigen::Vector2d& point(int k) const;

  /// Enclosed area, m² (shoelace formula; negative if the points are clockwise).
  double signed_area() const;
  /// Enclosed area, m².
  double area() const;
  /// Length of the closed outline, m.
  double perimeter() const;
  /// Area centroid, m.
  Eigen::Vector2d centroid() const;

  /// Winding-number test (Sunday 2001, "Inclusion of a point in a polygon"): needs no
  /// ray-casting special cases at vertices. Points on the outline count as inside.
  bool contains(const Eigen::Vector2d& p_m) const;
  /// Distance to the outline, m, negative inside.
  double signed_distance(const Eigen::Vector2d& p_m) const;
  /// Unit outward normal at vertex k: the bisector of the normals of the two edges meeting
  /// there, so the normal of a square corner points along the diagonal.
  Eigen::Vector2d outward_normal_at(int k) const;
  /// Indices of the sharp corners (see kSharpCornerInteriorAngleDeg), ascending.
  std::vector<int> sharp_corners() const;

  /// n points along the outline by arclength. With keep_corners every sharp corner is a point
  /// (exactly, not interpolated) and the first point is the first corner; each corner-to-corner
  /// run gets a number of edges proportional to its length (at least one). Within a run the
  /// spacing follows x(t) = t − a sin(2πt)/(2π), a = (c − 1)/(c + 1), so the spacing in the
  /// middle of a run is `corner_clustering` = c ≥ 1 times the spacing at its corners.
  /// Without corners (or keep_corners = false) the points are equally spaced from point 0.
  /// All points lie on the original outline.
  Polygon resample_by_arclength(int n, bool keep_corners = true, double corner_clustering = 1) const;

  /// Throws InputError (message starting with `what`) unless the polygon has ≥ 3 points,
  /// no coincident neighbours, non-zero area and no self-intersection. Orientation is not
  /// checked.
  void validate(const std::string& what) const;
};

}  // namespace panto::hifi
