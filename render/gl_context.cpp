#include "render/gl_context.h"

#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace panto::render {

GlBackend parse_gl_backend(std::string_view name) {
  if (name == "osmesa") return GlBackend::kOsmesa;
  if (name == "egl" || name == "egl_surfaceless") return GlBackend::kEglSurfaceless;
  throw std::invalid_argument("render.gl_backend = \"" + std::string(name) +
                              "\": expected \"osmesa\" or \"egl\"");
}

std::string to_string(GlBackend backend) {
  return backend == GlBackend::kOsmesa ? "osmesa" : "egl";
}

GlBackend default_gl_backend() {
  const char* env = std::getenv("PANTO_GL_BACKEND");
  if (env == nullptr || *env == '\0') return GlBackend::kOsmesa;
  const std::string name = env;
  if (name == "osmesa") return GlBackend::kOsmesa;
  if (name == "egl" || name == "egl_surfaceless") return GlBackend::kEglSurfaceless;
  throw std::invalid_argument("PANTO_GL_BACKEND = \"" + name + "\": expected \"osmesa\" or \"egl\"");
}

std::string GlContext::description() const {
  auto str = [&](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(gl_.GetString(name));
    return std::string(s ? s : "?");
  };
  return str(GL_RENDERER) + " / " + str(GL_VERSION);
}

int GlContext::max_samples() const {
  GLint samples = 0;
  gl_.GetIntegerv(GL_MAX_SAMPLES, &samples);
  return samples;
}

namespace detail {
void set_llvmpipe_threads(int threads) {
  if (threads > 0) {
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  } else if (std::getenv("LP_NUM_THREADS") == nullptr) {
    const unsigned n = std::thread::hardware_concurrency();
    setenv("LP_NUM_THREADS", std::to_string(n > 0 ? n : 1).c_str(), 0);
  }
}
}  // namespace detail

std::unique_ptr<GlContext> make_gl_context(const GlContextOptions& options) {
  detail::set_llvmpipe_threads(options.llvmpipe_threads);
  switch (options.backend) {
    case GlBackend::kOsmesa: return detail::make_osmesa_context();
    case GlBackend::kEglSurfaceless: return detail::make_egl_context();
  }
  throw std::logic_error("unknown GlBackend");
}

}  // namespace panto::render
