// Safetensors read (mmap, strict validation) and atomic write. See safetensors.h.
#include "model/safetensors.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "model/checkpoint.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "safetensors data is little-endian");

struct DtypeInfo {
  const char* name;
  torch::ScalarType type;
};
constexpr DtypeInfo kDtypes[] = {
    {"F64", torch::kFloat64}, {"F32", torch::kFloat32}, {"F16", torch::kFloat16},
    {"BF16", torch::kBFloat16}, {"I64", torch::kInt64}, {"I32", torch::kInt32},
    {"I16", torch::kInt16},   {"I8", torch::kInt8},     {"U8", torch::kUInt8},
    {"BOOL", torch::kBool},
};

std::string known_dtypes() {
  std::string s;
  for (const auto& d : kDtypes) s += (s.empty() ? "" : ", ") + std::string(d.name);
  return s;
}

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError(SourceLocation{path, 0, 0}, message);
}

[[noreturn]] void fail_tensor(const std::string& path, const std::string& name,
                              const std::string& message) {
  fail(path, "tensor " + name + ": " + message);
}

}  // namespace

torch::ScalarType safetensors_dtype(const std::string& name) {
  for (const auto& d : kDtypes)
    if (name == d.name) return d.type;
  throw std::invalid_argument("unknown safetensors dtype '" + name + "' (known: " +
                              known_dtypes() + ")");
}

std::string safetensors_dtype_name(torch::ScalarType type) {
  for (const auto& d : kDtypes)
    if (type == d.type) return d.name;
  throw std::invalid_argument(std::string("dtype ") + c10::toString(type) +
                              " cannot be stored in safetensors (known: " + known_dtypes() + ")");
}

std::string shape_string(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// The whole file, mapped private and writable: copy-on-write, so in-place tensor ops are safe
// and never reach the file.
struct SafetensorsFile::Mapping {
  void* base = nullptr;
  size_t size = 0;
  ~Mapping() {
    if (base && base != MAP_FAILED) munmap(base, size);
  }
  const std::uint8_t* bytes() const { return static_cast<const std::uint8_t*>(base); }
};

SafetensorsFile::~SafetensorsFile() = default;

std::shared_ptr<SafetensorsFile> SafetensorsFile::open(const std::string& path) {
  std::shared_ptr<SafetensorsFile> f(new SafetensorsFile());
  f->path_ = path;

  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, std::string("cannot open safetensors file: ") + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(path, "not a regular file");
  }
  f->file_size_ = static_cast<std::uint64_t>(st.st_size);
  if (f->file_size_ < 8) {
    ::close(fd);
    fail(path, "truncated: " + std::to_string(f->file_size_) +
                   " bytes, expected at least the 8-byte header length");
  }
  f->mapping_ = std::make_shared<Mapping>();
  f->mapping_->size = static_cast<size_t>(f->file_size_);
  f->mapping_->base =
      mmap(nullptr, f->mapping_->size, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
  int map_errno = errno;
  ::close(fd);
  if (f->mapping_->base == MAP_FAILED) {
    f->mapping_->base = nullptr;
    fail(path, std::string("cannot map file: ") + std::strerror(map_errno));
  }
  const std::uint8_t* bytes = f->mapping_->bytes();

  std::uint64_t header_len = 0;
  std::memcpy(&header_len, bytes, 8);  // little-endian host (static_assert above)
  if (header_len > kSafetensorsMaxHeaderBytes)
    fail(path, "header length " + std::to_string(header_len) + " exceeds the limit of " +
                   std::to_string(kSafetensorsMaxHeaderBytes) + " bytes (not a safetensors file?)");
  if (header_len > f->file_size_ - 8)
    fail(path, "truncated: header length " + std::to_string(header_len) + " but only " +
                   std::to_string(f->file_size_ - 8) + " bytes follow the length field");
  if (header_len < 2) fail(path, "header length " + std::to_string(header_len) + " is too small");
  f->data_start_ = 8 + header_len;
  const std::uint64_t data_size = f->file_size_ - f->data_start_;

  const char* header_begin = reinterpret_cast<const char*>(bytes + 8);
  nlohmann::ordered_json header;
  // The JSON parser keeps the last of two equal keys without a word: a tensor (or a tensor's
  // "shape") written twice would load the wrong bytes. One key set per open object catches it.
  std::vector<std::set<std::string>> open_objects;
  std::vector<std::string> last_key{""};
  auto refuse_duplicates = [&](int /*depth*/, nlohmann::ordered_json::parse_event_t event,
                               nlohmann::ordered_json& parsed) {
    using Event = nlohmann::ordered_json::parse_event_t;
    if (event == Event::object_start) {
      open_objects.emplace_back();
      last_key.emplace_back();
    } else if (event == Event::object_end) {
      open_objects.pop_back();
      last_key.pop_back();
    } else if (event == Event::key) {
      const std::string key = parsed.get<std::string>();
      if (!open_objects.back().insert(key).second) {
        if (open_objects.size() == 1) fail_tensor(path, key, "appears twice in the header");
        fail_tensor(path, last_key[last_key.size() - 2],
                    "key '" + key + "' appears twice in its header entry");
      }
      last_key.back() = key;
    }
    return true;
  };
  try {
    header =
        nlohmann::ordered_json::parse(header_begin, header_begin + header_len, refuse_duplicates);
  } catch (const nlohmann::json::exception& e) {  // parse errors and 406 (1e400)
    fail(path, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) fail(path, "header must be a JSON object");

  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string& name = it.key();
    const auto& v = it.value();
    if (name == "__metadata__") {
      if (!v.is_object()) fail(path, "__metadata__ must be an object of strings");
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (!m.value().is_string()) fail(path, "__metadata__." + m.key() + " must be a string");
        f->metadata_[m.key()] = m.value().get<std::string>();
      }
      continue;
    }
    if (!v.is_object()) fail_tensor(path, name, "entry must be an object");
    for (auto k = v.begin(); k != v.end(); ++k)
      if (k.key() != "dtype" && k.key() != "shape" && k.key() != "data_offsets")
        fail_tensor(path, name, "unknown key '" + k.key() + "'");
    Entry e;
    e.name = name;
    if (!v.contains("dtype") || !v["dtype"].is_string())
      fail_tensor(path, name, "missing string 'dtype'");
    try {
      e.dtype = safetensors_dtype(v["dtype"].get<std::string>());
    } catch (const std::invalid_argument& err) {
      fail_tensor(path, name, err.what());
    }
    if (!v.contains("shape") || !v["shape"].is_array())
      fail_tensor(path, name, "missing array 'shape'");
    std::uint64_t numel = 1;
    for (const auto& d : v["shape"]) {
      if (!d.is_number_unsigned() && !(d.is_number_integer() && d.get<std::int64_t>() >= 0))
        fail_tensor(path, name, "shape entries must be non-negative integers, got " + d.dump());
      std::uint64_t n = d.get<std::uint64_t>();
      if (n > static_cast<std::uint64_t>(std::numeric_limits<int64_t>::max()) ||
          (n != 0 && numel > std::numeric_limits<std::uint64_t>::max() / n))
        fail_tensor(path, name, "shape " + v["shape"].dump() + " is too large");
      numel *= n;
      e.shape.push_back(static_cast<int64_t>(n));
    }
    const auto& off = v.contains("data_offsets") ? v["data_offsets"] : nlohmann::ordered_json();
    if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() ||
        !off[1].is_number_unsigned())
      fail_tensor(path, name, "'data_offsets' must be [begin, end] of non-negative integers");
    e.begin = off[0].get<std::uint64_t>();
    e.end = off[1].get<std::uint64_t>();
    if (e.begin > e.end)
      fail_tensor(path, name, "data_offsets [" + std::to_string(e.begin) + ", " +
                                  std::to_string(e.end) + "] end before begin");
    if (e.end > data_size)
      fail_tensor(path, name, "data_offsets [" + std::to_string(e.begin) + ", " +
                                  std::to_string(e.end) + "] out of range: the data buffer has " +
                                  std::to_string(data_size) + " bytes (file truncated?)");
    const std::uint64_t item = c10::elementSize(e.dtype);
    if (numel > std::numeric_limits<std::uint64_t>::max() / item ||
        e.end - e.begin != numel * item)
      fail_tensor(path, name, "data size " + std::to_string(e.end - e.begin) +
                                  " bytes does not match dtype " + v["dtype"].get<std::string>() +
                                  " x shape " + shape_string(e.shape) + " = " +
                                  std::to_string(numel * item) + " bytes");
    if (f->index_.count(name)) fail_tensor(path, name, "appears twice in the header");
    f->index_[name] = f->entries_.size();
    f->entries_.push_back(std::move(e));
  }

  // Tensors must tile the data buffer exactly: sorted by offset, each begins where the previous
  // ended, and the last ends at the end of the file.
  std::stable_sort(f->entries_.begin(), f->entries_.end(),
                   [](const Entry& a, const Entry& b) { return a.begin < b.begin; });
  std::uint64_t expected = 0;
  for (size_t i = 0; i < f->entries_.size(); ++i) {
    const Entry& e = f->entries_[i];
    if (e.begin < expected)
      fail_tensor(path, e.name, "data_offsets begin " + std::to_string(e.begin) +
                                    " overlaps the previous tensor " + f->entries_[i - 1].name +
                                    " (ends at " + std::to_string(expected) + ")");
    if (e.begin > expected)
      fail_tensor(path, e.name, "data_offsets begin " + std::to_string(e.begin) +
                                    " leaves a gap after byte " + std::to_string(expected));
    expected = e.end;
    f->index_[e.name] = i;
  }
  if (expected != data_size)
    fail(path, "data buffer has " + std::to_string(data_size) + " bytes but the tensors cover " +
                   std::to_string(expected));
  return f;
}

std::vector<std::string> SafetensorsFile::names() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

bool SafetensorsFile::has(const std::string& name) const { return index_.count(name) > 0; }

const SafetensorsFile::Entry& SafetensorsFile::entry(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end())
    fail_tensor(path_, name, "missing (the file has " + std::to_string(entries_.size()) +
                                 " tensors)");
  return entries_[it->second];
}

std::vector<int64_t> SafetensorsFile::shape(const std::string& name) const {
  return entry(name).shape;
}

torch::ScalarType SafetensorsFile::dtype(const std::string& name) const {
  return entry(name).dtype;
}

torch::Tensor SafetensorsFile::tensor(const std::string& name) const {
  const Entry& e = entry(name);
  auto options = torch::TensorOptions().dtype(e.dtype).device(torch::kCPU);
  std::uint8_t* data = static_cast<std::uint8_t*>(mapping_->base) + data_start_ + e.begin;
  if (reinterpret_cast<std::uintptr_t>(data) % c10::elementSize(e.dtype) != 0) {
    // Misaligned for its dtype (a writer that did not pad the header): copy once.
    torch::Tensor out = torch::empty(e.shape, options);
    // An empty tensor has no storage (data_ptr() is null): memcpy(nullptr, .., 0) is UB.
    if (e.end > e.begin) std::memcpy(out.data_ptr(), data, e.end - e.begin);
    return out;
  }
  std::shared_ptr<const Mapping> keep = mapping_;
  return torch::from_blob(data, e.shape, [keep](void*) mutable { keep.reset(); }, options);
}

void save_safetensors(const std::string& path,
                      const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                      const std::map<std::string, std::string>& metadata) {
  nlohmann::ordered_json header = nlohmann::ordered_json::object();
  if (!metadata.empty()) {
    header["__metadata__"] = nlohmann::ordered_json::object();
    for (const auto& [k, v] : metadata) header["__metadata__"][k] = v;
  }
  std::vector<torch::Tensor> data;
  data.reserve(tensors.size());
  std::uint64_t offset = 0;
  for (const auto& [name, t] : tensors) {
    if (name == "__metadata__" || name.empty())
      throw std::invalid_argument("save_safetensors: invalid tensor name '" + name + "'");
    if (header.contains(name))
      throw std::invalid_argument("save_safetensors: duplicate tensor name '" + name + "'");
    if (!t.defined()) throw std::invalid_argument("save_safetensors: tensor " + name + " is undefined");
    torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    std::uint64_t bytes = static_cast<std::uint64_t>(c.numel()) * c.element_size();
    header[name] = {{"dtype", safetensors_dtype_name(c.scalar_type())},
                    {"shape", c.sizes().vec()},
                    {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
    data.push_back(c);
  }
  std::string json = header.dump();
  json.append((8 - json.size() % 8) % 8, ' ');
  std::uint64_t header_len = json.size();

  std::string tmp = path + ".tmp." + std::to_string(::getpid());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  auto write_all = [&](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    while (n > 0) {
      ssize_t w = ::write(fd, c, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        int err = errno;
        ::close(fd);
        ::unlink(tmp.c_str());
        throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(err));
      }
      c += w;
      n -= static_cast<size_t>(w);
    }
  };
  write_all(&header_len, 8);
  write_all(json.data(), json.size());
  for (const auto& c : data)
    if (c.numel() > 0) write_all(c.data_ptr(), static_cast<size_t>(c.numel()) * c.element_size());
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot flush " + tmp + ": " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(err));
  }
}

torch::Tensor expect_tensor(const SafetensorsFile& file, const std::string& name,
                            const std::vector<int64_t>& shape,
                            std::optional<torch::ScalarType> dtype) {
  std::vector<int64_t> got = file.shape(name);  // throws "missing" with file and tensor
  bool match = got.size() == shape.size();
  for (size_t i = 0; match && i < got.size(); ++i)
    if (shape[i] != -1 && shape[i] != got[i]) match = false;
  if (!match)
    fail_tensor(file.path(), name,
                "expected shape " + shape_string(shape) + ", got " + shape_string(got));
  if (dtype && file.dtype(name) != *dtype)
    fail_tensor(file.path(), name,
                "expected dtype " + safetensors_dtype_name(*dtype) + ", got " +
                    safetensors_dtype_name(file.dtype(name)));
  torch::Tensor t = file.tensor(name);
  expect_finite(file.path(), name, t);
  return t;
}

namespace {
// Counts the values whose exponent bits are all ones (NaN: mantissa non-zero, else +-inf).
template <typename Bits>
NonFiniteCount count_by_bits(const Bits* data, int64_t n, Bits exponent, Bits mantissa, Bits sign) {
  NonFiniteCount out;
  for (int64_t i = 0; i < n; ++i) {
    const Bits b = data[i];
    if ((b & exponent) != exponent) continue;
    if (out.count++ == 0) {
      out.first_index = i;
      out.first = (b & mantissa) ? "nan" : (b & sign) ? "-inf" : "inf";
    }
  }
  return out;
}
}  // namespace

NonFiniteCount count_non_finite(const torch::Tensor& t_in) {
  if (!t_in.defined() || t_in.numel() == 0) return {};
  const torch::Tensor t = t_in.is_contiguous() ? t_in : t_in.contiguous();
  const int64_t n = t.numel();
  switch (t.scalar_type()) {
    case torch::kFloat32:
      return count_by_bits<std::uint32_t>(static_cast<const std::uint32_t*>(t.data_ptr()), n,
                                          0x7f800000u, 0x007fffffu, 0x80000000u);
    case torch::kFloat64:
      return count_by_bits<std::uint64_t>(static_cast<const std::uint64_t*>(t.data_ptr()), n,
                                          0x7ff0000000000000ull, 0x000fffffffffffffull,
                                          0x8000000000000000ull);
    case torch::kFloat16:
      return count_by_bits<std::uint16_t>(static_cast<const std::uint16_t*>(t.data_ptr()), n,
                                          0x7c00, 0x03ff, 0x8000);
    case torch::kBFloat16:
      return count_by_bits<std::uint16_t>(static_cast<const std::uint16_t*>(t.data_ptr()), n,
                                          0x7f80, 0x007f, 0x8000);
    default:
      return {};
  }
}

void expect_finite(const std::string& file, const std::string& name, const torch::Tensor& t) {
  const NonFiniteCount bad = count_non_finite(t);
  if (bad.count == 0) return;
  fail_tensor(file, name,
              std::to_string(bad.count) + " non-finite value" + (bad.count == 1 ? "" : "s") +
                  " (first: " + bad.first + " at flat index " + std::to_string(bad.first_index) +
                  " of " + std::to_string(t.numel()) + "); the weights are corrupt");
}

SafetensorsSet SafetensorsSet::open(const std::vector<std::string>& paths) {
  SafetensorsSet set;
  for (const auto& p : paths) set.add(SafetensorsFile::open(p));
  return set;
}

void SafetensorsSet::add(std::shared_ptr<SafetensorsFile> file, const std::string& name_prefix) {
  for (const auto& name : file->names()) {
    auto it = owner_.find(name_prefix + name);
    if (it != owner_.end())
      fail_tensor(file->path(), name_prefix + name, "also present in " + files_[it->second]->path());
  }
  for (const auto& name : file->names()) owner_[name_prefix + name] = files_.size();
  files_.push_back(std::move(file));
  prefixes_.push_back(name_prefix);
}

bool SafetensorsSet::has(const std::string& name) const { return owner_.count(name) > 0; }

const SafetensorsFile& SafetensorsSet::file_of(const std::string& name) const {
  auto it = owner_.find(name);
  if (it == owner_.end()) {
    std::string where;
    for (const auto& f : files_) where += (where.empty() ? "" : ", ") + f->path();
    fail_tensor(where.empty() ? "<no safetensors files>" : where, name, "missing");
  }
  return *files_[it->second];
}

std::string SafetensorsSet::stored_name(const std::string& name) const {
  file_of(name);  // throws when missing
  return name.substr(prefixes_[owner_.at(name)].size());
}

torch::Tensor SafetensorsSet::tensor(const std::string& name) const {
  return file_of(name).tensor(stored_name(name));
}

std::vector<int64_t> SafetensorsSet::shape(const std::string& name) const {
  return file_of(name).shape(stored_name(name));
}

std::vector<std::string> SafetensorsSet::names() const {
  std::vector<std::string> out;
  for (size_t i = 0; i < files_.size(); ++i)
    for (auto& n : files_[i]->names()) out.push_back(prefixes_[i] + n);
  return out;
}

SafetensorsSet open_checkpoint_weights(const CheckpointLayout& layout) {
  SafetensorsSet set;
  for (const auto& [path, prefix] : layout.weight_files()) set.add(SafetensorsFile::open(path), prefix);
  return set;
}

}  // namespace socnav::model
