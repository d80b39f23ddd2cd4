#pragma once
// Which people the robot's camera actually shows, so the annotator describes only what is in the
// frame. Two sources: the renderer's per-pixel instance ids (exact: field of view, occlusion by
// walls and by other people, image size), or, when no id image is available, geometry (the
// camera's horizontal field of view, range, line of sight past walls, and occlusion by nearer
// people's bodies). In agents/ because the observable oracle (oracle.h) reacts only to what the
// camera shows; the dataset annotator uses the same sets.
#include <vector>

#include "scenarios/scenario.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct VisiblePerson {
  int id = 0;      // person id (index into Snapshot::people)
  int pixels = 0;  // pixels of the person in the id image; 0 when found by geometry
};

struct VisibilityOptions {
  double max_range = 12.0;  // m, farther people are not described (too small to recognise)
  int min_pixels = 40;      // id image: fewer pixels than this is not "visible" (a sliver)
  double field_of_view = 0; // rad; 0: the camera's hfov; 2*pi or more: all round
  bool occlusion = true;    // false: walls and bodies hide nobody
};

// People inside the camera's horizontal field of view (centre within hfov/2 plus the body's
// angular radius), within max_range, with a clear line of sight past walls, and whose centre ray
// does not pass through a nearer person's body. Sorted by id.
std::vector<VisiblePerson> visible_by_geometry(const sim::Snapshot& snapshot,
                                               const scenarios::Scenario& scenario,
                                               const VisibilityOptions& options = {});

// The same test as a flag per index of snapshot.people (true: visible), for callers that walk
// the snapshot rather than the ids.
std::vector<bool> visible_mask(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                               const VisibilityOptions& options = {});

// People with at least min_pixels pixels in the id image and within max_range.
// pixels_per_person: (n_people) pixel counts of each person id in the frame's instance-id image.
std::vector<VisiblePerson> visible_from_pixel_counts(const sim::Snapshot& snapshot,
                                                     const std::vector<int>& pixels_per_person,
                                                     const VisibilityOptions& options = {});

}  // namespace socnav::agents
