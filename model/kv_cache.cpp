#include "model/kv_cache.h"

#include <algorithm>
#include <stdexcept>

namespace socnav::model {

KvCache::KvCache(int layers, int64_t batch, int64_t kv_heads, int64_t head_dim, int64_t capacity)
    : batch_(batch),
      kv_heads_(kv_heads),
      head_dim_(head_dim),
      capacity_(std::max<int64_t>(capacity, 1)) {
  for (int i = 0; i < layers; ++i) {
    keys_.push_back(at::empty({batch, kv_heads, capacity_, head_dim}));
    values_.push_back(at::empty({batch, kv_heads, capacity_, head_dim}));
  }
  next_positions_ = at::zeros({batch}, at::kLong);
}

void KvCache::grow(int64_t needed) {
  int64_t capacity = std::max(needed, capacity_ * 2);
  for (size_t i = 0; i < keys_.size(); ++i) {
    for (auto* buffers : {&keys_, &values_}) {
      at::Tensor bigger =
          at::empty({batch_, kv_heads_, capacity, head_dim_}, (*buffers)[i].options());
      bigger.narrow(2, 0, length_).copy_((*buffers)[i].narrow(2, 0, length_));
      (*buffers)[i] = bigger;
    }
  }
  capacity_ = capacity;
}

std::pair<at::Tensor, at::Tensor> KvCache::append(int layer, const at::Tensor& k,
                                                  const at::Tensor& v) {
  const int64_t t = k.size(2);
  if (k.size(0) != batch_ || k.size(1) != kv_heads_ || k.size(3) != head_dim_)
    throw std::invalid_argument("KvCache::append: keys do not match the cache's shape");
  if (length_ + t > capacity_) grow(length_ + t);
  keys_[layer].narrow(2, length_, t).copy_(k);
  values_[layer].narrow(2, length_, t).copy_(v);
  return {keys_[layer].narrow(2, 0, length_ + t), values_[layer].narrow(2, 0, length_ + t)};
}

void KvCache::commit(int64_t tokens) { length_ += tokens; }

void KvCache::truncate(int64_t length) {
  if (length < 0 || length > length_) throw std::invalid_argument("KvCache::truncate: bad length");
  length_ = length;
  if (key_valid_.defined()) key_valid_ = key_valid_.narrow(1, 0, length).clone();
  // Positions restart after the kept prefix: count its real tokens per row.
  next_positions_ = key_valid_.defined() ? key_valid_.sum(1).to(at::kLong)
                                         : at::full({batch_}, length, at::kLong);
}

size_t KvCache::bytes() const {
  size_t total = 0;
  for (const auto& t : keys_) total += t.numel() * t.element_size();
  for (const auto& t : values_) total += t.numel() * t.element_size();
  return total;
}

}  // namespace socnav::model
