#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets, tests/fuzz/corpus/<target>/, from the repo's own
files (scenarios, suites, track CSV, the embedded model's config.json and tokenizer.json) and a
few small hand-made inputs (safetensors files, HTTP requests, action answers). Run from anywhere;
the result is committed, so neither test_fuzz_smoke nor `make fuzz` needs it at build time.
Regression inputs of fixed findings live beside the seeds as regress-*.* and are kept."""
import json
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
CORPUS = os.path.join(HERE, "corpus")


def out(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def copy(target, rel, name=None):
    with open(os.path.join(ROOT, rel), "rb") as f:
        out(target, name or os.path.basename(rel), f.read())


for rel in ["scenarios/canonical/frontal_approach.yaml", "scenarios/canonical/narrow_doorway.yaml",
            "scenarios/canonical/join_group.yaml", "scenarios/classic/crowdnav_circle_crossing.yaml",
            "scenarios/sidewalk/campus_low.yaml"]:
    copy("scenario", rel)
out("scenario", "extends.yaml",
    "extends: frontal_approach.yaml\nname: fuzz_extends\nrobot: {max_speed: 0.8}\n")
out("scenario", "anchors.yaml", "a: &x [1, 2, {b: *x}]\nc: *x\n")

for rel in ["scenarios/suites/classic.yaml", "scenarios/suites/speed_model_grid.yaml",
            "scenarios/suites/density_samples.yaml"]:  # not latency.yaml: 600 episodes, 0.5 s in
    # Release but ~30 s under ASan + UBSan at -O1 on a loaded machine, over the 2 s input limit
    copy("suite", rel)

copy("tracks", "tests/data/crowd/tracks.csv")
copy("tracks", "tests/data/crowd/broken_tracks.csv")
out("tracks", "time_columns.csv", "time,id,x,y\n0.0,3,1,2\n0.5,3,1.5,2\n1.0,3,2,2.5\n0.0,4,-1,0\n")

copy("config", "model/weights/esocialnav-tiny/config.json")
out("config", "minimal.json", json.dumps({
    "architectures": ["TinyLlavaForConditionalGeneration"],
    "text_config": {"model_type": "phi", "hidden_size": 64, "num_hidden_layers": 2,
                    "num_attention_heads": 4, "intermediate_size": 128, "vocab_size": 300},
    "vision_config": {"model_type": "siglip_vision_model", "hidden_size": 32, "image_size": 32,
                      "patch_size": 8, "num_hidden_layers": 2, "num_attention_heads": 2,
                      "intermediate_size": 64}}))

copy("tokenizer", "model/weights/esocialnav-tiny/tokenizer.json", "esocialnav-tiny.json")
byte_chars = []  # GPT-2 byte-level alphabet: bytes_to_unicode()
bs = list(range(ord("!"), ord("~") + 1)) + list(range(0xA1, 0xAD)) + list(range(0xAE, 0x100))
cs, n = bs[:], 0
for b in range(256):
    if b not in bs:
        bs.append(b)
        cs.append(256 + n)
        n += 1
alphabet = [chr(c) for _, c in sorted(zip(bs, cs))]
vocab = {ch: i for i, ch in enumerate(alphabet)}
for merged in ["th", "the", "\u0120t", "\u0120the", "ro", "bot"]:
    vocab[merged] = len(vocab)
out("tokenizer", "tiny.json", json.dumps({
    "version": "1.0", "truncation": None, "padding": None, "normalizer": None,
    "added_tokens": [{"id": len(vocab), "content": "<|endoftext|>", "single_word": False,
                      "lstrip": False, "rstrip": False, "normalized": False, "special": True}],
    "pre_tokenizer": {"type": "ByteLevel", "add_prefix_space": False, "trim_offsets": True,
                      "use_regex": True},
    "post_processor": None, "decoder": {"type": "ByteLevel"},
    "model": {"type": "BPE", "dropout": None, "unk_token": None, "fuse_unk": False,
              "byte_fallback": False, "vocab": vocab,
              "merges": ["t h", "th e", "\u0120 t", "\u0120t he", "r o", "b ot"]}},
    ensure_ascii=False))


def safetensors(tensors, metadata=None, pad=True):
    header, data = {}, b""
    for name, dtype, shape, raw in tensors:
        header[name] = {"dtype": dtype, "shape": shape,
                        "data_offsets": [len(data), len(data) + len(raw)]}
        data += raw
    if metadata:
        header["__metadata__"] = metadata
    h = json.dumps(header).encode()
    if pad:
        h += b" " * (-len(h) % 8)
    return struct.pack("<Q", len(h)) + h + data


f32 = lambda *v: struct.pack("<%df" % len(v), *v)
out("safetensors", "two_f32.safetensors",
    safetensors([("a.weight", "F32", [2, 2], f32(1, 2, 3, 4)), ("a.bias", "F32", [2], f32(0, 1))],
                {"format": "pt"}))
out("safetensors", "mixed_dtypes.safetensors", safetensors([
    ("u8", "U8", [3], b"\x01\x02\x03"), ("f16", "F16", [2], b"\x00\x3c\x00\x7c"),
    ("bf16", "BF16", [1, 2], b"\x80\x3f\xc0\x7f"), ("i64", "I64", [1], struct.pack("<q", -5)),
    ("flag", "BOOL", [2], b"\x01\x00"), ("empty", "F32", [0, 4], b""),
    ("f64", "F64", [1], struct.pack("<d", float("nan")))], pad=False))
out("safetensors", "scalar.safetensors", safetensors([("s", "F32", [], f32(7.5))]))

out("action", "canonical.txt", "The robot should turn left at a slow speed.")
out("action", "yield.txt", "The robot should yield to the person on the left.")
out("action", "hedged.txt", "I think it should probably slow down, but do not stop; maybe veer right.")
out("action", "negated.txt", "Do not turn right. Don't speed up.")
out("action", "follow.txt", "Follow the person ahead at a moderate speed.")
out("action", "empty.txt", "")

# First byte: the size of the pieces the target feeds (1 + byte % 64).
out("http", "get_health.http", "\x10GET /health HTTP/1.1\r\nHost: x\r\n\r\n")
body = '{"messages":[{"role":"user","content":"What should the robot do?"}]}'
out("http", "post_chat.http", "\x07POST /v1/chat/completions?x=1 HTTP/1.1\r\nHost: x\r\n"
    "Content-Type: application/json\r\nContent-Length: %d\r\nExpect: 100-continue\r\n\r\n%s"
    % (len(body), body))
out("http", "chunked_pipelined.http", "\x03POST /v1/chat HTTP/1.1\r\nTransfer-Encoding: chunked\r\n"
    "\r\n5\r\nhello\r\n6;ext=1\r\n world\r\n0\r\nX-Trailer: 1\r\n\r\n"
    "GET /health HTTP/1.0\r\nConnection: keep-alive\r\n\r\n")
out("http", "bad_length.http", "\x20POST / HTTP/1.1\r\nContent-Length: -5\r\n\r\n")
