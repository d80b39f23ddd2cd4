// Where the renderer is linked (frame_renderer.h): a pointer that frame_renderer.cpp's static
// initialiser sets. Its own file because the Python module links frame_renderer.cpp but none of
// the CLI's hand-off.
#include "sim/cli/frame_renderer.h"

namespace socnav::cli {
namespace {

// Constant-initialised, so frame_renderer.cpp's static initialiser may set it in any order.
const RendererLink* renderer_link = nullptr;

}  // namespace

const RendererLink* linked_renderer() { return renderer_link; }
void set_linked_renderer(const RendererLink* link) { renderer_link = link; }

}  // namespace socnav::cli
