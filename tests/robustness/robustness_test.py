#!/usr/bin/env python3
"""vsplan-server under hostile clients: each attack as a test with its figure.

Every test starts the real server on 127.0.0.1 (port 0, default flags unless
the attack needs others), attacks it from this process over loopback,
measures, and checks the measured figures against the bars below (the
issue's figures are in tests/bench/RESULTS.md). One test per invocation:

  robustness_test.py --server BIN --cli CLI --scenarios DIR TEST [--report-only] [--figures FILE]

TEST is one of: slow_clients, bodies, cheap_requests, sigterm, finite_inputs,
dead_workers, memory, protocol, soak. --report-only measures and prints
without failing (to measure an older server: it may hang where this one
does not, so every wait here is bounded). --figures writes the figures as
JSON. The last line is "robustness TEST: N passed, M failed".
"""

import argparse
import copy
import http.client
import json
import os
import random
import re
import select
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

# -------------------------------------------------------------------- bars
HEALTH_P99_MS = 100.0          # /healthz under attack
POST_UNDER_ATTACK_S = 1.0      # a good POST while slow and idle connections are open
TIME_LIMIT_TOLERANCE = 0.20    # time_limit_ms honoured within 20 %
REFUSAL_MS = 100.0             # a limit refused before the bytes are read
ANSWER_TIMEOUT_S = 30.0        # every wait of this file is bounded by this
SOAK_RSS_GROWTH = 0.10         # RSS after warm-up grows less than this
SOAK_PLAN_STORE = 200          # plans the soak's server keeps (full after ~10 s)
SOAK_CLIENT_TIMEOUT_S = 10.0   # wrk's --timeout: an answer slower than this is a timeout

# A client's sent bytes an early answer can find still in loopback socket
# buffers (Linux autotunes them to a few MiB) beyond the 1 MiB body limit.
LOOPBACK_BUFFERED_BYTES = 16 << 20
BODIES_RSS_GROWTH_MB = 64.0    # the body attacks send 350 MiB in all

HEAVY_WINDOW_S = 5.0          # the good client plans this long beside two heavy ones

SLOW_CONNECTIONS = 200
IDLE_CONNECTIONS = 64
MAX_CORRESPONDENCES = 128      # the contract's maxItems
DEFAULT_MAX_PLAN_TIME_MS = 2000.0
# Twelve plans of 64 points (about 0.56 MB each) overflow it.
PLAN_STORE_TEST_BYTES = 4 << 20


class Results:
    def __init__(self, report_only):
        self.report_only = report_only
        self.passed = 0
        self.failed = []
        self.figures = {}

    def figure(self, name, value):
        self.figures[name] = value
        print("figure %s = %s" % (name, json.dumps(value)), flush=True)

    def expect(self, condition, what):
        if condition:
            self.passed += 1
            print("ok   %s" % what, flush=True)
        else:
            self.failed.append(what)
            print("FAIL %s" % what, flush=True)


# ------------------------------------------------------------------ server

class Server:
    """vsplan-server on 127.0.0.1 with a free port; stderr kept in a file."""

    def __init__(self, binary, flags=(), env=None):
        environment = {k: v for k, v in os.environ.items() if not k.startswith("VSPLAN_")}
        environment.update(env or {})
        self.log = tempfile.TemporaryFile()
        self.process = subprocess.Popen([binary, "--host", "127.0.0.1", "--port", "0"] + list(flags),
                                        stdout=subprocess.PIPE, stderr=self.log, stdin=subprocess.DEVNULL,
                                        env=environment)
        line = self.process.stdout.readline().decode()
        match = re.search(r"http://127\.0\.0\.1:(\d+)", line)
        if not match:
            raise RuntimeError("the server did not print its listening line: %r" % line)
        self.port = int(match.group(1))
        threading.Thread(target=self.process.stdout.read, daemon=True).start()
        self.wait_ready()

    def wait_ready(self):
        deadline = time.monotonic() + ANSWER_TIMEOUT_S
        while time.monotonic() < deadline:
            status, _, body, _ = request(self.port, "GET", "/readyz", timeout=2)
            if status == 200:
                ready = json.loads(body)
                if ready["idle_workers"] == ready["workers"]:
                    return
            time.sleep(0.05)
        raise RuntimeError("the server did not become ready")

    def pids(self):
        """The server's pid and its children's (the planning workers)."""
        children = []
        for task in os.listdir("/proc/%d/task" % self.process.pid):
            with open("/proc/%d/task/%s/children" % (self.process.pid, task)) as file:
                children += [int(p) for p in file.read().split()]
        return [self.process.pid] + children

    def rss_kb(self, pids=None):
        total = 0
        for pid in pids or self.pids():
            total += status_field(pid, "VmRSS")
        return total

    def metrics(self):
        _, _, body, _ = request(self.port, "GET", "/metrics")
        values = {}
        for line in body.decode().splitlines():
            if line and not line.startswith("#"):
                name, _, value = line.rpartition(" ")
                values[name] = float(value)
        return values

    def stop(self, timeout=ANSWER_TIMEOUT_S):
        """SIGTERM; (exit status or None when it had to be killed, seconds)."""
        started = time.monotonic()
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
        try:
            status = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            status = None
        return status, time.monotonic() - started


def status_field(pid, field):
    try:
        with open("/proc/%d/status" % pid) as file:
            for line in file:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError):
        pass
    return 0


def metric_sum(values, name, **labels):
    """The sum of the samples of `name` whose labels include `labels`."""
    total = 0.0
    for key, value in values.items():
        if key == name or key.startswith(name + "{"):
            if all('%s="%s"' % (k, v) in key for k, v in labels.items()):
                total += value
    return total


# -------------------------------------------------------------------- http

def request(port, method, path, body=None, headers=None, timeout=ANSWER_TIMEOUT_S):
    """One request on a new connection: (status, headers, body, seconds);
    status -1 when no answer came (the reason in body)."""
    started = time.monotonic()
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        all_headers = {"Content-Type": "application/json"} if body is not None else {}
        all_headers.update(headers or {})
        connection.request(method, path, body=body, headers=all_headers)
        response = connection.getresponse()
        data = response.read()
        return response.status, dict(response.getheaders()), data, time.monotonic() - started
    except (OSError, http.client.HTTPException) as error:
        return -1, {}, str(error).encode(), time.monotonic() - started
    finally:
        connection.close()


def post(port, body, timeout=ANSWER_TIMEOUT_S):
    data = body if isinstance(body, (bytes, str)) else json.dumps(body, separators=(",", ":"))
    return request(port, "POST", "/v1/plans", data, timeout=timeout)


def read_answer(sock, timeout):
    """The bytes a server sends until it closes or `timeout` passes."""
    sock.settimeout(0.2)
    data = b""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            chunk = sock.recv(65536)
        except socket.timeout:
            continue
        except OSError:
            break
        if not chunk:
            break
        data += chunk
    return data


def status_of(data):
    match = re.match(rb"HTTP/1\.[01] (\d{3})", data)
    return int(match.group(1)) if match else -1


def percentile(values, fraction):
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    return ordered[min(len(ordered) - 1, int(round(fraction * (len(ordered) - 1))))]


def health_probes(port, count, interval_s):
    """Latencies (ms) of `count` GET /healthz on fresh connections; a probe
    with no 200 within 1 s counts as 1000 ms or more."""
    latencies = []
    for _ in range(count):
        status, _, _, seconds = request(port, "GET", "/healthz", timeout=1.0)
        latencies.append(seconds * 1000.0 if status == 200 else max(1000.0, seconds * 1000.0))
        time.sleep(interval_s)
    return latencies


# ---------------------------------------------------------------- requests

class Requests:
    """Request bodies rendered by `vsplan synth` from the public scenarios."""

    def __init__(self, cli, scenarios):
        self.cli = cli
        self.scenarios = scenarios
        self.cache = {}

    def synth(self, name):
        if name not in self.cache:
            out = subprocess.run([self.cli, "synth", os.path.join(self.scenarios, name + ".json")],
                                 capture_output=True, check=True).stdout
            self.cache[name] = json.loads(out)
        return copy.deepcopy(self.cache[name])

    def dice(self):
        return self.synth("pinhole-dice-obstacle")

    def large(self, count=MAX_CORRESPONDENCES, degree=4, time_limit_ms=1000.0):
        """The dice scene with `count` seeded random points in the dice's box:
        the largest, slowest kind of request the server accepts."""
        key = ("large", count)
        if key not in self.cache:
            with open(os.path.join(self.scenarios, "pinhole-dice-obstacle.json")) as file:
                scenario = json.load(file)
            generator = random.Random(5)
            points = scenario["points_initial_m"]
            low = [min(p[k] for p in points) for k in range(3)]
            high = [max(p[k] for p in points) for k in range(3)]
            scenario["points_initial_m"] = [[generator.uniform(low[k], high[k]) for k in range(3)]
                                            for _ in range(count)]
            with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as file:
                json.dump(scenario, file)
            try:
                out = subprocess.run([self.cli, "synth", file.name], capture_output=True, check=True).stdout
            finally:
                os.unlink(file.name)
            self.cache[key] = json.loads(out)
        body = copy.deepcopy(self.cache[key])
        body["planner"].update(rotation_degree=degree, translation_degree=degree, time_limit_ms=time_limit_ms)
        return body

    def grid(self, count):
        """`count` distinct correspondences on a grid (sizes only matter)."""
        body = self.dice()
        columns = int((count * 640 / 480) ** 0.5) + 1
        body["correspondences"] = [{"initial": [1 + (i % columns) * 0.5, 1 + (i // columns) * 0.5],
                                    "desired": [2 + (i % columns) * 0.5, 2 + (i // columns) * 0.5]}
                                   for i in range(count)]
        return body


# ============================================================= the attacks

def open_slow_connections(port, count):
    sockets = []
    for _ in range(count):
        sock = socket.create_connection(("127.0.0.1", port), timeout=5)
        sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: ")
        sockets.append(sock)
    return sockets


def trickle(sockets, stop):
    """One byte a second on every socket, as a slowloris client sends."""
    while not stop.wait(1.0):
        for sock in sockets:
            try:
                sock.send(b"a")
            except OSError:
                pass


def open_idle_connections(port, count):
    """Half keep-alive connections after one request, half silent."""
    sockets = []
    for i in range(count):
        sock = socket.create_connection(("127.0.0.1", port), timeout=5)
        if i % 2 == 0:
            sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            sock.recv(65536)
        sockets.append(sock)
    return sockets


def test_slow_clients(arguments, results, requests):
    """Items 1 and 2: slow-header and idle connections against health and a POST."""
    server = Server(arguments.server)
    stop = threading.Event()
    slow = idle = []
    try:
        slow = open_slow_connections(server.port, SLOW_CONNECTIONS)
        sender = threading.Thread(target=trickle, args=(slow, stop), daemon=True)
        sender.start()
        idle = open_idle_connections(server.port, IDLE_CONNECTIONS)
        opened = time.monotonic()
        latencies = health_probes(server.port, 30, 0.1)
        status, _, _, post_s = post(server.port, requests.dice(), timeout=20)
        answered = sum(1 for ms in latencies if ms < 1000.0)
        results.figure("slow_clients.health_answered_within_1s", "%d/30" % answered)
        results.figure("slow_clients.health_p99_ms", round(percentile(latencies, 0.99), 2))
        results.figure("slow_clients.health_p50_ms", round(percentile(latencies, 0.50), 2))
        results.figure("slow_clients.post_s", round(post_s, 3) if status == 201 else "no 201 (%d) after %.1f s" %
                       (status, post_s))
        results.expect(answered == 30, "with %d slow-header and %d idle connections /healthz answers 30/30 within "
                       "1 s" % (SLOW_CONNECTIONS, IDLE_CONNECTIONS))
        results.expect(percentile(latencies, 0.99) < HEALTH_P99_MS, "/healthz p99 < %.0f ms" % HEALTH_P99_MS)
        results.expect(status == 201 and post_s < POST_UNDER_ATTACK_S, "a POST is answered 201 in < %.0f s" %
                       POST_UNDER_ATTACK_S)
        # The slow heads are refused at the header deadline (10 s of their
        # first byte), the idle keep-alive ones closed at 5 s.
        answer = read_answer(slow[0], max(0.5, 12.0 - (time.monotonic() - opened)))
        results.figure("slow_clients.slow_head_answer_s", round(time.monotonic() - opened, 2))
        results.expect(status_of(answer) == 408, "a slow head gets 408 at the header deadline (got %r)" % answer[:40])
        closed = read_answer(idle[0], 1.0) == b""
        results.figure("slow_clients.idle_closed_after_s", round(time.monotonic() - opened, 2))
        results.expect(closed, "an idle keep-alive connection is closed by the server")
    finally:
        stop.set()
        for sock in slow + idle:
            sock.close()
        server.stop()
    test_idle_post(arguments, results, requests)
    test_requests_per_connection(arguments, results)


def test_idle_post(arguments, results, requests):
    """Item 2: a fresh POST while idle keep-alive and silent connections are open."""
    server = Server(arguments.server)
    idle = []
    try:
        idle = open_idle_connections(server.port, 2 * IDLE_CONNECTIONS)
        status, _, _, post_s = post(server.port, requests.dice(), timeout=20)
        results.figure("idle.post_s", round(post_s, 3) if status == 201 else "no 201 (%d) after %.1f s" %
                       (status, post_s))
        results.expect(status == 201 and post_s < POST_UNDER_ATTACK_S,
                       "with %d idle connections a fresh POST is 201 in < %.0f s" % (2 * IDLE_CONNECTIONS,
                                                                                    POST_UNDER_ATTACK_S))
    finally:
        for sock in idle:
            sock.close()
        server.stop()


def test_requests_per_connection(arguments, results):
    """The 1000th request on a keep-alive connection is its last."""
    server = Server(arguments.server)
    try:
        connection = http.client.HTTPConnection("127.0.0.1", server.port, timeout=10)
        served = 0
        closing = None
        try:
            for _ in range(1001):
                connection.request("GET", "/healthz")
                response = connection.getresponse()
                response.read()
                served += 1
                if response.getheader("Connection") == "close":
                    closing = served
                    break
        except (OSError, http.client.HTTPException):
            pass
        results.figure("requests_per_connection", closing)
        results.expect(closing == 1000, "a connection serves 1000 requests, the last says Connection: close")
    finally:
        server.stop()


def send_until_answered(sock, head, chunks, limit_bytes):
    """Sends `head`, then `chunks()` until the server answers or `limit_bytes`
    are sent; (bytes sent after the head, answer, seconds)."""
    started = time.monotonic()
    sock.sendall(head)
    sent = 0
    answer = b""
    sock.setblocking(False)
    try:
        for chunk in chunks():
            readable, writable, _ = select.select([sock], [sock], [], 5.0)
            if readable:
                try:
                    answer = sock.recv(65536)
                except OSError:
                    pass
                break
            if not writable:
                break
            try:
                sent += sock.send(chunk)
            except BlockingIOError:
                continue
            except OSError:
                break
            if sent >= limit_bytes:
                break
        if not answer:
            readable, _, _, = select.select([sock], [], [], 5.0)
            if readable:
                answer = sock.recv(65536)
    finally:
        sock.setblocking(True)
    return sent, answer, time.monotonic() - started


def test_bodies(arguments, results, requests):
    """Item 3: the body limit for chunked, sized and unsized bodies."""
    server = Server(arguments.server)
    try:
        before = server.metrics()
        rss_before_kb = server.rss_kb()
        chunk = b"a" * 65536
        framed = b"%x\r\n%s\r\n" % (len(chunk), chunk)
        for mebibytes in (50, 300):
            sock = socket.create_connection(("127.0.0.1", server.port), timeout=10)
            head = (b"POST /v1/plans HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                    b"Transfer-Encoding: chunked\r\n\r\n")
            sent, answer, seconds = send_until_answered(sock, head, lambda: iter(lambda: framed, None),
                                                        mebibytes << 20)
            sock.close()
            results.figure("bodies.chunked_%dMiB" % mebibytes,
                           {"status": status_of(answer), "bytes_sent_before_answer": sent, "seconds": round(seconds, 3)})
            # What the client sent includes what the loopback socket buffers
            # hold (a few MiB); the server reads 1 MiB and answers.
            results.expect(status_of(answer) == 413 and sent < LOOPBACK_BUFFERED_BYTES,
                           "a chunked %d MiB body is 413 after %.1f MiB sent (the rest never sent)" %
                           (mebibytes, sent / 1048576.0))
        for name, extra in (("content_length", b""), ("expect_continue", b"Expect: 100-continue\r\n")):
            sock = socket.create_connection(("127.0.0.1", server.port), timeout=10)
            started = time.monotonic()
            sock.sendall(b"POST /v1/plans HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" + extra +
                         b"Content-Length: %d\r\n\r\n" % (100 << 20))
            answer = read_answer(sock, 3.0)
            seconds = time.monotonic() - started
            sock.close()
            results.figure("bodies.%s_100MiB" % name, {"first_line": answer.split(b"\r\n")[0].decode(),
                                                       "ms": round(seconds * 1000.0, 1)})
            results.expect(status_of(answer) == 413 and b"100 Continue" not in answer,
                           "Content-Length 100 MiB%s: 413 without reading the body%s" %
                           (" with Expect" if extra else "", " and without 100 Continue" if extra else ""))
        sock = socket.create_connection(("127.0.0.1", server.port), timeout=10)
        sock.sendall(b"POST /v1/plans HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\r\n{\"camera\":")
        answer = read_answer(sock, 3.0)
        sock.close()
        results.figure("bodies.unsized", answer.split(b"\r\n")[0].decode())
        results.expect(status_of(answer) == 411, "a POST without a length is 411")
        after = server.metrics()
        rss_growth_mb = (server.rss_kb() - rss_before_kb) / 1024.0
        results.figure("bodies.rss_growth_mb", round(rss_growth_mb, 1))
        # Bounded, not proportional to what was sent (350 MiB here; the old
        # server grew by 877 MB): freed receive buffers that malloc keeps and
        # first-touched pages vary from run to run (1 to 21 MB measured).
        results.expect(rss_growth_mb < BODIES_RSS_GROWTH_MB, "the server and workers grew < %.0f MB (%.1f MB)" %
                       (BODIES_RSS_GROWTH_MB, rss_growth_mb))
        restarts = after.get("vsplan_worker_restarts_total", 0) - before.get("vsplan_worker_restarts_total", 0)
        results.figure("bodies.worker_restarts", restarts)
        results.expect(restarts == 0, "no worker was restarted")
    finally:
        server.stop()


def timed_post(port, body, timeout=ANSWER_TIMEOUT_S):
    status, _, data, seconds = post(port, body, timeout)
    code = None
    if status >= 400:
        try:
            code = json.loads(data).get("code")
        except ValueError:
            pass
    return status, code, seconds, len(data)


def test_cheap_requests(arguments, results, requests):
    """Item 4: request sizes, time limits, and two heavy clients against a good one."""
    server = Server(arguments.server)
    try:
        for count in (10000, 1000):
            status, code, seconds, _ = timed_post(server.port, requests.grid(count))
            results.figure("cheap.%d_correspondences" % count, {"status": status, "code": code,
                                                                 "seconds": round(seconds, 3)})
            results.expect(status == 400 and code == "out_of_range" and seconds < 1.0,
                           "%d correspondences: 400 out_of_range in < 1 s" % count)
        status, code, seconds, size = timed_post(server.port, requests.large(time_limit_ms=1000.0))
        results.figure("cheap.largest_request", {"status": status, "code": code, "seconds": round(seconds, 3),
                                                 "answer_bytes": size})
        peaks = [status_field(pid, "VmHWM") for pid in server.pids()[1:]]
        results.figure("cheap.worker_peak_rss_mb", round(max(peaks) / 1024.0, 1) if peaks else None)
        for limit_ms, body in ((500.0, requests.large(time_limit_ms=500.0)),
                               (1000.0, requests.large(time_limit_ms=1000.0)),
                               (2000.0, requests.large(time_limit_ms=2000.0)),
                               (2000.0, requests.large(time_limit_ms=100000.0))):
            requested = body["planner"]["time_limit_ms"]
            status, code, seconds, _ = timed_post(server.port, body)
            ratio = seconds * 1000.0 / limit_ms
            results.figure("cheap.time_limit_%g_ms" % requested, {"status": status, "code": code,
                                                                   "seconds": round(seconds, 3),
                                                                   "ratio_to_limit": round(ratio, 3)})
            results.expect(status in (201, 422) and ratio <= 1.0 + TIME_LIMIT_TOLERANCE,
                           "time_limit_ms %g (effective %g): answered in %.2f s, within %d %%" %
                           (requested, limit_ms, seconds, TIME_LIMIT_TOLERANCE * 100))
        outliers = requests.large(time_limit_ms=500.0)
        generator = random.Random(2)
        for correspondence in outliers["correspondences"]:
            correspondence["desired"] = [generator.uniform(1, 638), generator.uniform(1, 478)]
        status, code, seconds, _ = timed_post(server.port, outliers)
        results.figure("cheap.random_correspondences_500ms", {"status": status, "code": code,
                                                               "seconds": round(seconds, 3)})
        results.expect(status == 422 and seconds <= 0.5 * (1.0 + TIME_LIMIT_TOLERANCE),
                       "128 random correspondences with time_limit_ms 500: 422 within 20 %")
        heavy_clients(server, results, requests)
    finally:
        server.stop()


def heavy_clients(server, results, requests):
    """Two clients that send the largest request with the longest time limit,
    back to back, while a good client plans dice and a prober checks health."""
    stop = threading.Event()
    heavy = requests.large(time_limit_ms=100000.0)

    def attack():
        while not stop.is_set():
            post(server.port, heavy, timeout=ANSWER_TIMEOUT_S)

    attackers = [threading.Thread(target=attack, daemon=True) for _ in range(2)]
    for thread in attackers:
        thread.start()
    time.sleep(0.5)
    good = []
    health = []
    prober_stop = threading.Event()

    def probe():
        while not prober_stop.is_set():
            status, _, _, seconds = request(server.port, "GET", "/healthz", timeout=1.0)
            health.append(seconds * 1000.0 if status == 200 else 1000.0)
            time.sleep(0.25)

    prober = threading.Thread(target=probe, daemon=True)
    prober.start()
    dice = requests.dice()
    started = time.monotonic()
    # At least 10 plans, and long enough for the prober's 11 probes and more.
    while len(good) < 10 or time.monotonic() - started < HEAVY_WINDOW_S:
        status, _, seconds, _ = timed_post(server.port, dice)
        good.append(seconds if status == 201 else float("inf"))
    prober_stop.set()
    prober.join()
    stop.set()
    for thread in attackers:
        thread.join(timeout=ANSWER_TIMEOUT_S)
    bound_s = DEFAULT_MAX_PLAN_TIME_MS / 1000.0 * (1.0 + TIME_LIMIT_TOLERANCE) + 0.5
    results.figure("cheap.good_client_latency_s", {"plans": len(good), "p50": round(percentile(good, 0.5), 3),
                                                   "max": round(max(good), 3)})
    results.figure("cheap.health_during_heavy_plans", {"answered_within_1s": "%d/%d" % (
        sum(1 for ms in health if ms < 1000.0), len(health)), "p99_ms": round(percentile(health, 0.99), 2)})
    results.expect(max(good) < bound_s, "a good client's plan waits at most one capped heavy plan (max %.2f s < "
                   "%.1f s)" % (max(good), bound_s))
    results.expect(percentile(health, 0.99) < HEALTH_P99_MS and len(health) >= 11,
                   "/healthz during heavy plans: p99 < %.0f ms over %d probes" % (HEALTH_P99_MS, len(health)))


def test_sigterm(arguments, results, requests):
    """Item 5: SIGTERM with 10 plan requests in flight and an idle connection."""
    server = Server(arguments.server)
    body = requests.large(count=64, degree=2, time_limit_ms=1000.0)
    answers = []
    lock = threading.Lock()

    def send():
        status, _, _, _ = post(server.port, body, timeout=ANSWER_TIMEOUT_S)
        with lock:
            answers.append(status)

    idle = socket.create_connection(("127.0.0.1", server.port), timeout=5)
    idle.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
    idle.recv(65536)
    threads = [threading.Thread(target=send) for _ in range(10)]
    for thread in threads:
        thread.start()
    time.sleep(0.3)  # every request is received; two are planning
    status, seconds = server.stop()
    for thread in threads:
        thread.join(timeout=ANSWER_TIMEOUT_S)
    refused = False
    try:
        socket.create_connection(("127.0.0.1", server.port), timeout=2).close()
    except OSError:
        refused = True
    idle_closed = read_answer(idle, 1.0) == b""
    idle.close()
    answered = sum(1 for s in answers if s in (201, 422))
    results.figure("sigterm", {"answered": "%d/10" % answered, "statuses": sorted(answers), "exit_status": status,
                               "exit_after_s": round(seconds, 2)})
    results.expect(answered == 10, "every accepted request is answered (%d/10)" % answered)
    results.expect(status == 0, "the server exits 0 (%r)" % status)
    results.expect(refused, "a new connection after the drain is refused")
    results.expect(idle_closed, "an idle keep-alive connection is closed at SIGTERM")


def numeric_leaves(node, path=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from numeric_leaves(value, path + (key,))
    elif isinstance(node, list):
        for index, value in enumerate(node[:1]):
            yield from numeric_leaves(value, path + (index,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path


def test_finite_inputs(arguments, results, requests):
    """Item 6: every numeric field at finite extremes, and the two known killers."""
    server = Server(arguments.server)
    try:
        dice = requests.dice()
        status, _, data, _ = post(server.port, dict(dice, scale={"distance_m": 1e154}))
        field = json.loads(data).get("field") if status == 400 else None
        results.figure("finite.scale_1e154", {"status": status, "field": field})
        results.expect(status == 400 and field == "/scale/distance_m", "scale.distance_m 1e154: 400 at its field")
        far = copy.deepcopy(dice)
        far["constraints"]["obstacles"][0]["center_m"] = [1e300, 0.0, 0.1]
        status, _, data, _ = post(server.port, far)
        field = json.loads(data).get("field") if status == 400 else None
        results.figure("finite.obstacle_1e300", {"status": status, "field": field})
        results.expect(status == 400 and field == "/constraints/obstacles/0/center_m/0",
                       "an obstacle centre at 1e300: 400 at its field")
        pbvs = requests.synth("pbvs-wang-known-target")
        pbvs.setdefault("constraints", {})["workspace"] = [{"normal": [0.0, 0.0, 1.0], "offset_m": -5.0}]
        cases = []
        for base in (dice, pbvs):
            for path in numeric_leaves(base):
                for value in (1e-300, 1e154, 1e300, -1e300):
                    body = copy.deepcopy(base)
                    node = body
                    for key in path[:-1]:
                        node = node[key]
                    node[path[-1]] = value
                    cases.append(("/".join(map(str, path)), value, body))
        outcomes = []
        lock = threading.Lock()

        def run(chunk):
            for name, value, body in chunk:
                status, code, seconds, _ = timed_post(server.port, body, timeout=20)
                with lock:
                    outcomes.append((name, value, status, code, seconds))

        workers = [threading.Thread(target=run, args=(cases[i::2],)) for i in range(2)]
        for thread in workers:
            thread.start()
        for thread in workers:
            thread.join()
        by_status = {}
        for _, _, status, _, _ in outcomes:
            by_status[str(status)] = by_status.get(str(status), 0) + 1
        failures = [o for o in outcomes if not (400 <= o[2] < 500 or o[2] == 201)]
        slowest = max(outcomes, key=lambda o: o[4])
        results.figure("finite.fields", {"requests": len(outcomes), "by_status": by_status,
                                         "slowest_s": round(slowest[4], 2), "slowest": "%s=%g" % slowest[:2],
                                         "failures": ["%s=%g: %d %s" % o[:4] for o in failures[:10]]})
        metrics = server.metrics()
        crashes = metrics.get("vsplan_worker_crashes_total", 0)
        results.expect(not failures, "every field at 1e-300, 1e154, 1e300, -1e300: 201 or 4xx, never 5xx (%d "
                       "requests)" % len(outcomes))
        results.expect(crashes == 0, "no worker crashed (%g)" % crashes)
        results.expect(slowest[4] < DEFAULT_MAX_PLAN_TIME_MS / 1000.0 * 1.5,
                       "the slowest answer took %.2f s (no worker held to the request timeout)" % slowest[4])
    finally:
        server.stop()


def test_dead_workers(arguments, results, requests):
    """Item 7: idle workers killed with SIGKILL, then requests at once."""
    server = Server(arguments.server)
    try:
        dice = requests.dice()
        statuses = []
        recoveries_ms = []
        zombies = 0
        for _ in range(5):
            workers = server.pids()[1:]
            for pid in workers:
                os.kill(pid, signal.SIGKILL)
            status, _, _, _ = post(server.port, dice, timeout=20)  # at once: no time to replace them
            statuses.append(status)
            started = time.monotonic()
            while time.monotonic() - started < 5.0:
                _, _, body, _ = request(server.port, "GET", "/readyz", timeout=2)
                ready = json.loads(body) if body.startswith(b"{") else {}
                alive = [pid for pid in server.pids()[1:] if pid not in workers]
                if ready.get("idle_workers") == 2 and len(alive) == 2:
                    break
                time.sleep(0.01)
            recoveries_ms.append((time.monotonic() - started) * 1000.0)
            time.sleep(0.2)
            zombies += sum(1 for pid in server.pids()[1:] if open("/proc/%d/stat" % pid).read().split()[2] == "Z")
        metrics = server.metrics()
        results.figure("dead_workers", {"post_after_kill": statuses, "readyz_recovered_ms_max":
                                        round(max(recoveries_ms), 1), "zombies": zombies,
                                        "restarts": metrics.get("vsplan_worker_restarts_total"),
                                        "retries": metrics.get("vsplan_worker_retries_total")})
        results.expect(statuses == [201] * 5, "a POST right after both idle workers are killed is 201, 5 times of 5")
        results.expect(max(recoveries_ms) < 1000.0, "/readyz reports two fresh idle workers within 1 s (%.0f ms)" %
                       max(recoveries_ms))
        results.expect(zombies == 0, "no zombie worker is left")
        results.expect(metrics.get("vsplan_worker_crashes_total", 0) == 0, "no request counted a crash")
    finally:
        server.stop()


def test_memory(arguments, results, requests):
    """Item 8: plan-store bytes, worker memory, and a million header fields."""
    server = Server(arguments.server, ["--plan-store-bytes", str(PLAN_STORE_TEST_BYTES)])
    try:
        ids = []
        body = requests.large(count=64, degree=2, time_limit_ms=1000.0)
        for _ in range(12):
            status, _, data, _ = post(server.port, body)
            if status == 201:
                ids.append(json.loads(data)["id"])
        metrics = server.metrics()
        stored = metrics.get("vsplan_plan_store_bytes", -1)
        first = request(server.port, "GET", "/v1/plans/" + ids[0])[0] if ids else None
        last = request(server.port, "GET", "/v1/plans/" + ids[-1])[0] if ids else None
        results.figure("memory.plan_store", {"plans_made": len(ids), "bytes_stored": stored,
                                             "capacity_bytes": PLAN_STORE_TEST_BYTES, "first_plan": first, "last_plan": last})
        results.expect(0 < stored <= PLAN_STORE_TEST_BYTES and first == 404 and last == 200,
                       "--plan-store-bytes 4 MiB keeps %d bytes of 12 plans, drops the oldest" % stored)
        sock = socket.create_connection(("127.0.0.1", server.port), timeout=10)
        head = b"GET /healthz HTTP/1.1\r\nHost: x\r\n"
        fields = b"".join(b"X-Field-%07d: v\r\n" % i for i in range(1000000))
        rss_before_kb = server.rss_kb([server.process.pid])
        sent, answer, seconds = send_until_answered(sock, head, lambda: (fields[i:i + 65536] for i in
                                                                        range(0, len(fields), 65536)), len(fields))
        sock.close()
        rss_growth_mb = (server.rss_kb([server.process.pid]) - rss_before_kb) / 1024.0
        results.figure("memory.million_header_fields", {"status": status_of(answer), "bytes_sent_before_answer": sent,
                                                        "head_bytes": len(fields), "seconds": round(seconds, 3),
                                                        "server_rss_growth_mb": round(rss_growth_mb, 1)})
        # As for bodies, what was sent includes what loopback buffers took
        # in; the server's RSS shows what it read.
        results.expect(status_of(answer) == 431 and sent < LOOPBACK_BUFFERED_BYTES and rss_growth_mb < 5.0,
                       "1 M header fields (%.1f MB): 431 after %d bytes sent, server +%.1f MB" %
                       (len(fields) / 1e6, sent, rss_growth_mb))
    finally:
        server.stop()
    server = Server(arguments.server, ["--worker-memory-bytes", str(100 * 1000 * 1000)])
    try:
        status, code, _, _ = timed_post(server.port, requests.large())
        after, _, _, _ = timed_post(server.port, requests.dice())
        crashes = server.metrics().get("vsplan_worker_crashes_total", 0)
        results.figure("memory.worker_limit_100MB", {"largest_request": [status, code], "then_dice": after,
                                                     "crashes": crashes})
        results.expect(status == 507 and code == "out_of_memory" and after == 201 and crashes == 0,
                       "beyond --worker-memory-bytes: 507 out_of_memory, then the worker plans on")
    finally:
        server.stop()


def test_protocol(arguments, results, requests):
    """Item 9: pipelining, half-close, other methods, an uncertified plan's margins, echoes."""
    server = Server(arguments.server)
    try:
        sock = socket.create_connection(("127.0.0.1", server.port), timeout=10)
        sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n" * 2 +
                     b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        answer = read_answer(sock, 5.0)
        sock.close()
        pipelined = len(re.findall(rb"HTTP/1\.1 200", answer))
        results.figure("protocol.pipelined", "%d/3" % pipelined)
        results.expect(pipelined == 3, "3 pipelined requests, 3 answers")
        body = json.dumps(requests.dice()).encode()
        sock = socket.create_connection(("127.0.0.1", server.port), timeout=10)
        sock.sendall(b"POST /v1/plans HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     b"Content-Length: %d\r\n\r\n" % len(body) + body)
        sock.shutdown(socket.SHUT_WR)
        answer = read_answer(sock, 10.0)
        sock.close()
        results.figure("protocol.half_closed", answer.split(b"\r\n")[0].decode())
        results.expect(status_of(answer) == 201, "a half-closed client gets its 201")
        methods = {}
        for method, path in (("OPTIONS", "/v1/plans"), ("PROPFIND", "/healthz"), ("TRACE", "/readyz")):
            status, headers, _, _ = request(server.port, method, path)
            methods[method] = [status, headers.get("Allow")]
        results.figure("protocol.other_methods", methods)
        results.expect(all(s == 405 and allow for s, allow in methods.values()), "OPTIONS, PROPFIND, TRACE: 405 "
                       "with Allow")
        # Valid, and no path certifies: the scene is 1e-300 m across. Ipopt
        # used to meet invalid numbers there at once (solver_failed); since
        # the max-min planner starts its rounds where every atom is defined,
        # it runs into the time limit instead. Either way the service's 422
        # for an uncertified plan is the same code path, with the plan's
        # status and its margins.
        failing = requests.dice()
        failing["scale"]["distance_m"] = 1e-300
        status, _, data, _ = post(server.port, failing)
        problem = json.loads(data) if data.startswith(b"{") else {}
        results.figure("protocol.uncertified", {"status": status, "code": problem.get("code"),
                                                "has_margins": "margins" in problem})
        results.expect(status == 422 and problem.get("code") in ("solver_failed", "time_limit") and
                       problem.get("plan_status") == problem.get("code") and "margins" in problem,
                       "an uncertified plan's 422 (%s) carries its plan_status and margins" % problem.get("code"))
        echoed = requests.dice()
        echoed["planner"]["method"] = "x" * 1000000  # 1 MB, under the 1 MiB body limit
        status, _, data, _ = post(server.port, echoed)
        results.figure("protocol.megabyte_string_answer_bytes", len(data))
        results.expect(status == 400 and len(data) < 4096, "a 1 MB string is answered in %d bytes" % len(data))
    finally:
        server.stop()


# -------------------------------------------------------------------- soak

SOAK_LUA = r"""
local bodies = {}
local kinds = {}
for line in io.lines("%(bodies)s") do
  local kind, body = line:match("^(%%S+) (.*)$")
  table.insert(kinds, kind)
  table.insert(bodies, body)
end
local threads = {}
function setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end
function init(args)
  counts = {}
  next_body = id
end
function request()
  next_body = next_body %% #bodies + 1
  return wrk.format("POST", "/v1/plans", {["Content-Type"] = "application/json"}, bodies[next_body])
end
function response(status, headers, body)
  counts[status] = (counts[status] or 0) + 1
end
function done(summary, latency, requests)
  local total = {}
  for _, thread in ipairs(threads) do
    for status, count in pairs(thread:get("counts")) do
      total[status] = (total[status] or 0) + count
    end
  end
  local parts = {}
  for status, count in pairs(total) do table.insert(parts, string.format('"%%d": %%d', status, count)) end
  io.write(string.format('SOAK {"statuses": {%%s}, "requests": %%d, "errors": %%d, "timeouts": %%d, ' ..
                         '"p50_ms": %%.2f, "p99_ms": %%.2f}\n', table.concat(parts, ", "), summary.requests,
                         summary.errors.connect + summary.errors.read + summary.errors.write,
                         summary.errors.timeout, latency:percentile(50) / 1000, latency:percentile(99) / 1000))
end
"""


class ClockWatch:
    """What a thread that wakes every `period` seconds sees of the machine's clocks.

    wrk times each request with gettimeofday, the wall clock: when that clock
    steps back, every request in flight gets a negative latency, which wrk
    (unsigned) counts as a timeout; when it steps forward, or the whole machine
    (this process too) stops for a while, the requests in flight look slow
    though the server did nothing. Comparing the wall clock with the monotonic
    one tells these apart from a slow server."""

    STEP_S = 0.002  # larger than two clock reads apart, smaller than any step

    def __init__(self, period):
        self.period = period
        self.samples = []  # (monotonic, wall)

    def tick(self):
        self.samples.append((time.monotonic(), time.time()))

    def evidence(self):
        """Largest backward step of the wall clock, largest forward step, and
        the longest the watching thread overslept (seconds)."""
        back = forward = late = 0.0
        for (m0, w0), (m1, w1) in zip(self.samples, self.samples[1:]):
            step = (w1 - w0) - (m1 - m0)
            back = max(back, -step)
            forward = max(forward, step)
            late = max(late, (m1 - m0) - self.period)
        return {"wall_back_s": round(back, 4), "wall_forward_s": round(forward, 4), "overslept_s": round(late, 3)}

    def explains_timeouts(self, evidence):
        """Whether the clocks alone can have made answers of normal speed look
        like wrk timeouts: a backward step, or a forward step or a machine
        stall within a second of the timeout."""
        return (evidence["wall_back_s"] > self.STEP_S or
                max(evidence["wall_forward_s"], evidence["overslept_s"]) >= SOAK_CLIENT_TIMEOUT_S - 1.0)


def soak_bodies(requests):
    """The mix: valid plans, invalid requests, infeasible and time-limited ones."""
    dice = requests.dice()
    infeasible = requests.dice()
    infeasible["constraints"]["image_margin_px"] = 200
    rushed = requests.synth("pinhole-visibility")
    rushed.setdefault("planner", {})["time_limit_ms"] = 0.001
    unknown = requests.dice()
    unknown["camera"]["focal"] = 1
    bad_pixel = requests.dice()
    bad_pixel["correspondences"][0]["initial"] = [1e9, 0]
    compact = lambda body: json.dumps(body, separators=(",", ":"))
    return [("valid", compact(dice)), ("valid", compact(requests.synth("fisheye-rotation-obstacle"))),
            ("valid", compact(requests.synth("pinhole-visibility"))), ("infeasible", compact(infeasible)),
            ("time_limit", compact(rushed)), ("invalid", '{"camera": '), ("invalid", compact(unknown)),
            ("invalid", compact(bad_pixel))]


def test_soak(arguments, results, requests):
    """A wrk mix for arguments.soak_seconds: zero 5xx, flat RSS, consistent metrics.

    The plan store is capped at SOAK_PLAN_STORE plans so that it is full
    within the warm-up: the RSS growth after it then measures leaks, not the
    store filling to its (bounded) capacity."""
    server = Server(arguments.server, ["--plan-store-size", str(SOAK_PLAN_STORE)])
    work = tempfile.mkdtemp()
    bodies_path = os.path.join(work, "bodies.txt")
    with open(bodies_path, "w") as file:
        for kind, body in soak_bodies(requests):
            file.write("%s %s\n" % (kind, body))
    script = os.path.join(work, "soak.lua")
    with open(script, "w") as file:
        file.write(SOAK_LUA % {"bodies": bodies_path})
    samples = []
    stop = threading.Event()
    clocks = ClockWatch(period=0.5)

    def sample():
        clocks.tick()
        ticks = 0
        while not stop.wait(clocks.period):
            clocks.tick()
            ticks += 1
            if ticks % 10 == 0:
                samples.append((time.monotonic(), server.rss_kb()))

    try:
        started = time.monotonic()
        sampler = threading.Thread(target=sample, daemon=True)
        sampler.start()
        wrk = subprocess.run(["wrk", "-t2", "-c%d" % arguments.soak_connections, "-d%ds" % arguments.soak_seconds,
                              "--timeout", "%ds" % SOAK_CLIENT_TIMEOUT_S, "-s", script, "http://127.0.0.1:%d/v1/plans" % server.port],
                             capture_output=True, text=True, timeout=arguments.soak_seconds + 120)
        stop.set()
        sampler.join()
        time.sleep(0.5)  # the last answers are logged and counted
        metrics = server.metrics()
        line = next((l for l in wrk.stdout.splitlines() if l.startswith("SOAK ")), None)
        if line is None:
            results.expect(False, "wrk ran the soak (stdout %r, stderr %r)" % (wrk.stdout[-300:], wrk.stderr[-300:]))
            return
        soak = json.loads(line[5:])
        warm = [rss for at, rss in samples if at - started >= arguments.soak_warmup_seconds]
        growth = (max(warm[-3:]) - warm[0]) / warm[0] if len(warm) >= 4 else float("nan")
        served = metric_sum(metrics, "vsplan_http_requests_total", route="/v1/plans", method="POST")
        fives = sum(v for k, v in metrics.items() if k.startswith("vsplan_http_requests_total{") and
                    re.search(r'status="5\d\d"', k))
        certified = metric_sum(metrics, "vsplan_plans_total", status="certified")
        served_201 = metric_sum(metrics, "vsplan_http_requests_total", route="/v1/plans", status="201")
        wrk_5xx = sum(c for s, c in soak["statuses"].items() if s.startswith("5"))
        bucket = "vsplan_http_request_duration_seconds_bucket"
        server_slow = (metric_sum(metrics, bucket, route="/v1/plans", le="+Inf") -
                       metric_sum(metrics, bucket, route="/v1/plans", le="%g" % SOAK_CLIENT_TIMEOUT_S))
        evidence = clocks.evidence()
        results.figure("soak", {"seconds": arguments.soak_seconds, "connections": arguments.soak_connections,
                                "wrk": soak, "server_requests": served, "server_5xx": fives,
                                "server_slower_than_timeout": server_slow, "clocks": evidence,
                                "plans_certified": certified, "rss_mb_after_warmup": round(warm[0] / 1024.0, 1)
                                if warm else None, "rss_mb_end": round(warm[-1] / 1024.0, 1) if warm else None,
                                "rss_growth": round(growth, 4)})
        results.expect(wrk_5xx == 0 and fives == 0, "zero 5xx (wrk %d, server %d)" % (wrk_5xx, fives))
        results.expect(soak["errors"] == 0, "no connect, read or write errors in wrk (%d)" % soak["errors"])
        machine_stalled = evidence["overslept_s"] >= SOAK_CLIENT_TIMEOUT_S - 1.0
        results.expect(server_slow == 0 or (server_slow <= arguments.soak_connections and machine_stalled),
                       "the server answered every POST within %g s by its steady clock (%d slower; the machine "
                       "stalled %.1f s)" % (SOAK_CLIENT_TIMEOUT_S, server_slow, evidence["overslept_s"]))
        if soak["timeouts"] == 0:
            results.expect(True, "no timeouts in wrk")
        else:
            # At most one per connection: those in flight when the clock moved.
            results.expect(soak["timeouts"] <= arguments.soak_connections and clocks.explains_timeouts(evidence),
                           "wrk's %d timeouts are the wall clock's doing, at most one per connection "
                           "(clocks: %s)" % (soak["timeouts"], json.dumps(evidence)))
        results.expect(growth < SOAK_RSS_GROWTH, "RSS grew %.1f %% after warm-up (< %.0f %%)" %
                       (100 * growth, 100 * SOAK_RSS_GROWTH))
        results.expect(soak["requests"] <= served <= soak["requests"] + arguments.soak_connections,
                       "the server counted %d POSTs for wrk's %d answers (+ at most the %d in flight)" %
                       (served, soak["requests"], arguments.soak_connections))
        results.expect(certified == served_201 and soak["statuses"].get("201", 0) <= served_201,
                       "plans certified (%d) = 201s served (%d) >= 201s wrk saw (%d)" %
                       (certified, served_201, soak["statuses"].get("201", 0)))
    finally:
        stop.set()
        status, _ = server.stop()
        results.expect(status == 0, "the server exits 0 after the soak")


# -------------------------------------------------------------------- main

TESTS = {"slow_clients": test_slow_clients, "bodies": test_bodies, "cheap_requests": test_cheap_requests,
         "sigterm": test_sigterm, "finite_inputs": test_finite_inputs, "dead_workers": test_dead_workers,
         "memory": test_memory, "protocol": test_protocol, "soak": test_soak}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--server", required=True)
    parser.add_argument("--cli", required=True)
    parser.add_argument("--scenarios", required=True)
    parser.add_argument("--report-only", action="store_true")
    parser.add_argument("--figures", help="write the figures here as JSON")
    parser.add_argument("--soak-seconds", type=int, default=int(os.environ.get("VSPLAN_SOAK_SECONDS", "300")))
    parser.add_argument("--soak-warmup-seconds", type=int, default=60)
    parser.add_argument("--soak-connections", type=int, default=8)
    parser.add_argument("test", choices=sorted(TESTS))
    arguments = parser.parse_args()
    results = Results(arguments.report_only)
    try:
        TESTS[arguments.test](arguments, results, Requests(arguments.cli, arguments.scenarios))
    except Exception as error:  # a test that could not run is a failure, with its reason
        results.expect(False, "%s ran to its end (%s: %s)" % (arguments.test, type(error).__name__, error))
    if arguments.figures:
        with open(arguments.figures, "w") as file:
            json.dump(results.figures, file, indent=1, sort_keys=True)
    print("robustness %s: %d passed, %d failed" % (arguments.test, results.passed, len(results.failed)))
    return 0 if arguments.report_only or not results.failed else 1


if __name__ == "__main__":
    sys.exit(main())
