#pragma once
// The dataset exporter: drives episodes of a suite with the teacher policy, and at decision
// frames renders the robot's camera, annotates the frame from the true state and writes the
// files the original Python TinyLLaVA / ESocialNav code reads (formats in
// /work/shared/reference/esocialnav.md, documented in docs/dataset.md):
//
//   DIR/images/000000.png ...   decision frames (RGB)
//   DIR/sft.json                train split, LLaVA conversations (five turns per frame)
//   DIR/dpo.json                train split, DPO turns {human, chosen, rejected}
//   DIR/eval.jsonl              test split, one question per line {question_id, image, text}
//   DIR/test.json               test split, the reference conversations (what eval-model scores)
//   DIR/samples.jsonl           every sample: split, scenario, episode seed, time, action, facts
//                               (facts.h), observation sentence ...
//   DIR/dataset.json            manifest: suite, seed, counts, teacher, visibility source
//
// Same suite, options and seed => the same bytes in every file.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agents/perception/visibility.h"
#include "scenarios/suite.h"
#include "common/image.h"
#include "sim/episode.h"
#include "sim/dataset/annotator.h"
#include "sim/dataset/dpo.h"

namespace socnav::sim::dataset {

// One rendered decision frame. person_pixels, when the renderer has an id image: (n_people)
// pixel counts of each person id; then visibility comes from it, else from geometry.
struct DatasetFrame {
  Image rgb;
  std::optional<std::vector<int>> person_pixels;
};
using DatasetRenderer = std::function<DatasetFrame(const Snapshot&, const scenarios::Scenario&)>;

struct ExportOptions {
  std::string out_dir;
  long samples = 100;         // frames to export (train + test)
  double split = 0.8;         // share of samples in the train split (by episode, see .cpp)
  std::uint64_t seed = 0;     // dataset seed: episode seeds and wording derive from it
  int stride = 2;             // take every stride-th decision of an episode
  int skip_decisions = 0;     // decisions skipped at the start of every episode
  int max_per_episode = 12;   // frames taken from one episode at most
  int max_rounds = 1000;      // passes over the suite's episodes before giving up
  double max_action_share = 1.0;  // no teacher action gets more than this share of `samples`
                                  // frames; decisions over the cap are skipped (the teacher's
                                  // actions are very unbalanced: mostly "continue forward")
  std::string teacher;        // policy that labels the action; "" = oracle when registered,
                              // else goal-straight
  // DAgger: the policy that drives the episodes while the teacher labels every state it visits
  // ("" = the teacher drives: the paper's static data). A model-backed driver reads its
  // checkpoint from driver_model ("" = the embedded default) and its frames from driver_frames.
  std::string driver;
  std::string driver_model;
  FrameRenderer driver_frames;
  // Add `samples` train frames to the earlier export in out_dir (its test split stays as it
  // was): DAgger aggregates every round's frames this way. Same teacher and observation only.
  bool append = false;
  // Observation sentences written before the first question of every sample (agents/planning/
  // route_words.h kinds: "route", "speed"); empty: the image alone (the paper's prompt).
  std::vector<std::string> observation;
  DpoScope dpo_scope = DpoScope::kAction;
  AnnotatorOptions annotator;
  VisibilityOptions visibility;
};

struct ExportSummary {
  long train = 0, test = 0;
  long episodes = 0;
  long dpo_pairs = 0;
  std::string teacher;
  std::string driver;                        // who drove the episodes (the teacher, or DAgger's)
  std::string visibility_source;             // "id-image" or "geometry"
  std::map<std::string, long> action_counts;  // canonical action sentence -> frames (all splits)
  // The teacher's action at every decision offered for a frame, those the share cap skipped
  // included: the action frequencies of the states themselves (the cap changes the frames').
  std::map<std::string, long> decision_action_counts;
};

// The teacher used when ExportOptions::teacher is empty.
std::string default_teacher();

// Throws InputError for bad suites/scenarios, std::invalid_argument for bad options.
ExportSummary export_dataset(const scenarios::Suite& suite, const ExportOptions& options,
                             const DatasetRenderer& render,
                             const std::function<void(long done)>& progress = {});

}  // namespace socnav::sim::dataset
