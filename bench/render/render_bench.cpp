// Render benchmarks (targets from the render issue): a 1920×1080 2D field image with colour
// map, Q iso-lines and 200 streamlines in ≤ 1 s; a 1 M-triangle iso-surface rendered to
// pixels and read back in ≤ 2 s. Wall-clock time (llvmpipe renders on its own threads).
//   bench_render --benchmark_out=render_bench.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "render/field_figure.h"
#include "render/marching_cubes.h"
#include "render/scene3d.h"

namespace panto::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

GlContext& context() {
  static std::unique_ptr<GlContext> ctx = make_gl_context();
  return *ctx;
}

// A 2D "vortex street": uniform stream plus a row of alternating Lamb–Oseen vortices behind a
// circular body (hole cells) on a 960 × 400-cell background block, a typical hifi size.
Grid2D vortex_street() {
  Block2D b = make_cartesian_block("background", -1.0, 5.0, -1.25, 1.25, 961, 401);
  b.cell_type.assign(static_cast<std::size_t>(b.cells()), CellType::kField);
  Field2D u{"u_mps", FieldLocation::kNode, {}}, v{"v_mps", FieldLocation::kNode, {}};
  constexpr double kU_mps = 10.0, kGamma_m2ps = 3.0, kCore_m = 0.12, kBody_m = 0.25;
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    const double x = b.x_m[k], y = b.y_m[k];
    double uu = kU_mps, vv = 0.0;
    for (int n = 0; n < 8; ++n) {
      const double xc = 0.8 + 0.55 * n, yc = (n % 2 ? -0.22 : 0.22), sign = n % 2 ? 1.0 : -1.0;
      const double dx = x - xc, dy = y - yc, r2 = dx * dx + dy * dy + 1e-12;
      const double ut = sign * kGamma_m2ps / (2 * kPi * std::sqrt(r2)) * (1 - std::exp(-r2 / (kCore_m * kCore_m)));
      uu -= ut * dy / std::sqrt(r2);
      vv += ut * dx / std::sqrt(r2);
    }
    u.values.push_back(uu);
    v.values.push_back(vv);
  }
  for (int cj = 0; cj < b.nj - 1; ++cj)
    for (int ci = 0; ci < b.ni - 1; ++ci) {
      const double x = b.x_m[b.node(ci, cj)], y = b.y_m[b.node(ci, cj)];
      if (x * x + y * y < kBody_m * kBody_m) b.cell_type[b.cell(ci, cj)] = CellType::kHole;
    }
  b.fields = {u, v};
  add_derived_fields(b);
  Grid2D g;
  g.blocks.push_back(std::move(b));
  return g;
}

void BM_FieldImage1080p(benchmark::State& state) {
  static const Grid2D grid = vortex_street();
  FieldFigureOptions o;
  o.width_px = 1920;
  o.height_px = 1080;
  o.title = "vorticity, Q iso-lines, 200 streamlines";
  o.field = "vorticity_1ps";
  o.streamline_seeds_m = seeds_on_line({-0.98, -1.2}, {-0.98, 1.2}, 200);
  Polygon2D body;
  for (int k = 0; k < 64; ++k) body.points_m.push_back({0.25 * std::cos(2 * kPi * k / 64), 0.25 * std::sin(2 * kPi * k / 64)});
  o.bodies = {body};
  if (state.range(0) == 1) o.streamline_seeds_m.clear();
  if (state.range(0) == 2) o.iso_levels = std::vector<double>{};
  if (state.range(0) == 3) {
    o.streamline_seeds_m.clear();
    o.iso_levels = std::vector<double>{};
  }
  for (auto _ : state) {
    cv::Mat img = render_field_figure(context(), grid, o);
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["cells"] = double(grid.blocks[0].cells());
}
// Argument: 0 everything; 1 without streamlines; 2 without iso-lines; 3 colour map only.
BENCHMARK(BM_FieldImage1080p)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

// Gyroid-like field sin x cos y + sin y cos z + sin z cos x: many sheets, so the 1 M
// triangles come from a moderate grid.
UniformGrid3D gyroid(int n) {
  UniformGrid3D g = make_uniform_grid({0, 0, 0}, {4 * kPi, 4 * kPi, 4 * kPi}, n, n, n);
  Field3D f{"q_criterion_1ps2", std::vector<float>(g.nodes())};
  Field3D s{"velocity_magnitude_mps", std::vector<float>(g.nodes())};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p = g.position_m(i, j, k);
        const std::size_t m = g.node(i, j, k);
        f.values[m] = float(std::sin(p.x()) * std::cos(p.y()) + std::sin(p.y()) * std::cos(p.z()) +
                            std::sin(p.z()) * std::cos(p.x()));
        s.values[m] = float(p.y());
      }
  g.set_field(f);
  g.set_field(s);
  return g;
}

constexpr int kGyroidNodes = 229;  // gives ≈ 1.0 M triangles

void BM_MarchingCubes1M(benchmark::State& state) {
  static const UniformGrid3D grid = gyroid(kGyroidNodes);
  std::size_t triangles = 0;
  for (auto _ : state) {
    TriangleMesh mesh = marching_cubes(grid, "q_criterion_1ps2", 0.0, "velocity_magnitude_mps");
    triangles = mesh.triangles();
    benchmark::DoNotOptimize(mesh.indices.data());
  }
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_MarchingCubes1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

Scene3DOptions scene_options(const UniformGrid3D& grid) {
  Scene3DOptions o;
  o.width_px = 1920;
  o.height_px = 1080;
  o.title = "Q iso-surface";
  o.colour_label = "velocity magnitude (m/s)";
  o.camera = fit_camera(grid.origin_m, grid.upper_m());
  o.box_m = std::make_pair(grid.origin_m, grid.upper_m());
  return o;
}

void BM_IsoSurfaceRender1M(benchmark::State& state) {
  static const UniformGrid3D grid = gyroid(kGyroidNodes);
  static const TriangleMesh mesh = marching_cubes(grid, "q_criterion_1ps2", 0.0, "velocity_magnitude_mps");
  const Scene3DOptions o = scene_options(grid);
  for (auto _ : state) {
    cv::Mat img = render_scene3d(context(), {{&mesh, {}}}, o);
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["triangles"] = double(mesh.triangles());
}
BENCHMARK(BM_IsoSurfaceRender1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_IsoSurfaceEndToEnd1M(benchmark::State& state) {
  static const UniformGrid3D grid = gyroid(kGyroidNodes);
  const Scene3DOptions o = scene_options(grid);
  std::size_t triangles = 0;
  for (auto _ : state) {
    TriangleMesh mesh = marching_cubes(grid, "q_criterion_1ps2", 0.0, "velocity_magnitude_mps");
    triangles = mesh.triangles();
    cv::Mat img = render_scene3d(context(), {{&mesh, {}}}, o);
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_IsoSurfaceEndToEnd1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace panto::render

BENCHMARK_MAIN();
