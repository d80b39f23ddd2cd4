#include "sim/cli/frame_renderer.h"

namespace socnav::cli {

sim::FrameRenderer default_frame_renderer() { return {}; }

}  // namespace socnav::cli
