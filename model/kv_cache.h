#pragma once
// The key/value cache of a language model: per layer, keys and values of every token seen so
// far, in buffers allocated once for `capacity` tokens (grown by doubling when exceeded), so a
// decode step copies only the new token's keys and values. It also carries what the next step
// needs to continue a sequence: each row's next position and, for left-padded batches, which
// cached keys are real tokens. truncate() rewinds to a prefix (a shared system prompt, the
// previous turns of a dialog) without recomputing it.
#include <ATen/ATen.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace socnav::model {

class KvCache {
 public:
  KvCache(int layers, int64_t batch, int64_t kv_heads, int64_t head_dim, int64_t capacity);

  int64_t length() const { return length_; }  // tokens stored (every layer alike)
  int64_t capacity() const { return capacity_; }
  int64_t batch() const { return batch_; }
  int layers() const { return static_cast<int>(keys_.size()); }

  // Writes k, v (B, Hkv, T, D) after the stored tokens of `layer` and returns that layer's keys
  // and values so far, (B, Hkv, length() + T, D) views. commit(T) once every layer has appended.
  std::pair<at::Tensor, at::Tensor> append(int layer, const at::Tensor& k, const at::Tensor& v);
  void commit(int64_t tokens);
  void truncate(int64_t length);  // keep the first `length` tokens
  void clear() { truncate(0); }

  // (B) int64: the position the next token of each row gets. Starts at 0.
  at::Tensor& next_positions() { return next_positions_; }
  // (B, length()) bool: real (true) or padding (false) keys; undefined while every key is real.
  const at::Tensor& key_valid() const { return key_valid_; }
  void set_key_valid(at::Tensor valid) { key_valid_ = std::move(valid); }

  size_t bytes() const;  // memory held by the buffers

 private:
  void grow(int64_t needed);
  int64_t batch_, kv_heads_, head_dim_, capacity_, length_ = 0;
  std::vector<at::Tensor> keys_, values_;  // (B, Hkv, capacity, D)
  at::Tensor next_positions_;
  at::Tensor key_valid_;
};

}  // namespace socnav::model
