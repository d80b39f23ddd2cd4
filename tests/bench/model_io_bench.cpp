// Model io speed: BPE encoding, safetensors open + zero-copy view, and one decision's HTTP round
// trip (PNG + base64 + POST + decode) to a localhost ChatServer with the rule answerer.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "model/http_client.h"
#include "model/http_codec.h"
#include "model/http_server.h"
#include "model/safetensors.h"
#include "model/tokenizer_trainer.h"

namespace socnav::model {
namespace {

const std::string kSentences[] = {
    "The robot is moving forward on a sidewalk with a very low crowd density. ",
    "There is one human, a person wearing a black hat, moving from the northwest to the southwest at a slow speed. ",
    "The human will continue walking from the northwest to the southwest. ",
    "The robot should continue moving forward at a moderate speed. ",
    "The robot should stop, wait for clear path. "};

std::string corpus_text(size_t bytes) {
  std::string s;
  for (size_t i = 0; s.size() < bytes; ++i) s += kSentences[i % 5];
  return s;
}

void BM_BpeEncode(benchmark::State& state) {
  static auto tok = [] {
    BpeTrainOptions o;
    o.vocab_size = 2048;
    std::vector<std::string> lines(kSentences, kSentences + 5);
    return train_bpe(lines, o);
  }();
  std::string text = corpus_text(static_cast<size_t>(state.range(0)));
  size_t tokens = 0;
  for (auto _ : state) {
    auto ids = tok->encode(text);
    tokens = ids.size();
    benchmark::DoNotOptimize(ids);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
  state.counters["tokens"] = static_cast<double>(tokens);
}
BENCHMARK(BM_BpeEncode)->Arg(4096)->Arg(65536)->Unit(benchmark::kMicrosecond);

void BM_SafetensorsOpenAndView(benchmark::State& state) {
  // 64 tensors of 1 MiB F32: open parses the header and maps the file; views copy nothing.
  std::string path = (std::filesystem::temp_directory_path() / "socnav_bench.safetensors").string();
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  for (int i = 0; i < 64; ++i) tensors.emplace_back("w" + std::to_string(i), torch::ones({512, 512}));
  save_safetensors(path, tensors);
  for (auto _ : state) {
    auto f = SafetensorsFile::open(path);
    double sum = 0;
    for (const auto& n : f->names()) sum += f->tensor(n).data_ptr<float>()[0];
    benchmark::DoNotOptimize(sum);
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_SafetensorsOpenAndView)->Unit(benchmark::kMicrosecond);

Image test_frame(int side) {
  Image im;
  im.width = im.height = side;
  im.rgb.resize(static_cast<size_t>(side) * side * 3);
  for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = static_cast<std::uint8_t>((i * 31) ^ (i >> 7));
  return im;
}

void BM_PngEncode(benchmark::State& state) {
  Image im = test_frame(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(im));
}
BENCHMARK(BM_PngEncode)->Arg(384)->Unit(benchmark::kMillisecond);

void BM_PngDecode(benchmark::State& state) {
  std::string png = encode_png(test_frame(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(decode_image(png));
  state.counters["png_bytes"] = static_cast<double>(png.size());
}
BENCHMARK(BM_PngDecode)->Arg(384)->Unit(benchmark::kMillisecond);

// The same decision without sockets: request JSON built, parsed, image decoded, answered.
void BM_DecisionNoSockets(benchmark::State& state) {
  Image im = test_frame(static_cast<int>(state.range(0)));
  ChatClientOptions co;
  for (auto _ : state) {
    std::string body = chat_request_json(co, im, "What should the robot do?");
    benchmark::DoNotOptimize(handle_chat_completion(body, ServerOptions{}, image_rule_answer));
  }
}
BENCHMARK(BM_DecisionNoSockets)->Arg(384)->Unit(benchmark::kMillisecond);

void BM_HttpDecisionRoundTrip(benchmark::State& state) {
  ServerOptions so;
  so.port = 0;
  ChatServer server(so, image_rule_answer);
  server.start();
  ChatClientOptions co;
  co.endpoint = server.url();
  co.retries = 0;
  ChatClient client(co);
  Image im = test_frame(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    ChatReply r = client.ask(im, "What should the robot do?");
    if (!r.ok) state.SkipWithError(r.status.c_str());
  }
  server.stop();
}
BENCHMARK(BM_HttpDecisionRoundTrip)->Arg(384)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace socnav::model

BENCHMARK_MAIN();
