#pragma once
// Recorded pedestrian tracks from a CSV file in the ETH/UCY / TrajNet layout: one row per
// (frame or time, id, x, y), comma-, tab- or space-separated, an optional header line, '#'
// comments. Bad rows throw InputError with file:line:column.
#include <map>
#include <string>
#include <vector>

#include "sim/core/types.h"

namespace socnav::agents {

struct TrackSample {
  double time = 0;       // the file's frame or time value, as written
  sim::Vec2 position{0, 0};  // m
};

struct Tracks {
  std::string file;
  std::map<long long, std::vector<TrackSample>> by_id;  // samples strictly increasing in time
  double first_time = 0;                                // earliest time in the file
};

Tracks load_tracks(const std::string& path);
Tracks parse_tracks(const std::string& text, const std::string& file_name);

// Position and velocity of a track at time `t` (same units as the file; `time_scale` s per file
// unit turns the velocity into m/s). Linear between samples; false outside the track.
bool track_state(const std::vector<TrackSample>& track, double t, double time_scale,
                 sim::Vec2& position, sim::Vec2& velocity);

}  // namespace socnav::agents
