#!/usr/bin/python3
"""/health latency of `socnav serve` under load (issue 14, class 11).

Starts `socnav serve --port 0` (the embedded tiny model unless --model or --answerer says
otherwise), then holds, all at once:
  * --chats parallel clients, each sending chat completions (a small PNG frame and a question)
    back to back for the whole run;
  * --slow slowloris clients, each sending one header line every --slow-interval s and never
    finishing the request (reconnecting when the server drops them);
  * --idle connections that connect and send nothing (reconnecting when dropped).
While the load runs it probes GET /health --probes times (a fresh connection each, --probe-every
s apart) and reports the median and max latency, first without load, then under load, plus what
the chat clients saw. Standard library only.

  /usr/bin/python3 tests/bench/health_under_load.py --socnav build/socnav
"""
import argparse
import base64
import http.client
import json
import socket
import statistics
import struct
import subprocess
import sys
import threading
import time
import zlib


def png_rgb(width, height):
    """A left-bright RGB PNG (pure Python)."""
    rows = b""
    for y in range(height):
        row = bytearray([0])
        for x in range(width):
            v = 220 if 2 * x < width else 20
            row += bytes([v, v, (v + x + y) % 256])
        rows += bytes(row)

    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


class Load:
    def __init__(self, port, args):
        self.port = port
        self.args = args
        self.stop = threading.Event()
        self.lock = threading.Lock()
        self.chat_status = {}
        self.chat_ms = []
        self.slow_drops = 0
        self.idle_drops = 0
        url = "data:image/png;base64," + base64.b64encode(png_rgb(64, 48)).decode()
        self.body = json.dumps({"model": "esocialnav", "max_tokens": args.max_tokens, "messages": [
            {"role": "user", "content": [{"type": "text", "text": "What should the robot do?"},
                                         {"type": "image_url", "image_url": {"url": url}}]}]})

    def chat_loop(self):
        while not self.stop.is_set():
            t0 = time.monotonic()
            try:
                c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
                c.request("POST", "/v1/chat/completions", self.body, {"Content-Type": "application/json"})
                r = c.getresponse()
                r.read()
                key = str(r.status)
                c.close()
            except Exception as e:  # noqa: BLE001 - a benchmark counts every failure kind
                key = type(e).__name__
                time.sleep(0.1)
            with self.lock:
                self.chat_status[key] = self.chat_status.get(key, 0) + 1
                if key == "200":
                    self.chat_ms.append((time.monotonic() - t0) * 1000)

    def slow_loop(self, n):
        while not self.stop.is_set():
            try:
                s = socket.create_connection(("127.0.0.1", self.port), timeout=5)
                s.sendall(b"POST /v1/chat/completions HTTP/1.1\r\nHost: x\r\n")
                k = 0
                while not self.stop.wait(self.args.slow_interval):
                    s.sendall(b"X-Slow-%d-%d: %d\r\n" % (n, k, k))
                    k += 1
                s.close()
            except OSError:
                with self.lock:
                    self.slow_drops += 1
                self.stop.wait(0.2)

    def idle_loop(self):
        while not self.stop.is_set():
            try:
                s = socket.create_connection(("127.0.0.1", self.port), timeout=5)
                s.settimeout(0.5)
                while not self.stop.is_set():
                    try:
                        if s.recv(1) == b"":  # the server closed it
                            break
                    except socket.timeout:
                        continue
                s.close()
                with self.lock:
                    self.idle_drops += 1
            except OSError:
                self.stop.wait(0.2)

    def start(self):
        threads = [threading.Thread(target=self.idle_loop, daemon=True) for _ in range(self.args.idle)]
        threads += [threading.Thread(target=self.slow_loop, args=(i,), daemon=True) for i in range(self.args.slow)]
        threads += [threading.Thread(target=self.chat_loop, daemon=True) for _ in range(self.args.chats)]
        for t in threads:
            t.start()
        self.threads = threads


def probe(port, timeout):
    t0 = time.monotonic()
    try:
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
        c.request("GET", "/health")
        r = c.getresponse()
        r.read()
        c.close()
        ok = r.status == 200
    except Exception:  # noqa: BLE001
        ok = False
    return (time.monotonic() - t0) * 1000, ok


def probes(port, n, every, timeout):
    out = []
    for _ in range(n):
        out.append(probe(port, timeout))
        time.sleep(every)
    return out


def summary(samples):
    ms = [m for m, _ in samples]
    return {"probes": len(ms), "failed": sum(1 for _, ok in samples if not ok),
            "median_ms": round(statistics.median(ms), 1), "max_ms": round(max(ms), 1)}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--socnav", default="build/socnav")
    p.add_argument("--model", default="", help="checkpoint folder (default: the embedded tiny model)")
    p.add_argument("--answerer", default="model", help="model or image-rule")
    p.add_argument("--chats", type=int, default=50)
    p.add_argument("--slow", type=int, default=16)
    p.add_argument("--slow-interval", type=float, default=5.0)
    p.add_argument("--idle", type=int, default=16)
    p.add_argument("--probes", type=int, default=20)
    p.add_argument("--probe-every", type=float, default=0.5)
    p.add_argument("--probe-timeout", type=float, default=60)
    p.add_argument("--warmup", type=float, default=3.0, help="s of load before the first probe")
    p.add_argument("--max-tokens", type=int, default=16)
    p.add_argument("--serve-arg", action="append", default=[], help="extra argument for socnav serve")
    args = p.parse_args()

    cmd = [args.socnav, "serve", "--port", "0", "--answerer", args.answerer] + args.serve_arg
    if args.model:
        cmd += ["--model", args.model]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=sys.stderr, text=True)
    try:
        line = proc.stdout.readline()
        if "http://" not in line:
            sys.exit("socnav serve did not start: " + line)
        port = int(line.split("http://", 1)[1].split()[0].rsplit(":", 1)[1])
        quiet = summary(probes(port, 5, 0.1, args.probe_timeout))
        load = Load(port, args)
        load.start()
        time.sleep(args.warmup)
        t0 = time.monotonic()
        loaded = summary(probes(port, args.probes, args.probe_every, args.probe_timeout))
        elapsed = time.monotonic() - t0
        load.stop.set()
        with load.lock:
            chats = {"statuses": dict(load.chat_status),
                     "per_s": round(sum(load.chat_status.values()) / max(elapsed + args.warmup, 1e-9), 1),
                     "median_ms": round(statistics.median(load.chat_ms), 1) if load.chat_ms else None}
            drops = {"slow_reconnects": load.slow_drops, "idle_reconnects": load.idle_drops}
        report = {"load": {"chats": args.chats, "slow": args.slow, "idle": args.idle},
                  "health_quiet": quiet, "health_under_load": loaded, "chats": chats, "dropped": drops}
        print(json.dumps(report, indent=2))
        print("health under load: median %.1f ms, max %.1f ms over %d probes (%d failed); quiet median %.1f ms"
              % (loaded["median_ms"], loaded["max_ms"], loaded["probes"], loaded["failed"], quiet["median_ms"]))
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()


if __name__ == "__main__":
    main()
