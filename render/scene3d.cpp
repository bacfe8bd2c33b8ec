#include "render/scene3d.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "render/axes.h"
#include "render/framebuffer.h"
#include "render/gl_program.h"
#include "render/text.h"

namespace panto::render {

namespace {

const char* kMeshVertex = R"(#version 330 core
in vec3 position;
in vec3 normal;
in float scalar;
uniform mat4 view_projection;
out vec3 v_position;
out vec3 v_normal;
out float v_scalar;
void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  v_position = position;
  v_normal = normal;
  v_scalar = scalar;
})";

const char* kMeshFragment = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in float v_scalar;
uniform vec3 eye;
uniform vec2 range;
uniform vec4 flat_colour;   // a > 0: use it instead of the colour map
uniform sampler2D colormap;
out vec4 colour;
void main() {
  vec3 n = normalize(v_normal);
  vec3 to_eye = normalize(eye - v_position);
  if (dot(n, to_eye) < 0.0) n = -n;
  vec3 base = flat_colour.a > 0.0 ? flat_colour.rgb
      : texture(colormap, vec2(0.5 / 256.0 + clamp((v_scalar - range.x) / (range.y - range.x), 0.0, 1.0) * 255.0 / 256.0, 0.5)).rgb;
  float diffuse = max(dot(n, to_eye), 0.0);
  float specular = pow(max(dot(n, to_eye), 0.0), 40.0);
  colour = vec4(base * (0.28 + 0.72 * diffuse) + vec3(0.22 * specular), 1.0);
})";

const char* kLineVertex = R"(#version 330 core
in vec3 position;
uniform mat4 view_projection;
void main() { gl_Position = view_projection * vec4(position, 1.0); })";

const char* kLineFragment = R"(#version 330 core
uniform vec4 line_colour;
out vec4 colour;
void main() { colour = line_colour; })";

Eigen::Matrix4f look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m.cast<float>();
}

Eigen::Matrix4f perspective(double fov_y_deg, double aspect, double near_m, double far_m) {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg * kPi / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0;
  return m.cast<float>();
}

}  // namespace

Camera fit_camera(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double azimuth_deg, double elevation_deg,
                  double fov_y_deg) {
  Camera c;
  c.target_m = 0.5 * (lo + hi);
  c.fov_y_deg = fov_y_deg;
  const double radius = 0.5 * (hi - lo).norm();
  const double az = azimuth_deg * kPi / 180.0, el = elevation_deg * kPi / 180.0;
  const Eigen::Vector3d dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  const double distance = radius / std::sin(0.5 * fov_y_deg * kPi / 180.0) * 1.05;
  c.eye_m = c.target_m + distance * dir;
  return c;
}

cv::Mat render_scene3d(GlContext& context, const std::vector<SceneMesh>& meshes, const Scene3DOptions& o) {
  const int fs = default_font_px(o.width_px, o.height_px);
  const bool bar = !o.colour_label.empty();
  const int right = bar ? std::max(16, fs) + 7 * fs + 30 : 0;
  const int top = o.title.empty() ? 0 : 2 * fs + 12;
  const int gw = std::max(16, o.width_px - right), gh = std::max(16, o.height_px - top);

  ValueRange range{0, 1};
  if (o.range) {
    range = *o.range;
  } else {
    double lo = INFINITY, hi = -INFINITY;
    for (const SceneMesh& m : meshes)
      if (m.mesh && !m.colour_bgr)
        for (float s : m.mesh->scalars) lo = std::min(lo, double(s)), hi = std::max(hi, double(s));
    if (hi > lo) range = {lo, hi};
  }
  const Colormap cmap(o.colormap);

  Framebuffer fb(context, gw, gh, o.samples);
  fb.begin(1.f, 1.f, 1.f);
  const GlFunctions& gl = context.gl();
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  const Camera& cam = o.camera;
  const double distance = (cam.eye_m - cam.target_m).norm();
  const Eigen::Matrix4f vp =
      perspective(cam.fov_y_deg, double(gw) / gh, 0.02 * distance, 4.0 * distance) * look_at(cam.eye_m, cam.target_m, cam.up);
  {
    GlProgram program(context, kMeshVertex, kMeshFragment, {"position", "normal", "scalar"});
    GlColormapTexture texture(context, cmap.table256());
    program.use();
    texture.bind(0);
    gl.Uniform1i(program.uniform("colormap"), 0);
    gl.UniformMatrix4fv(program.uniform("view_projection"), 1, GL_FALSE, vp.data());
    gl.Uniform3f(program.uniform("eye"), float(cam.eye_m.x()), float(cam.eye_m.y()), float(cam.eye_m.z()));
    gl.Uniform2f(program.uniform("range"), float(range.lo), float(range.hi));
    for (const SceneMesh& m : meshes) {
      if (!m.mesh || m.mesh->indices.empty()) continue;
      const TriangleMesh& t = *m.mesh;
      std::vector<float> vertices;
      vertices.reserve(7 * t.positions_m.size());
      for (std::size_t k = 0; k < t.positions_m.size(); ++k) {
        vertices.insert(vertices.end(), {t.positions_m[k].x(), t.positions_m[k].y(), t.positions_m[k].z(),
                                         t.normals[k].x(), t.normals[k].y(), t.normals[k].z(),
                                         k < t.scalars.size() ? t.scalars[k] : 0.f});
      }
      if (m.colour_bgr)
        gl.Uniform4f(program.uniform("flat_colour"), float((*m.colour_bgr)[2] / 255), float((*m.colour_bgr)[1] / 255),
                     float((*m.colour_bgr)[0] / 255), 1.f);
      else
        gl.Uniform4f(program.uniform("flat_colour"), 0.f, 0.f, 0.f, 0.f);
      GlMesh mesh(context, vertices, {3, 3, 1}, t.indices);
      mesh.draw(GL_TRIANGLES);
    }
  }
  auto draw_lines = [&](const std::vector<float>& v, const cv::Scalar& bgr) {
    GlProgram program(context, kLineVertex, kLineFragment, {"position"});
    program.use();
    gl.UniformMatrix4fv(program.uniform("view_projection"), 1, GL_FALSE, vp.data());
    gl.Uniform4f(program.uniform("line_colour"), float(bgr[2] / 255), float(bgr[1] / 255), float(bgr[0] / 255), 1.f);
    GlMesh lines(context, v, {3});
    lines.draw(GL_LINES);
  };
  if (!o.lines.empty()) {
    std::vector<float> v;
    for (const Polyline3D& line : o.lines)
      for (std::size_t k = 1; k < line.points_m.size(); ++k)
        for (const Eigen::Vector3d& p : {line.points_m[k - 1], line.points_m[k]})
          v.insert(v.end(), {float(p.x()), float(p.y()), float(p.z())});
    if (!v.empty()) draw_lines(v, o.line_colour_bgr);
  }
  if (o.box_m) {
    const Eigen::Vector3d& lo = o.box_m->first;
    const Eigen::Vector3d& hi = o.box_m->second;
    std::vector<float> v;
    for (int c = 0; c < 8; ++c)
      for (int a = 0; a < 3; ++a)
        if (!((c >> a) & 1)) {
          for (int end : {c, c | (1 << a)}) {
            const Eigen::Vector3d p((end & 1) ? hi.x() : lo.x(), (end & 2) ? hi.y() : lo.y(), (end & 4) ? hi.z() : lo.z());
            v.insert(v.end(), {float(p.x()), float(p.y()), float(p.z())});
          }
        }
    draw_lines(v, cv::Scalar(64, 64, 64));
  }
  gl.Disable(GL_DEPTH_TEST);
  cv::Mat gl_image = fb.read_bgr();

  cv::Mat image(o.height_px, o.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  gl_image.copyTo(image(cv::Rect(0, top, gw, gh)));
  AxesStyle style;
  style.font_px = fs;
  if (bar) {
    const int bar_h = gh * 2 / 3;
    draw_colour_bar(image, cv::Rect(gw + fs / 2, top + (gh - bar_h) / 2, std::max(16, fs), bar_h), cmap, range,
                    o.colour_label, style);
  }
  if (!o.title.empty())
    draw_text(image, o.title, {o.width_px / 2, fs / 2 + 4}, fs + 4, {0, 0, 0}, HAlign::kCenter, VAlign::kTop);
  return image;
}

}  // namespace panto::render
