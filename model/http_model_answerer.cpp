#include "model/http_model_answerer.h"

#include <chrono>
#include <stdexcept>

namespace socnav::model {

Answerer esocialnav_answerer(EsocialnavModel& model) {
  return [m = &model](const ChatQuery& q) {
    if (q.image.empty())
      throw std::invalid_argument("this model answers about an image: send an image_url part");
    GenerationOptions g;
    g.max_new_tokens = q.max_tokens;
    g.temperature = q.temperature;
    g.top_p = q.top_p;
    g.seed = q.seed;
    if (q.timeout_s > 0)
      g.deadline = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(q.timeout_s));
    AskTimings t;
    ChatAnswer out;
    out.text = m->ask(q.image, q.questions, g, &t);
    out.prompt_tokens = t.prompt_tokens;
    out.completion_tokens = t.generated_tokens;
    out.finish_reason = t.status == "eos" ? "stop" : "length";
    return out;
  };
}

}  // namespace socnav::model
