#pragma once
// `socnav bench model`: how fast the model answers, measured (never asserted in tests).
//   - a checkpoint folder: whole decisions through EsocialnavModel (image encode, prefill, per
//     generated token, total), as the esocialnav policy runs them;
//   - "esocialnav-tiny-random": the embedded model's architecture with random weights, through
//     the same checkpoint path (answers are random_new_tokens long);
//   - "phi2-random": a Phi-2-sized language model (2.7B, F32) with random weights, prefill and
//     greedy decode, with tokens/s against this machine's memory bandwidth (a decode step reads
//     every weight once, so bandwidth / weight bytes bounds tokens/s).
// Reports medians over runs, peak RSS and the measured memcpy bandwidth. Torch-free header.
#include <nlohmann/json.hpp>
#include <string>

#include "common/image.h"

namespace socnav::model {

struct ModelBenchOptions {
  std::string model_dir;  // a checkpoint folder, or empty with `config`
  std::string config;     // "phi2-random" or "esocialnav-tiny-random"
  int layers = 0;         // phi2-random: decoder layers (0 = Phi-2's 32)
  int runs = 5;           // measured runs (after one warm-up)
  int threads = 1;
  int max_new_tokens = 128;       // checkpoint: stops at eos as the policy does
  int random_prompt_tokens = 64;  // phi2-random prompt length
  int random_new_tokens = 16;     // random configs: tokens decoded per run (no eos)
  std::string question = "What should the robot do?";
  bool dialog = false;  // the five-question dialog instead of one question
  Image image;     // empty: a seeded synthetic 384x384 frame
};

// Throws InputError for a bad folder, std::invalid_argument for an unknown config.
nlohmann::json run_model_bench(const ModelBenchOptions& options);

// memcpy bandwidth in GB/s (bytes read + written per second), best of a few copies of `bytes`.
double measure_memcpy_bandwidth_gbs(size_t bytes = size_t{512} << 20);
double peak_rss_mb();  // this process's maximum resident set so far

}  // namespace socnav::model
