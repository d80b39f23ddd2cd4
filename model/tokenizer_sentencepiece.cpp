// SentencePiece through the dlmopen()ed shim (its own link-map namespace). See tokenizer_sentencepiece.h.
#include "model/tokenizer_sentencepiece.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "model/tokenizer_spm_shim/spm_shim.h"
#include "common/input_error.h"

#ifndef SOCNAV_SPM_SHIM_PATH
#define SOCNAV_SPM_SHIM_PATH ""
#endif

namespace socnav::model {
namespace {

constexpr size_t kErrCap = 512;

// The shim's functions, resolved once.
struct Shim {
  decltype(&socnav_spm_load) load;
  decltype(&socnav_spm_free) free;
  decltype(&socnav_spm_piece_size) piece_size;
  decltype(&socnav_spm_special_id) special_id;
  decltype(&socnav_spm_is_control) is_control;
  decltype(&socnav_spm_is_unknown) is_unknown;
  decltype(&socnav_spm_piece_to_id) piece_to_id;
  decltype(&socnav_spm_id_to_piece) id_to_piece;
  decltype(&socnav_spm_encode) encode;
  decltype(&socnav_spm_decode) decode;
  decltype(&socnav_spm_train) train;
};

std::string executable_dir() {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

const Shim& shim() {
  static Shim s;
  static std::once_flag once;
  static std::string failure;
  std::call_once(once, [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("SOCNAV_SENTENCEPIECE_SHIM")) candidates.push_back(env);
    if (*SOCNAV_SPM_SHIM_PATH) candidates.push_back(SOCNAV_SPM_SHIM_PATH);
    std::string dir = executable_dir();
    if (!dir.empty()) candidates.push_back(dir + "/libsocnav_sentencepiece.so");
    void* handle = nullptr;
    std::string tried;
    for (const auto& c : candidates) {
      // A new link-map namespace: sentencepiece, its protobuf copy and its own C++ runtime never
      // meet libtorch's libprotobuf. (RTLD_DEEPBIND is not enough: it binds sentencepiece to an
      // uninitialised std::cerr when the executable has a copy relocation for it.)
      handle = dlmopen(LM_ID_NEWLM, c.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle) break;
      tried += "\n  " + c + ": " + dlerror();
    }
    if (!handle) {
      failure = "SentencePiece support library libsocnav_sentencepiece.so not found (set "
                "SOCNAV_SENTENCEPIECE_SHIM); tried:" + tried;
      return;
    }
    auto sym = [&](const char* name) {
      void* p = dlsym(handle, name);
      if (!p) failure = std::string("libsocnav_sentencepiece.so lacks ") + name;
      return p;
    };
    s.load = reinterpret_cast<decltype(s.load)>(sym("socnav_spm_load"));
    s.free = reinterpret_cast<decltype(s.free)>(sym("socnav_spm_free"));
    s.piece_size = reinterpret_cast<decltype(s.piece_size)>(sym("socnav_spm_piece_size"));
    s.special_id = reinterpret_cast<decltype(s.special_id)>(sym("socnav_spm_special_id"));
    s.is_control = reinterpret_cast<decltype(s.is_control)>(sym("socnav_spm_is_control"));
    s.is_unknown = reinterpret_cast<decltype(s.is_unknown)>(sym("socnav_spm_is_unknown"));
    s.piece_to_id = reinterpret_cast<decltype(s.piece_to_id)>(sym("socnav_spm_piece_to_id"));
    s.id_to_piece = reinterpret_cast<decltype(s.id_to_piece)>(sym("socnav_spm_id_to_piece"));
    s.encode = reinterpret_cast<decltype(s.encode)>(sym("socnav_spm_encode"));
    s.decode = reinterpret_cast<decltype(s.decode)>(sym("socnav_spm_decode"));
    s.train = reinterpret_cast<decltype(s.train)>(sym("socnav_spm_train"));
  });
  if (!failure.empty()) throw std::runtime_error(failure);
  return s;
}

}  // namespace

std::unique_ptr<SentencePieceTokenizer> SentencePieceTokenizer::from_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(SourceLocation{path, 0, 0}, "SentencePiece model file not found");
  const Shim& s = shim();
  char err[kErrCap] = {0};
  socnav_spm* sp = s.load(path.c_str(), err, sizeof err);
  if (!sp) throw InputError(SourceLocation{path, 0, 0}, std::string("not a SentencePiece model: ") + err);
  std::unique_ptr<SentencePieceTokenizer> t(new SentencePieceTokenizer());
  t->path_ = path;
  t->sp_ = sp;
  for (int id = 0; id < s.piece_size(sp); ++id)
    if (s.is_control(sp, id)) {
      std::string piece = t->id_to_token(id);
      if (!piece.empty()) t->control_.emplace_back(piece, id);
    }
  std::stable_sort(t->control_.begin(), t->control_.end(),
                   [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  t->bos_id = s.special_id(sp, 1);
  t->eos_id = s.special_id(sp, 2);
  t->pad_id = s.special_id(sp, 3);
  return t;
}

SentencePieceTokenizer::~SentencePieceTokenizer() {
  if (sp_) shim().free(sp_);
}

std::vector<int> SentencePieceTokenizer::encode(const std::string& text) const {
  size_t bad = utf8_invalid_at(text);
  if (bad != std::string::npos)
    throw InputError(SourceLocation{"<text>", 0, 0},
                     "text is not valid UTF-8 at byte " + std::to_string(bad));
  const Shim& s = shim();
  std::vector<int> ids;
  auto encode_chunk = [&](size_t b, size_t e) {
    if (b >= e) return;
    // At most one id per byte plus the dummy prefix; retried if the library says more.
    std::vector<int> part(e - b + 8);
    char err[kErrCap] = {0};
    long n = s.encode(sp_, text.data() + b, e - b, part.data(), part.size(), err, sizeof err);
    if (n > static_cast<long>(part.size())) {
      part.resize(static_cast<size_t>(n));
      n = s.encode(sp_, text.data() + b, e - b, part.data(), part.size(), err, sizeof err);
    }
    if (n < 0) throw std::runtime_error(std::string("SentencePiece encode: ") + err);
    ids.insert(ids.end(), part.begin(), part.begin() + n);
  };
  size_t start = 0, i = 0;
  while (i < text.size()) {
    int hit = -1;
    size_t len = 0;
    for (const auto& [piece, id] : control_)
      if (text.compare(i, piece.size(), piece) == 0) {
        hit = id;
        len = piece.size();
        break;
      }
    if (hit < 0) {
      ++i;
      continue;
    }
    encode_chunk(start, i);
    ids.push_back(hit);
    start = i = i + len;
  }
  encode_chunk(start, text.size());
  return ids;
}

std::vector<std::string> SentencePieceTokenizer::encode_pieces(const std::string& text) const {
  std::vector<std::string> out;
  for (int id : encode(text)) out.push_back(id_to_token(id));
  return out;
}

std::string SentencePieceTokenizer::decode(const std::vector<int>& ids,
                                           bool skip_special_tokens) const {
  const Shim& s = shim();
  std::string out;
  std::vector<int> run;
  auto flush = [&] {
    if (run.empty()) return;
    std::string part(run.size() * 16 + 16, '\0');
    char err[kErrCap] = {0};
    long n = s.decode(sp_, run.data(), run.size(), part.data(), part.size(), err, sizeof err);
    if (n > static_cast<long>(part.size())) {
      part.resize(static_cast<size_t>(n));
      n = s.decode(sp_, run.data(), run.size(), part.data(), part.size(), err, sizeof err);
    }
    if (n < 0) throw std::runtime_error(std::string("SentencePiece decode: ") + err);
    out.append(part.data(), static_cast<size_t>(n));
    run.clear();
  };
  for (int id : ids) {
    if (id < 0 || id >= s.piece_size(sp_)) continue;  // not in the vocabulary: skipped
    if (s.is_control(sp_, id)) {  // SentencePiece drops these; show them unless asked not to
      flush();
      if (!skip_special_tokens) out += id_to_token(id);
      continue;
    }
    run.push_back(id);
  }
  flush();
  return utf8_lossy(out);
}

int SentencePieceTokenizer::token_id(const std::string& token) const {
  const Shim& s = shim();
  int id = s.piece_to_id(sp_, token.data(), token.size());
  // PieceToId answers unk for unknown pieces; only the unk piece itself maps to unk.
  if (s.is_unknown(sp_, id) && token != id_to_token(id)) return -1;
  return id;
}

std::string SentencePieceTokenizer::id_to_token(int id) const {
  const Shim& s = shim();
  std::string piece(64, '\0');
  long n = s.id_to_piece(sp_, id, piece.data(), piece.size());
  if (n < 0)
    throw std::out_of_range("token id " + std::to_string(id) + " is not in the vocabulary of " + path_);
  if (n > static_cast<long>(piece.size())) {
    piece.resize(static_cast<size_t>(n));
    s.id_to_piece(sp_, id, piece.data(), piece.size());
  }
  piece.resize(static_cast<size_t>(n));
  return piece;
}

bool SentencePieceTokenizer::is_special(int id) const {
  const Shim& s = shim();
  return s.is_control(sp_, id) || s.is_unknown(sp_, id);
}

size_t SentencePieceTokenizer::vocab_size() const {
  return static_cast<size_t>(shim().piece_size(sp_));
}

int SentencePieceTokenizer::unk_id() const { return shim().special_id(sp_, 0); }

void train_sentencepiece(const std::string& args) {
  char err[kErrCap] = {0};
  if (shim().train(args.c_str(), err, sizeof err) != 0)
    throw std::runtime_error(std::string("SentencePiece training failed: ") + err);
}

}  // namespace socnav::model
