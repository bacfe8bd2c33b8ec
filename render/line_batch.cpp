#include "render/line_batch.h"

#include "render/gl_program.h"

namespace panto::render {

namespace {
const char* kVertex = R"(#version 330 core
in vec2 position_px;
in vec4 rgba;
uniform vec2 size_px;
out vec4 v_rgba;
void main() {
  gl_Position = vec4(2.0 * position_px / size_px - 1.0, 0.0, 1.0);
  v_rgba = rgba;
})";
const char* kFragment = R"(#version 330 core
in vec4 v_rgba;
out vec4 colour;
void main() { colour = v_rgba; })";
}  // namespace

void LineBatch::add_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const LineStyle& style) {
  Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (!(len > 1e-9)) return;
  d /= len;
  const double hw = 0.5 * style.width_px;
  const Eigen::Vector2d n(-d.y() * hw, d.x() * hw);
  const Eigen::Vector2d a0 = a - d * hw, b0 = b + d * hw;
  const Eigen::Vector2d quad[6] = {a0 - n, b0 - n, b0 + n, a0 - n, b0 + n, a0 + n};
  for (const Eigen::Vector2d& p : quad) {
    vertices_.push_back(float(p.x()));
    vertices_.push_back(float(p.y()));
    for (int k = 0; k < 4; ++k) vertices_.push_back(float(style.rgba[k] / 255.0));
  }
}

void LineBatch::add_polyline(const std::vector<Eigen::Vector2d>& points, const LineStyle& style) {
  for (std::size_t k = 1; k < points.size(); ++k) add_segment(points[k - 1], points[k], style);
}

void LineBatch::draw(GlContext& context) const {
  if (vertices_.empty()) return;
  const GlFunctions& gl = context.gl();
  GlProgram program(context, kVertex, kFragment, {"position_px", "rgba"});
  program.use();
  gl.Uniform2f(program.uniform("size_px"), float(width_px_), float(height_px_));
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  GlMesh mesh(context, vertices_, {2, 4});
  mesh.draw(GL_TRIANGLES);
  gl.Disable(GL_BLEND);
}

}  // namespace panto::render
