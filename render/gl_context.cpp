// OSMesa backend of GlContext: the one file in socnav that includes GL/osmesa.h.
#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "render/gl.h"

namespace socnav::render {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa needs a colour buffer to make a context current; real frames go to FBOs.
  std::vector<unsigned char> dummy = std::vector<unsigned char>(4 * 4 * 4);

  void bind() {
    if (!OSMesaMakeCurrent(context, dummy.data(), GL_UNSIGNED_BYTE, 4, 4))
      throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
};


std::unique_ptr<GlContext> GlContext::create() {
  // Core profile 3.3: the version the shaders are written for (llvmpipe here gives 4.5).
  const std::array<int, 11> attribs = {OSMESA_FORMAT,        OSMESA_RGBA,
                                       OSMESA_DEPTH_BITS,    0,
                                       OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                                       OSMESA_CONTEXT_MAJOR_VERSION, 3,
                                       OSMESA_CONTEXT_MINOR_VERSION, 3,
                                       0};
  auto impl = std::make_unique<Impl>();
  impl->context = OSMesaCreateContextAttribs(attribs.data(), nullptr);
  if (!impl->context) {
    throw std::runtime_error(
        "render: OSMesa could not create an OpenGL 3.3 core-profile context (needs Mesa's "
        "libOSMesa with llvmpipe, Debian package libosmesa6)");
  }
  impl->bind();
  return std::unique_ptr<GlContext>(new GlContext(std::move(impl)));
}

GlContext::GlContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

GlContext::~GlContext() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::make_current() {
  if (OSMesaGetCurrentContext() != impl_->context) impl_->bind();
}

std::string GlContext::description() const {
  auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return "OSMesa " + str(GL_VERSION) + " " + str(GL_RENDERER);
}

}  // namespace socnav::render
