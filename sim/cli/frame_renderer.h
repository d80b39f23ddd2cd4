#pragma once
// The renderer the CLI hands to episodes. Kept behind one function so the rest of sim/ does
// not depend on how frames are drawn.
#include "sim/episode.h"

namespace socnav::cli {

// Returns an empty function while no renderer is built in; policies that need frames then fail
// with a clear message instead of seeing black images.
sim::FrameRenderer default_frame_renderer();

}  // namespace socnav::cli
