// Headless OpenGL context behind one small interface.
//
// Backends: OSMesa (default; Mesa's llvmpipe, core profile 3.3+, no display or GPU needed)
// and EGL surfaceless (EGL_MESA_platform_surfaceless; uses a GPU driver where one is
// present, else llvmpipe). Both render into framebuffer objects (render/framebuffer.h), so
// the renderers never touch a window-system buffer. libEGL is opened with dlopen only when
// the EGL backend is asked for, so an OSMesa process never has libGL/libEGL bound first.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "render/gl_functions.h"

namespace panto::render {

enum class GlBackend { kOsmesa, kEglSurfaceless };

/// "osmesa" or "egl"; throws std::invalid_argument naming the value otherwise.
GlBackend parse_gl_backend(std::string_view name);
std::string to_string(GlBackend backend);

/// The backend named by the environment variable PANTO_GL_BACKEND, OSMesa when unset.
GlBackend default_gl_backend();

struct GlContextOptions {
  GlBackend backend = default_gl_backend();
  /// llvmpipe rasteriser threads (LP_NUM_THREADS); 0 keeps the environment's value or, if
  /// unset, uses all hardware threads. Takes effect for the first context of a process.
  int llvmpipe_threads = 0;
};

/// A current GL context and its function table. Not copyable; one per thread.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  virtual void make_current() = 0;
  virtual GlBackend backend() const = 0;
  const GlFunctions& gl() const { return gl_; }
  /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile)".
  std::string description() const;
  /// Largest sample count for multisampled renderbuffers (GL_MAX_SAMPLES).
  int max_samples() const;

 protected:
  GlContext() = default;
  GlFunctions gl_;
};

/// Creates and makes current a context of the chosen backend. Throws std::runtime_error with
/// the reason when the backend is unavailable (e.g. no EGL surfaceless platform).
std::unique_ptr<GlContext> make_gl_context(const GlContextOptions& options = {});

namespace detail {
std::unique_ptr<GlContext> make_osmesa_context();
std::unique_ptr<GlContext> make_egl_context();
void set_llvmpipe_threads(int threads);
}  // namespace detail

}  // namespace panto::render
