// EGL surfaceless backend. libEGL is opened with dlopen so that nothing of it is bound in a
// process that only uses OSMesa; GL entry points come from eglGetProcAddress.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "render/gl_context.h"

namespace panto::render::detail {
namespace {

struct EglApi {
  void* library = nullptr;
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLTERMINATEPROC Terminate = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
};

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("EGL surfaceless backend unavailable: " + what +
                           " (use the OSMesa backend: PANTO_GL_BACKEND=osmesa)");
}

EglApi load_egl() {
  EglApi egl;
  egl.library = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (egl.library == nullptr) fail(std::string("cannot load libEGL.so.1: ") + dlerror());
  egl.GetProcAddress =
      reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(egl.library, "eglGetProcAddress"));
  if (egl.GetProcAddress == nullptr) fail("libEGL.so.1 has no eglGetProcAddress");
  auto load = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(egl.GetProcAddress(name));
    if (fn == nullptr) fail(std::string("missing ") + name);
  };
  load(egl.QueryString, "eglQueryString");
  load(egl.GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT");
  load(egl.Initialize, "eglInitialize");
  load(egl.Terminate, "eglTerminate");
  load(egl.BindAPI, "eglBindAPI");
  load(egl.ChooseConfig, "eglChooseConfig");
  load(egl.CreateContext, "eglCreateContext");
  load(egl.DestroyContext, "eglDestroyContext");
  load(egl.MakeCurrent, "eglMakeCurrent");
  load(egl.GetError, "eglGetError");
  return egl;
}

class EglContext final : public GlContext {
 public:
  EglContext() : egl_(load_egl()) {
    const char* client_ext = egl_.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (client_ext == nullptr || std::strstr(client_ext, "EGL_MESA_platform_surfaceless") == nullptr)
      fail("client extension EGL_MESA_platform_surfaceless not offered");
    display_ = egl_.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY,
                                          nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !egl_.Initialize(display_, &major, &minor))
      fail("eglInitialize on the surfaceless platform failed (error 0x" + hex(egl_.GetError()) + ")");
    if (!egl_.BindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API) failed");
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n_configs = 0;
    // Surfaceless contexts ignore the config's surface; fall back to "no config" if none matches.
    if (!egl_.ChooseConfig(display_, config_attribs, &config, 1, &n_configs) || n_configs == 0)
      config = nullptr;
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = egl_.CreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT)
      fail("cannot create a GL 3.3 core context (error 0x" + hex(egl_.GetError()) + ")");
    make_current();
    gl_ = load_gl_functions([this](const char* name) {
      return reinterpret_cast<void*>(egl_.GetProcAddress(name));
    });
  }
  ~EglContext() override {
    egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    egl_.DestroyContext(display_, context_);
    egl_.Terminate(display_);
    // libEGL stays loaded: unloading it under live driver threads is not safe.
  }

  void make_current() override {
    if (!egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      fail("eglMakeCurrent without surface failed (error 0x" + hex(egl_.GetError()) + ")");
  }
  GlBackend backend() const override { return GlBackend::kEglSurfaceless; }

 private:
  static std::string hex(EGLint v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%x", static_cast<unsigned>(v));
    return buf;
  }
  EglApi egl_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace panto::render::detail
