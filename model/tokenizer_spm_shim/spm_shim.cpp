// libsocnav_sentencepiece.so: see spm_shim.h for why this exists.
#include "model/tokenizer_spm_shim/spm_shim.h"

#include <sentencepiece_processor.h>
#include <sentencepiece_trainer.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

struct socnav_spm {
  sentencepiece::SentencePieceProcessor sp;
};

namespace {

void set_error(char* err, size_t cap, const std::string& message) {
  if (!err || cap == 0) return;
  size_t n = std::min(cap - 1, message.size());
  std::memcpy(err, message.data(), n);
  err[n] = '\0';
}

bool valid(const socnav_spm* spm, int id) { return id >= 0 && id < spm->sp.GetPieceSize(); }

}  // namespace

extern "C" {

socnav_spm* socnav_spm_load(const char* path, char* err, size_t err_cap) {
  try {
    auto* spm = new socnav_spm();
    auto status = spm->sp.Load(path);
    if (!status.ok()) {
      set_error(err, err_cap, status.ToString());
      delete spm;
      return nullptr;
    }
    return spm;
  } catch (const std::exception& e) {
    set_error(err, err_cap, e.what());
    return nullptr;
  }
}

void socnav_spm_free(socnav_spm* spm) { delete spm; }

int socnav_spm_piece_size(const socnav_spm* spm) { return spm->sp.GetPieceSize(); }

int socnav_spm_special_id(const socnav_spm* spm, int which) {
  switch (which) {
    case 0: return spm->sp.unk_id();
    case 1: return spm->sp.bos_id();
    case 2: return spm->sp.eos_id();
    case 3: return spm->sp.pad_id();
    default: return -1;
  }
}

int socnav_spm_is_control(const socnav_spm* spm, int id) {
  return valid(spm, id) && spm->sp.IsControl(id);
}

int socnav_spm_is_unknown(const socnav_spm* spm, int id) {
  return valid(spm, id) && spm->sp.IsUnknown(id);
}

int socnav_spm_piece_to_id(const socnav_spm* spm, const char* piece, size_t len) {
  return spm->sp.PieceToId(std::string_view(piece, len));
}

long socnav_spm_id_to_piece(const socnav_spm* spm, int id, char* out, size_t cap) {
  if (!valid(spm, id)) return -1;
  const std::string& p = spm->sp.IdToPiece(id);
  std::memcpy(out, p.data(), std::min(cap, p.size()));
  return static_cast<long>(p.size());
}

long socnav_spm_encode(const socnav_spm* spm, const char* text, size_t len, int* out, size_t cap,
                       char* err, size_t err_cap) {
  try {
    std::vector<int> ids;
    auto status = spm->sp.Encode(std::string_view(text, len), &ids);
    if (!status.ok()) {
      set_error(err, err_cap, status.ToString());
      return -1;
    }
    std::copy_n(ids.begin(), std::min(cap, ids.size()), out);
    return static_cast<long>(ids.size());
  } catch (const std::exception& e) {
    set_error(err, err_cap, e.what());
    return -1;
  }
}

long socnav_spm_decode(const socnav_spm* spm, const int* ids, size_t n, char* out, size_t cap,
                       char* err, size_t err_cap) {
  try {
    std::vector<int> v(ids, ids + n);
    for (int id : v)
      if (!valid(spm, id)) {
        set_error(err, err_cap, "invalid id " + std::to_string(id));
        return -1;
      }
    std::string text;
    auto status = spm->sp.Decode(v, &text);
    if (!status.ok()) {
      set_error(err, err_cap, status.ToString());
      return -1;
    }
    std::memcpy(out, text.data(), std::min(cap, text.size()));
    return static_cast<long>(text.size());
  } catch (const std::exception& e) {
    set_error(err, err_cap, e.what());
    return -1;
  }
}

int socnav_spm_train(const char* args, char* err, size_t err_cap) {
  try {
    auto status = sentencepiece::SentencePieceTrainer::Train(args);
    if (!status.ok()) {
      set_error(err, err_cap, status.ToString());
      return -1;
    }
    return 0;
  } catch (const std::exception& e) {
    set_error(err, err_cap, e.what());
    return -1;
  }
}

}  // extern "C"
