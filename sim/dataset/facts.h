#pragma once
// Per-frame fact targets: what the annotator knows about the visible scene, as a fixed list of
// yes/no facts. The stage-0 vision objective `facts` (model/train, docs/training.md) teaches the
// vision tower to see them, instead of matching captions whose wording changes per frame.
// Written to samples.jsonl ("facts") with the names in dataset.json ("fact_names").
#include <string>
#include <vector>

#include "sim/dataset/annotator.h"

namespace socnav::sim::dataset {

// Names, in the order of frame_facts(): "person_left_close", ..., "left_free", ...
const std::vector<std::string>& fact_names();
// 0/1 per fact of fact_names().
std::vector<int> frame_facts(const SceneFacts& facts);

}  // namespace socnav::sim::dataset
