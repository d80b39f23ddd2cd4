#pragma once
// A person as a low-poly articulated figure: ~20 parts (shoes, legs, pelvis, torso, arms, hands,
// neck, head, hair, optional cap and backpack), each an instance of a unit mesh. Proportions
// follow the person's height, girth follows their radius, colours follow their attributes, and
// legs and arms swing with the gait phase, with an amplitude that grows with walking speed.
#include <Eigen/Geometry>
#include <vector>

#include "render/meshes.h"
#include "sim/core/types.h"

namespace socnav::render {

struct FigurePart {
  MeshKind mesh = MeshKind::kBox;
  Eigen::Affine3f model = Eigen::Affine3f::Identity();  // unit mesh -> world (m)
  sim::Rgb colour;
};

// Levels of detail: triangle count is what costs on llvmpipe, and a person 10 m away is ~30 px
// tall. kFull ~560 triangles, kMedium ~250 (box limbs, no hands), kLow ~100 (one box per limb,
// torso, head; no shoes or hair).
enum class FigureDetail { kFull, kMedium, kLow };

// The detail a figure needs at `pixels` projected height.
FigureDetail detail_for_height(float pixels);

// Appends the parts of `person` (world frame, z up, standing on z = 0) to `out`.
void append_figure(const sim::PersonState& person, const sim::PersonAttributes& attributes,
                   FigureDetail detail, std::vector<FigurePart>& out);

// Swing amplitude of the legs (rad) at a walking speed (m/s): 0 standing, ~0.45 at 1.3 m/s.
float gait_amplitude(double speed);

}  // namespace socnav::render
