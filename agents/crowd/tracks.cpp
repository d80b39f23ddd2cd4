#include "agents/crowd/tracks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/core/csv.h"
#include "common/input_error.h"
#include "common/outside_file.h"

namespace socnav::agents {
Tracks parse_tracks(const std::string& text, const std::string& file_name) {
  Tracks tracks;
  tracks.file = file_name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool seen_data = false, first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    std::vector<sim::CsvField> fields = sim::split_csv_line(line);
    auto fail = [&](int column, const std::string& message) {
      throw InputError({file_name, line_no, column}, message);
    };
    double values[4];
    bool numeric = fields.size() == 4;
    for (size_t k = 0; numeric && k < 4; ++k)
      numeric = sim::parse_finite_number(fields[k].text, values[k]);
    if (first_content && !numeric) {
      first_content = false;
      bool words = true;  // a header line has no numbers at all
      for (const auto& f : fields) words = words && !sim::parse_finite_number(f.text, values[0]);
      if (words) continue;
    }
    first_content = false;
    if (fields.size() != 4) {
      fail(fields.size() > 4 ? fields[4].column : static_cast<int>(line.size()) + 1,
           "expected 4 fields (frame or time, id, x, y), got " + std::to_string(fields.size()));
    }
    static const char* kNames[4] = {"frame or time", "id", "x", "y"};
    for (size_t k = 0; k < 4; ++k) {
      if (!sim::parse_finite_number(fields[k].text, values[k])) {
        fail(fields[k].column, std::string("expected a finite number for ") + kNames[k] +
                                   ", got '" + fields[k].text + "'");
      }
    }
    if (std::floor(values[1]) != values[1] || std::abs(values[1]) > 1e15)
      fail(fields[1].column, "expected a whole-number id, got '" + fields[1].text + "'");
    if (std::abs(values[2]) > 1e6 || std::abs(values[3]) > 1e6)
      fail(fields[2].column, "coordinate out of range");
    auto& track = tracks.by_id[static_cast<long long>(values[1])];
    if (!track.empty() && values[0] <= track.back().time) {
      fail(fields[0].column, "time " + fields[0].text + " of id " + fields[1].text +
                                 " does not come after its previous sample");
    }
    track.push_back({values[0], {values[2], values[3]}});
    tracks.first_time = seen_data ? std::min(tracks.first_time, values[0]) : values[0];
    seen_data = true;
  }
  if (!seen_data) throw InputError({file_name, line_no > 0 ? line_no : 1, 1}, "no track rows");
  return tracks;
}

Tracks load_tracks(const std::string& path) {
  return parse_tracks(read_outside_file(path), path);
}

bool track_state(const std::vector<TrackSample>& track, double t, double time_scale,
                 sim::Vec2& position, sim::Vec2& velocity) {
  // Step times are sums of dt: allow rounding at the ends of a track.
  const double eps = 1e-9 * std::max(1.0, std::abs(t));
  if (track.empty() || t < track.front().time - eps || t > track.back().time + eps) return false;
  t = std::clamp(t, track.front().time, track.back().time);
  if (track.size() == 1) {
    position = track.front().position;
    velocity = sim::Vec2(0, 0);
    return true;
  }
  size_t k = 1;  // first sample after t (binary search; tracks are short but replay is per step)
  size_t lo = 1, hi = track.size() - 1;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (track[mid].time < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  k = lo;
  const TrackSample& a = track[k - 1];
  const TrackSample& b = track[k];
  const double u = (t - a.time) / (b.time - a.time);
  position = a.position + u * (b.position - a.position);
  velocity = (b.position - a.position) / ((b.time - a.time) * time_scale);
  return true;
}

}  // namespace socnav::agents
