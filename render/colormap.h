// Colour maps for scalar fields: piecewise-linear interpolation in sRGB between published
// control points. Viridis (perceptually uniform, sequential; van der Walt & Smith 2015,
// matplotlib) for magnitudes; Moreland's cool-warm (diverging, 2009) for signed fields such
// as vorticity, pressure and Q, centred on zero.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace panto::render {

enum class ColormapKind { kViridis, kCoolWarm, kInferno };

/// "viridis", "coolwarm" or "inferno"; throws std::invalid_argument naming the value.
ColormapKind parse_colormap(std::string_view name);

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
};

class Colormap {
 public:
  explicit Colormap(ColormapKind kind = ColormapKind::kViridis);
  /// Colour at t in [0, 1] (clamped; NaN maps to t = 0).
  Rgb at(double t) const;
  cv::Scalar bgr(double t) const {
    const Rgb c = at(t);
    return {double(c.b), double(c.g), double(c.r)};
  }
  /// 256 RGB triples for a GL texture.
  std::vector<unsigned char> table256() const;
  ColormapKind kind() const { return kind_; }
  bool diverging() const { return kind_ == ColormapKind::kCoolWarm; }

 private:
  ColormapKind kind_;
  std::vector<Rgb> stops_;
};

/// The value range a colour map spans.
struct ValueRange {
  double lo = 0.0, hi = 1.0;
  double normalise(double v) const { return hi > lo ? (v - lo) / (hi - lo) : 0.5; }
};

/// Range of finite values; for a diverging map symmetric about 0. `percentile` < 1 clips
/// outliers (e.g. 0.99 ignores the top and bottom 1 %), which keeps a vortex core from
/// washing out the rest of a vorticity image. A constant field gets a unit-wide range.
ValueRange auto_range(const std::vector<double>& values, bool symmetric, double percentile = 1.0);

}  // namespace panto::render
