#pragma once
// Safetensors weights files (https://github.com/huggingface/safetensors), read memory-mapped and
// written atomically. Layout: 8-byte little-endian header length N, N bytes of JSON
// {"NAME": {"dtype": "F32", "shape": [..], "data_offsets": [begin, end]}, "__metadata__": {..}},
// then the data buffer (offsets are relative to its start). Never pickles.
//
// Reading checks everything a broken or hostile file could get wrong (header length, JSON, a
// name written twice in the header (JSON parsers keep one silently), dtypes, shapes, offsets
// inside the buffer, contiguous and non-overlapping, size = numel x dtype size) and throws
// socnav::InputError naming the file and the tensor. Tensors are zero-copy views
// of a private (copy-on-write) mapping: writing to one never touches the file, and each tensor
// keeps the mapping alive through its deleter, so it stays valid after the SafetensorsFile goes.
// This header pulls in ATen; include it only from model/ sources that need tensors.
#include <torch/types.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace socnav::model {

// Largest JSON header accepted (the reference implementation's limit is 100 MB too).
constexpr std::uint64_t kSafetensorsMaxHeaderBytes = 100ull * 1024 * 1024;

// dtype names as written in the header ("F32", "BF16", ...) and back.
torch::ScalarType safetensors_dtype(const std::string& name);  // throws std::invalid_argument
std::string safetensors_dtype_name(torch::ScalarType type);     // throws std::invalid_argument

class SafetensorsFile : public std::enable_shared_from_this<SafetensorsFile> {
 public:
  // Maps and validates the whole header; throws InputError("PATH: ...") on any problem.
  static std::shared_ptr<SafetensorsFile> open(const std::string& path);
  ~SafetensorsFile();
  SafetensorsFile(const SafetensorsFile&) = delete;
  SafetensorsFile& operator=(const SafetensorsFile&) = delete;

  const std::string& path() const { return path_; }
  std::vector<std::string> names() const;  // in file order (by data offset)
  bool has(const std::string& name) const;
  // CPU tensor with the stored dtype and shape; zero-copy unless the data is misaligned for its
  // dtype, in which case it is copied. Unknown name: InputError naming file and tensor.
  torch::Tensor tensor(const std::string& name) const;
  std::vector<int64_t> shape(const std::string& name) const;
  torch::ScalarType dtype(const std::string& name) const;
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  std::uint64_t file_size() const { return file_size_; }

  struct Entry {
    std::string name;
    torch::ScalarType dtype;
    std::vector<int64_t> shape;
    std::uint64_t begin = 0, end = 0;  // byte offsets in the data buffer
  };

 private:
  SafetensorsFile() = default;
  const Entry& entry(const std::string& name) const;

  struct Mapping;
  std::string path_;
  std::shared_ptr<Mapping> mapping_;
  std::uint64_t file_size_ = 0;
  std::uint64_t data_start_ = 0;  // 8 + header length
  std::vector<Entry> entries_;    // by data offset
  std::map<std::string, size_t> index_;
  std::map<std::string, std::string> metadata_;
};

// Writes PATH atomically (temporary file in the same folder, fsync, rename). Tensors are written
// in the given order, as contiguous CPU copies with their own dtype; the header is padded with
// spaces to a multiple of 8 bytes so the data starts 8-byte aligned (a tensor after an odd-sized
// U8/BOOL one may be misaligned and is then copied on read, never wrong). Duplicate names or an
// unsupported dtype throw std::invalid_argument; I/O failures throw std::runtime_error.
void save_safetensors(const std::string& path,
                      const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                      const std::map<std::string, std::string>& metadata = {});

// Fetches NAME and checks its shape (-1 in `shape` matches any size) and, when given, its dtype.
// Errors: "FILE: tensor NAME: expected shape [..], got [..]", "...: missing", "...: expected
// dtype", and non-finite values (expect_finite).
torch::Tensor expect_tensor(const SafetensorsFile& file, const std::string& name,
                            const std::vector<int64_t>& shape,
                            std::optional<torch::ScalarType> dtype = std::nullopt);

// NaN and +-inf in a floating-point tensor (F32, F64, F16, BF16; other dtypes have none),
// counted on the raw bits without allocating (a contiguous tensor is read in place).
struct NonFiniteCount {
  int64_t count = 0;
  int64_t first_index = -1;  // flat index of the first one; -1 when none
  std::string first;         // "nan", "inf" or "-inf"
};
NonFiniteCount count_non_finite(const torch::Tensor& t);
// Weights that load and answer garbage without a word are refused: InputError
// "FILE: tensor NAME: N non-finite values (first: nan at flat index I of M)".
void expect_finite(const std::string& file, const std::string& name, const torch::Tensor& t);

// Several files seen as one (a sharded checkpoint, or the parts of a TinyLLaVA folder): tensor
// names must be unique across files. A file added with a prefix shows its tensors as
// prefix + name (a sub-folder part seen under its merged names).
class SafetensorsSet {
 public:
  static SafetensorsSet open(const std::vector<std::string>& paths);
  // Throws InputError on a name already in the set.
  void add(std::shared_ptr<SafetensorsFile> file, const std::string& name_prefix = "");
  bool has(const std::string& name) const;
  torch::Tensor tensor(const std::string& name) const;
  std::vector<int64_t> shape(const std::string& name) const;
  const SafetensorsFile& file_of(const std::string& name) const;  // InputError when missing
  std::vector<std::string> names() const;                         // file by file, in file order
  const std::vector<std::shared_ptr<SafetensorsFile>>& files() const { return files_; }

 private:
  std::string stored_name(const std::string& name) const;
  std::vector<std::shared_ptr<SafetensorsFile>> files_;
  std::vector<std::string> prefixes_;    // by file
  std::map<std::string, size_t> owner_;  // (prefixed) tensor name -> index into files_
};

struct CheckpointLayout;
// Every weights file of a checkpoint (model/checkpoint.h), memory-mapped, under merged names.
SafetensorsSet open_checkpoint_weights(const CheckpointLayout& layout);

std::string shape_string(const std::vector<int64_t>& shape);  // "[2, 3]"

}  // namespace socnav::model
