#pragma once
// A headless OpenGL 3.3+ core-profile context. This is the only interface in render/ that knows a
// context has to be created; gl_context.cpp is the only file that knows how (OSMesa, software
// llvmpipe). An EGL backend for GPUs would be a second implementation of the same class.
//
// A context belongs to the thread that created it and is made current there; create one per
// thread. Rendering goes to framebuffer objects; the context's own surface is a tiny dummy.
#include <memory>
#include <string>

namespace socnav::render {

class GlContext {
 public:
  // Creates a context and makes it current on the calling thread. Throws std::runtime_error
  // with the reason (no OSMesa, no core profile) when that is not possible.
  static std::unique_ptr<GlContext> create();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes this context current on the calling thread (cheap when it already is).
  void make_current();
  // "OSMesa <GL_VERSION> <GL_RENDERER>", for benchmark output and error messages.
  std::string description() const;

 private:
  struct Impl;
  explicit GlContext(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::render
