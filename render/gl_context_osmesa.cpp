// OSMesa backend. Only libOSMesa is linked (see render/CMakeLists.txt).
#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "render/gl_context.h"

namespace panto::render::detail {
namespace {

// The window-system buffer is never read (all drawing goes to FBOs), so a small one does.
constexpr int kOsmesaBufferSize_px = 16;

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr)
      throw std::runtime_error("OSMesa: cannot create a GL 3.3 core-profile context");
    buffer_.resize(std::size_t(4) * kOsmesaBufferSize_px * kOsmesaBufferSize_px);
    make_current();
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    gl_ = load_gl_functions([](const char* name) {
      return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
    });
  }
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }

  void make_current() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kOsmesaBufferSize_px,
                           kOsmesaBufferSize_px))
      throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
  }
  GlBackend backend() const override { return GlBackend::kOsmesa; }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace panto::render::detail
