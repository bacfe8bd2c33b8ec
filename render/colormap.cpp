#include "render/colormap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace panto::render {

namespace {
std::vector<Rgb> stops_for(ColormapKind kind) {
  switch (kind) {
    case ColormapKind::kViridis:  // matplotlib viridis at t = 0, 0.111, ..., 1
      return {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
              {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {181, 222, 43}, {253, 231, 37}};
    case ColormapKind::kCoolWarm:  // Moreland 2009, 9 samples
      return {{59, 76, 192},   {98, 130, 234},  {141, 176, 254}, {184, 208, 249}, {221, 221, 221},
              {245, 196, 173}, {244, 154, 123}, {222, 96, 77},   {180, 4, 38}};
    case ColormapKind::kInferno:  // matplotlib inferno
      return {{0, 0, 4},      {40, 11, 84},   {101, 21, 110}, {159, 42, 99},  {212, 72, 66},
              {245, 125, 21}, {250, 193, 39}, {252, 255, 164}};
  }
  throw std::logic_error("unknown ColormapKind");
}
}  // namespace

ColormapKind parse_colormap(std::string_view name) {
  if (name == "viridis") return ColormapKind::kViridis;
  if (name == "coolwarm") return ColormapKind::kCoolWarm;
  if (name == "inferno") return ColormapKind::kInferno;
  throw std::invalid_argument("colormap = \"" + std::string(name) +
                              "\": expected \"viridis\", \"coolwarm\" or \"inferno\"");
}

Colormap::Colormap(ColormapKind kind) : kind_(kind), stops_(stops_for(kind)) {}

Rgb Colormap::at(double t) const {
  if (!(t > 0.0)) t = 0.0;
  if (t > 1.0) t = 1.0;
  const double x = t * double(stops_.size() - 1);
  const std::size_t k = std::min(stops_.size() - 2, static_cast<std::size_t>(x));
  const double f = x - double(k);
  auto mix = [f](unsigned char a, unsigned char b) {
    return static_cast<unsigned char>(std::lround(double(a) + f * (double(b) - double(a))));
  };
  const Rgb& a = stops_[k];
  const Rgb& b = stops_[k + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

std::vector<unsigned char> Colormap::table256() const {
  std::vector<unsigned char> rgb(3 * 256);
  for (int i = 0; i < 256; ++i) {
    const Rgb c = at(i / 255.0);
    rgb[3 * i] = c.r;
    rgb[3 * i + 1] = c.g;
    rgb[3 * i + 2] = c.b;
  }
  return rgb;
}

ValueRange auto_range(const std::vector<double>& values, bool symmetric, double percentile) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(symmetric ? std::abs(v) : v);
  if (finite.empty()) return {0.0, 1.0};
  percentile = std::clamp(percentile, 0.5, 1.0);
  auto quantile = [&](double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * double(finite.size() - 1));
    std::nth_element(finite.begin(), finite.begin() + k, finite.end());
    return finite[static_cast<std::size_t>(k)];
  };
  ValueRange range;
  if (symmetric) {
    const double m = quantile(percentile);
    range = {-m, m};
  } else {
    const double hi = quantile(percentile);
    const double lo = quantile(1.0 - percentile);
    range = {lo, hi};
  }
  if (!(range.hi > range.lo)) {
    const double c = 0.5 * (range.lo + range.hi);
    range = {c - 0.5, c + 0.5};
  }
  return range;
}

}  // namespace panto::render
