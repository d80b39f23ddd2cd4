// Safetensors read/write: round trip of every dtype, zero-copy views, and one clear InputError for
// each way a file can be broken. Broken files are built byte by byte here.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "model/safetensors.h"
#include "common/input_error.h"
#include "tests/model_io/scratch_dir_test.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;

class SafetensorsTest : public ScratchDirTest {
 protected:
  // A file from a raw header string and a data buffer of `data_bytes` bytes.
  std::string write_raw(const std::string& name, const std::string& header, size_t data_bytes,
                        std::uint64_t declared_len = UINT64_MAX) {
    std::string p = path(name);
    std::ofstream out(p, std::ios::binary);
    std::uint64_t n = declared_len == UINT64_MAX ? header.size() : declared_len;
    out.write(reinterpret_cast<const char*>(&n), 8);
    out << header;
    out << std::string(data_bytes, '\0');
    return p;
  }
};

TEST_F(SafetensorsTest, RoundTripEveryDtypeWithMetadata) {
  torch::manual_seed(1);
  std::vector<std::pair<std::string, torch::Tensor>> tensors = {
      {"w.f32", torch::randn({3, 5})},
      {"w.f16", torch::randn({2, 3}).to(torch::kFloat16)},
      {"w.bf16", torch::randn({7}).to(torch::kBFloat16)},
      {"w.f64", torch::randn({2, 2}, torch::kFloat64)},
      {"ids.i64", torch::arange(0, 10, torch::kInt64).reshape({2, 5})},
      {"ids.i32", torch::arange(0, 4, torch::kInt32)},
      {"bytes.u8", torch::arange(0, 6, torch::kUInt8)},
      {"mask.bool", torch::tensor({true, false, true})},
      {"scalar", torch::tensor(3.5f)},          // shape []
      {"empty", torch::zeros({0, 4})},          // zero bytes
      {"strided", torch::randn({4, 6}).t()},    // non-contiguous input is saved contiguous
  };
  std::map<std::string, std::string> meta = {{"format", "pt"}, {"note", "round trip"}};
  save_safetensors(path("a.safetensors"), tensors, meta);

  auto f = SafetensorsFile::open(path("a.safetensors"));
  std::vector<std::string> expected_names;
  for (const auto& [n, t] : tensors) expected_names.push_back(n);
  EXPECT_EQ(f->names(), expected_names);  // written in order, read back in file order
  EXPECT_EQ(f->metadata(), meta);
  for (const auto& [n, t] : tensors) {
    SCOPED_TRACE(n);
    ASSERT_TRUE(f->has(n));
    torch::Tensor r = f->tensor(n);
    EXPECT_EQ(r.scalar_type(), t.scalar_type());
    EXPECT_EQ(r.sizes(), t.sizes());
    EXPECT_EQ(f->shape(n), t.sizes().vec());
    EXPECT_TRUE(torch::equal(r, t));
  }
  EXPECT_FALSE(f->has("nope"));
  // The header is padded so the data buffer starts 8-byte aligned (first tensor zero-copy).
  std::ifstream in(path("a.safetensors"), std::ios::binary);
  std::uint64_t header_len = 0;
  in.read(reinterpret_cast<char*>(&header_len), 8);
  EXPECT_EQ((8 + header_len) % 8, 0u);
}

TEST_F(SafetensorsTest, TensorsAreViewsOfTheMappingAndOutliveTheFile) {
  save_safetensors(path("v.safetensors"), {{"x", torch::arange(0, 1000, torch::kFloat32)}});
  torch::Tensor a, b;
  {
    auto f = SafetensorsFile::open(path("v.safetensors"));
    a = f->tensor("x");
    b = f->tensor("x");
    EXPECT_EQ(a.data_ptr(), b.data_ptr());  // same mapped bytes: no copy
  }
  // The file object is gone; the views keep the mapping alive.
  EXPECT_FLOAT_EQ(a[999].item<float>(), 999.0f);
  // Writing through a view is copy-on-write: the file on disk is untouched.
  a.mul_(2);
  auto g = SafetensorsFile::open(path("v.safetensors"));
  EXPECT_FLOAT_EQ(g->tensor("x")[10].item<float>(), 10.0f);
}

TEST_F(SafetensorsTest, SaveIsAtomicAndLeavesNoTemporary) {
  save_safetensors(path("x.safetensors"), {{"a", torch::ones({2})}});
  save_safetensors(path("x.safetensors"), {{"b", torch::zeros({3})}});  // replaces
  auto f = SafetensorsFile::open(path("x.safetensors"));
  EXPECT_EQ(f->names(), std::vector<std::string>{"b"});
  int files = 0;
  for (const auto& e : fs::directory_iterator(root_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST_F(SafetensorsTest, SaveRejectsDuplicateNamesAndUnsupportedDtypes) {
  EXPECT_THROW(save_safetensors(path("d.safetensors"), {{"a", torch::ones({1})},
                                                        {"a", torch::ones({1})}}),
               std::invalid_argument);
  EXPECT_THROW(save_safetensors(path("c.safetensors"),
                                {{"z", torch::ones({1}, torch::kComplexFloat)}}),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(path("d.safetensors")));
}

TEST_F(SafetensorsTest, HeaderNotJson) {
  std::string p = write_raw("bad.safetensors", "{\"a\": {\"dtype\": \"F32\",", 0);
  expect_input_error([&] { SafetensorsFile::open(p); }, {p, "not valid JSON"});
}

TEST_F(SafetensorsTest, HeaderNotAnObject) {
  std::string p = write_raw("arr.safetensors", "[1, 2]  ", 0);
  expect_input_error([&] { SafetensorsFile::open(p); }, {p, "JSON object"});
}

TEST_F(SafetensorsTest, TruncatedFiles) {
  // Shorter than the length field.
  std::string p1 = path("short.safetensors");
  std::ofstream(p1, std::ios::binary) << "abc";
  expect_input_error([&] { SafetensorsFile::open(p1); }, {p1, "truncated"});
  // Header length larger than what follows.
  std::string p2 = write_raw("hdr.safetensors", "{}", 0, 4096);
  expect_input_error([&] { SafetensorsFile::open(p2); }, {p2, "truncated", "4096"});
  // Data cut off: a valid file with its last bytes removed.
  std::string p3 = path("cut.safetensors");
  save_safetensors(p3, {{"a", torch::ones({4})}, {"b", torch::ones({16})}});
  fs::resize_file(p3, fs::file_size(p3) - 10);
  expect_input_error([&] { SafetensorsFile::open(p3); }, {p3, "tensor b", "out of range"});
}

TEST_F(SafetensorsTest, AbsurdHeaderLength) {
  std::string p = write_raw("huge.safetensors", "{}", 0, 1ull << 40);
  expect_input_error([&] { SafetensorsFile::open(p); }, {p, "exceeds the limit"});
}

TEST_F(SafetensorsTest, OffsetsOutOfRange) {
  std::string p = write_raw(
      "oor.safetensors", R"({"w": {"dtype": "F32", "shape": [4], "data_offsets": [0, 160]}})", 16);
  expect_input_error([&] { SafetensorsFile::open(p); }, {p, "tensor w", "out of range"});
}

TEST_F(SafetensorsTest, OffsetsReversedOverlappingOrWithGaps) {
  std::string rev = write_raw(
      "rev.safetensors", R"({"w": {"dtype": "F32", "shape": [0], "data_offsets": [8, 4]}})", 8);
  expect_input_error([&] { SafetensorsFile::open(rev); }, {rev, "tensor w", "end before begin"});

  std::string overlap = write_raw(
      "ov.safetensors",
      R"({"a": {"dtype": "F32", "shape": [2], "data_offsets": [0, 8]},
          "b": {"dtype": "F32", "shape": [2], "data_offsets": [4, 12]}})",
      12);
  expect_input_error([&] { SafetensorsFile::open(overlap); }, {overlap, "tensor b", "overlaps"});

  std::string gap = write_raw(
      "gap.safetensors",
      R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]},
          "b": {"dtype": "F32", "shape": [1], "data_offsets": [8, 12]}})",
      12);
  expect_input_error([&] { SafetensorsFile::open(gap); }, {gap, "tensor b", "gap"});

  std::string tail = write_raw(
      "tail.safetensors", R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}})", 12);
  expect_input_error([&] { SafetensorsFile::open(tail); }, {tail, "12 bytes", "cover 4"});
}

TEST_F(SafetensorsTest, SizeDoesNotMatchShape) {
  std::string p = write_raw(
      "size.safetensors", R"({"w": {"dtype": "F16", "shape": [2, 3], "data_offsets": [0, 24]}})",
      24);
  expect_input_error([&] { SafetensorsFile::open(p); },
                     {p, "tensor w", "24 bytes", "F16", "[2, 3]", "12 bytes"});
}

TEST_F(SafetensorsTest, UnknownDtype) {
  std::string p = write_raw(
      "dt.safetensors", R"({"w": {"dtype": "F8_E4M3", "shape": [2], "data_offsets": [0, 2]}})", 2);
  expect_input_error([&] { SafetensorsFile::open(p); }, {p, "tensor w", "F8_E4M3", "BF16"});
}

TEST_F(SafetensorsTest, BadShapesAndKeys) {
  std::string neg = write_raw(
      "neg.safetensors", R"({"w": {"dtype": "F32", "shape": [-1], "data_offsets": [0, 0]}})", 0);
  expect_input_error([&] { SafetensorsFile::open(neg); }, {neg, "tensor w", "non-negative"});
  std::string miss = write_raw("miss.safetensors", R"({"w": {"dtype": "F32", "shape": [1]}})", 4);
  expect_input_error([&] { SafetensorsFile::open(miss); }, {miss, "tensor w", "data_offsets"});
  std::string extra = write_raw(
      "extra.safetensors",
      R"({"w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4], "x": 1}})", 4);
  expect_input_error([&] { SafetensorsFile::open(extra); }, {extra, "tensor w", "unknown key"});
  std::string meta = write_raw("meta.safetensors", R"({"__metadata__": {"a": 1}})", 0);
  expect_input_error([&] { SafetensorsFile::open(meta); }, {meta, "__metadata__.a"});
  std::string overflow = write_raw(
      "of.safetensors",
      R"({"w": {"dtype": "F32", "shape": [4294967296, 4294967296], "data_offsets": [0, 0]}})", 0);
  expect_input_error([&] { SafetensorsFile::open(overflow); }, {overflow, "tensor w", "too large"});
}

TEST_F(SafetensorsTest, MisalignedDataIsCopiedCorrectly) {
  // An unpadded header of odd length puts the F32 data at an odd address.
  std::string header = R"({"w": {"dtype": "F32", "shape": [2], "data_offsets": [0, 8]}})";
  ASSERT_NE((8 + header.size()) % 4, 0u);
  std::string p = path("odd.safetensors");
  {
    std::ofstream out(p, std::ios::binary);
    std::uint64_t n = header.size();
    out.write(reinterpret_cast<const char*>(&n), 8);
    out << header;
    float v[2] = {1.25f, -2.5f};
    out.write(reinterpret_cast<const char*>(v), 8);
  }
  auto f = SafetensorsFile::open(p);
  torch::Tensor w = f->tensor("w");
  EXPECT_FLOAT_EQ(w[0].item<float>(), 1.25f);
  EXPECT_FLOAT_EQ(w[1].item<float>(), -2.5f);
}

TEST_F(SafetensorsTest, ExpectTensorChecksShapeAndDtype) {
  save_safetensors(path("e.safetensors"), {{"proj.weight", torch::zeros({4, 8})}});
  auto f = SafetensorsFile::open(path("e.safetensors"));
  EXPECT_EQ(expect_tensor(*f, "proj.weight", {4, 8}).sizes(), (std::vector<int64_t>{4, 8}));
  EXPECT_EQ(expect_tensor(*f, "proj.weight", {-1, 8}, torch::kFloat32).size(0), 4);
  expect_input_error([&] { expect_tensor(*f, "proj.weight", {8, 4}); },
                     {path("e.safetensors"), "tensor proj.weight", "expected shape [8, 4], got [4, 8]"});
  expect_input_error([&] { expect_tensor(*f, "proj.weight", {4}); }, {"expected shape [4]"});
  expect_input_error([&] { expect_tensor(*f, "proj.weight", {4, 8}, torch::kBFloat16); },
                     {"tensor proj.weight", "expected dtype BF16, got F32"});
  expect_input_error([&] { expect_tensor(*f, "proj.bias", {4}); },
                     {path("e.safetensors"), "tensor proj.bias", "missing"});
  expect_input_error([&] { f->tensor("nope"); }, {"tensor nope", "missing"});
}

TEST_F(SafetensorsTest, MissingFileIsAnInputError) {
  expect_input_error([&] { SafetensorsFile::open(path("none.safetensors")); },
                     {"none.safetensors", "cannot open"});
}

TEST_F(SafetensorsTest, SetJoinsShardsAndRejectsDuplicates) {
  save_safetensors(path("s1.safetensors"), {{"a", torch::ones({1})}, {"b", torch::ones({2})}});
  save_safetensors(path("s2.safetensors"), {{"c", torch::ones({3})}});
  auto set = SafetensorsSet::open({path("s1.safetensors"), path("s2.safetensors")});
  EXPECT_EQ(set.names(), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(set.tensor("c").numel(), 3);
  EXPECT_EQ(set.file_of("b").path(), path("s1.safetensors"));
  expect_input_error([&] { set.tensor("d"); }, {"tensor d", "missing"});
  save_safetensors(path("s3.safetensors"), {{"b", torch::ones({2})}});
  expect_input_error(
      [&] { SafetensorsSet::open({path("s1.safetensors"), path("s3.safetensors")}); },
      {"s3.safetensors", "tensor b", "also present in"});
}

}  // namespace
}  // namespace socnav::model
