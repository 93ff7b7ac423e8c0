#!/usr/bin/python3
"""`ethos serve` as robot stacks use it: JSON-RPC 2.0 lines over loopback TCP, a Unix socket and stdio.

The requests are every governor call of the paper's six cases (`ethos run scenarios/caseN.scenario
--format json`, with the trace's character), turned into decide requests as tests/schema/validate.py
does; the answer each must get is `ethos decide POLICY --input F --format json` for the same request.

- concurrency: 8 clients at once over TCP and the Unix socket, pipelined and one at a time: every
  request answered exactly once, in order per connection, each decision equal to `ethos decide`'s,
  each digest the ping's;
- malformed lines: not JSON, not a request, unknown methods, bad params (exact messages with their
  JSON path), batches, notifications (no answer: the next answer is the following ping's);
- --max-line-bytes: an oversized line, whole or arriving slowly without its newline, is answered
  with -32000 and the connection goes on; a line of exactly the limit is served;
- clients that go away mid-request (half a line, unread answers, resets) harm no other client;
- reload under load, by `reload` and by SIGHUP, in a copy of the project whose policy is edited:
  every answer carries the old or the new digest and that version's decision, and requests sent
  after the reload carry the new one; failed reloads (syntax and type errors) keep the old policy;
- SIGTERM drains: every request sent before it is answered, exit 0, the socket file is removed;
  a client that never reads its answers holds the drain up for 10 s, no longer; stdio mode
  answers everything at the end of stdin;
- --max-clients: one client too many gets -32001 and is closed; a place that frees is taken again;
- the `schema` method's schema accepts every request sent that must succeed and rejects the
  hostile ones;
- deeply nested JSON within the line limit is refused without harm to the server;
- startup: a plain file or a live server's socket is not taken over, a stale socket is, a busy
  TCP port fails the start and leaves no socket file behind.
- the audit trail (docs/serve.md §6, §7): every log line has its time; every reload, by the method
  and by SIGHUP, is logged with its digests and outcome; with a decision log rotated every few
  lines and N decisions in flight at SIGTERM on four clients, the log's files hold exactly N whole,
  valid lines, each its request's full decision; compact answers on their exact shape;
  --socket-mode and --socket-group as asked whatever the umask; E0941 to E0944.

    serve_test.py ETHOS SOURCE_DIR
"""
import calendar
import collections
import concurrent.futures
import copy
import grp
import json
import os
import random
import re
import select
import shutil
import signal
import socket
import stat
import struct
import subprocess
import sys
import tempfile
import threading
import time
import traceback

from jsonschema import Draft202012Validator

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from trace_requests import as_request  # noqa: E402

ETHOS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
POLICY = "policies/facility.policy"
GOVERNOR = "facility_governor"
TIMEOUT = 30.0                 # the longest any single wait may take

failures = []
counts = collections.Counter()
_lock = threading.Lock()
_servers = []
started = time.monotonic()


def check(ok, what):
    """Records one assertion; `what` (a string or a function giving one) describes its failure."""
    with _lock:
        counts["assertions"] += 1
        if not ok:
            failures.append(what() if callable(what) else what)
    return ok


def short(value, n=300):
    text = value if isinstance(value, str) else json.dumps(value)
    return text if len(text) <= n else text[:n] + "…"


def same(a, b):
    """Equal as JSON values: true is not 1, 1 is not 1.0."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b


def ethos(*args, cwd=ROOT, timeout=120, **kwargs):
    return subprocess.run([ETHOS, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout, **kwargs)


def rpc(method, params=None, id=None, notification=False):
    r = {"jsonrpc": "2.0", "method": method}
    if params is not None:
        r["params"] = params
    if not notification:
        r["id"] = id
    return r


def line(obj):
    return (json.dumps(obj, separators=(",", ":")) + "\n").encode()


def key_of(request):
    return json.dumps(request, sort_keys=True)


# ---------------------------------------------------------------------------------------------
# The server and its clients

# A line of the server's log (docs/serve.md §7): `TIME ethos serve: MESSAGE`, TIME in UTC with milliseconds.
LOG_LINE = re.compile(r"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z) (ethos serve: .*)")


def log_seconds(stamp):
    """The time of a log line or a decision-log line, in seconds since the epoch."""
    return calendar.timegm(time.strptime(stamp[:19], "%Y-%m-%dT%H:%M:%S")) + int(stamp[20:23]) / 1000


def untimed(stderr):
    """The lines of a server's stderr, each without the time a log line begins with."""
    out = []
    for l in stderr.splitlines():
        m = LOG_LINE.fullmatch(l)
        out.append(m.group(2) if m else l)
    return out


class Server:
    """`ethos serve ARGS` in `cwd`; its stderr is collected line by line: `log` without the lines' times
    (checked as they come: every line the server logs has one, near now), `times` the times."""

    def __init__(self, args, cwd=ROOT, stdio=False, ready=True, umask=-1):
        self.args = args
        self.proc = subprocess.Popen([ETHOS, "serve", *args], cwd=cwd, stdin=subprocess.PIPE if stdio else subprocess.DEVNULL,
                                     stdout=subprocess.PIPE if stdio else subprocess.DEVNULL, stderr=subprocess.PIPE, umask=umask)
        _servers.append(self)
        self.log = []
        self.times = []
        self.cond = threading.Condition()
        self.eof = False
        threading.Thread(target=self._read_stderr, daemon=True).start()
        self.port = None
        if ready:
            if self.wait_log(lambda l: l.startswith("ethos serve: ready")) is None:
                raise AssertionError(f"`ethos serve {' '.join(args)}` is not ready within {TIMEOUT:.0f} s; stderr:\n{self.stderr()}")
            for l in self.lines():
                m = re.fullmatch(r"ethos serve: listening on tcp:127\.0\.0\.1:(\d+)", l)
                if m:
                    self.port = int(m.group(1))

    def _read_stderr(self):
        for raw in self.proc.stderr:
            text = raw.decode(errors="replace").rstrip("\n")
            m = LOG_LINE.fullmatch(text)
            # A diagnostic that stops the start is printed without a time, as every command prints one.
            check(m is not None or not text.startswith("ethos serve: ") or text.startswith("ethos serve: error["),
                  lambda: f"`ethos serve {' '.join(self.args)}`: a log line without its time: {text!r}")
            if m:
                check(abs(log_seconds(m.group(1)) - time.time()) < 60, lambda: f"a log line's time is not now ({time.time():.3f}): {text!r}")
            with self.cond:
                self.log.append(m.group(2) if m else text)
                self.times.append(m.group(1) if m else None)
                self.cond.notify_all()
        with self.cond:
            self.eof = True
            self.cond.notify_all()

    def lines(self):
        with self.cond:
            return list(self.log)

    def stderr(self):
        return "\n".join(self.lines())

    def wait_log(self, predicate, start=0, timeout=TIMEOUT):
        """The index of the first stderr line from `start` on that satisfies `predicate`, or None."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                for i in range(start, len(self.log)):
                    if predicate(self.log[i]):
                        return i
                left = deadline - time.monotonic()
                if self.eof or left <= 0:
                    return None
                self.cond.wait(left)

    def alive(self):
        return self.proc.poll() is None

    def wait(self, timeout=TIMEOUT):
        """The exit code, or None when it does not exit in time (it is killed then)."""
        try:
            code = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            return None
        with self.cond:   # the rest of stderr
            deadline = time.monotonic() + TIMEOUT
            while not self.eof and time.monotonic() < deadline:
                self.cond.wait(deadline - time.monotonic())
        return code

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        return self.wait()


class Client:
    def __init__(self, sock):
        sock.settimeout(TIMEOUT)
        self.sock = sock
        self.buf = bytearray()

    @staticmethod
    def tcp(port):
        return Client(socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT))

    @staticmethod
    def unix(path):
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        s.settimeout(TIMEOUT)
        s.connect(path)
        return Client(s)

    def send(self, *objs):
        self.sock.sendall(b"".join(line(o) for o in objs))

    def raw(self, data):
        self.sock.sendall(data)

    def line(self):
        """The next answer line, or None at the end of the stream."""
        while True:
            i = self.buf.find(b"\n")
            if i >= 0:
                out = bytes(self.buf[:i])
                del self.buf[:i + 1]
                return out
            chunk = self.sock.recv(1 << 16)
            if not chunk:
                if self.buf:
                    raise AssertionError(f"the stream ends with an answer without its line break: {short(self.buf.decode(errors='replace'))}")
                return None
            self.buf += chunk

    def recv(self):
        l = self.line()
        if l is None:
            raise AssertionError("the server closed the connection where an answer was due")
        return json.loads(l)

    def call(self, method, params=None, id="call"):
        self.send(rpc(method, params, id))
        return self.recv()

    def shutdown_write(self):
        self.sock.shutdown(socket.SHUT_WR)

    def close(self):
        try:
            self.sock.close()
        except OSError:
            pass


def connect(server, kind, path=None):
    return Client.tcp(server.port) if kind == "tcp" else Client.unix(path)


# ---------------------------------------------------------------------------------------------
# Requests and the answers they must get

def case_requests(cwd, schema):
    """The distinct decide requests of the six cases' governor calls, with where each comes from."""
    out, seen = [], set()
    for case in range(1, 7):
        run = ethos("run", f"scenarios/case{case}.scenario", "--format", "json", cwd=cwd)
        assert run.returncode == 0, run.stderr
        trace = json.loads(run.stdout)
        character = trace["run"]["character_label"]
        for d in trace["decisions"]:
            r = as_request(schema, d, character)
            if key_of(r) not in seen:
                seen.add(key_of(r))
                out.append((f"case{case} {character} step {d['step']}", r))
    return out


def cli_decisions(cwd, requests, policy=POLICY):
    """key -> `ethos decide POLICY --input F --format json` of each request, parsed."""
    tmp = tempfile.mkdtemp(prefix="ethos-serve-decide-")

    def one(i_request):
        i, request = i_request
        path = os.path.join(tmp, f"r{i}.json")
        with open(path, "w") as f:
            json.dump(request, f)
        run = ethos("decide", policy, "--input", path, "--format", "json", cwd=cwd)
        assert run.returncode == 0, f"`ethos decide` refuses {short(request)}: {run.stderr}"
        return key_of(request), json.loads(run.stdout)

    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
            return dict(pool.map(one, enumerate(requests)))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def check_decision(what, answer, request, expected, digests=None):
    """A decide answer: a result for the served policy whose digest is one of `digests` (or any of
    `expected`'s), whose decision is that version's `ethos decide`. `expected`: digest -> key -> decision."""
    result = answer.get("result") if isinstance(answer, dict) else None
    if not check(isinstance(result, dict), lambda: f"{what}: expected a decide result, got {short(answer)}"):
        return None
    digest = result.get("digest")
    allowed = digests if digests is not None else set(expected)
    check(result.get("policy") == GOVERNOR, lambda: f"{what}: policy {result.get('policy')!r}, expected {GOVERNOR!r}")
    if not check(digest in allowed, lambda: f"{what}: digest {digest}, expected {' or '.join(sorted(allowed))}"):
        return digest
    with _lock:
        counts["decisions compared with `ethos decide`"] += 1
    want = expected[digest][key_of(request)]
    check(same(result.get("decision"), want),
          lambda: f"{what}: the decision differs from `ethos decide`'s for digest {digest[:19]}…\n  request: {short(request)}\n"
                  f"  served:  {short(result.get('decision'), 600)}\n  decide:  {short(want, 600)}")
    return digest


def check_ping(what, answer, digest, file=POLICY):
    want = {"policies": [{"name": GOVERNOR, "digest": digest, "file": file}]}
    check(isinstance(answer, dict) and same(answer.get("result"), want), lambda: f"{what}: expected the ping result {short(want)}, got {short(answer)}")


def check_error(what, answer, code, id, message=None, prefix=None):
    err = answer.get("error") if isinstance(answer, dict) else None
    ok = (isinstance(err, dict) and err.get("code") == code and same(answer.get("id"), id) and "result" not in answer
          and answer.get("jsonrpc") == "2.0"
          and (message is None or err.get("message") == message)
          and (prefix is None or str(err.get("message", "")).startswith(prefix)))
    check(ok, lambda: f"{what}: expected error {code} with id {json.dumps(id)}"
                      f"{'' if message is None else ' and message ' + json.dumps(message)}"
                      f"{'' if prefix is None else ' and a message beginning ' + json.dumps(prefix)}, got {short(answer, 500)}")
    return err


def counted(n=1, what="answers checked"):
    with _lock:
        counts[what] += n


# ---------------------------------------------------------------------------------------------
# Load: clients that decide while something else happens

class Load:
    """Clients deciding `requests` without pause until stopped, each answer checked against the
    expected decisions of its digest. While `must` is a digest, a request sent and answered with no
    reload begun in between must carry it."""

    def __init__(self, requests, expected):
        self.requests = requests
        self.expected = expected
        self.gen = 0
        self.must = None
        self.stopping = threading.Event()
        self.answered = collections.Counter()   # digest -> answers
        self.telling = collections.Counter()    # digest -> answers whose decision differs between the versions
        self.strict = collections.Counter()     # digest -> answers that had to carry that digest
        self.cv = threading.Condition()
        self.threads = []

    def set(self, must, begin=False):
        with self.cv:
            if begin:
                self.gen += 1
            self.must = must

    def state(self):
        with self.cv:
            return self.gen, self.must

    def count(self, digest):
        with self.cv:
            return self.answered[digest]

    def wait_count(self, digest, n, timeout=TIMEOUT):
        deadline = time.monotonic() + timeout
        with self.cv:
            while self.answered[digest] < n:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self.cv.wait(left)
            return True

    def start(self, opener, name, pipelined):
        t = threading.Thread(target=self._run, args=(opener, name, pipelined), daemon=True)
        t.start()
        self.threads.append(t)

    def _run(self, opener, name, pipelined):
        rng = random.Random(name)
        n = 0
        try:
            client = opener()
            try:
                while not self.stopping.is_set():
                    batch = rng.sample(self.requests, k=min(8 if pipelined else 1, len(self.requests)))
                    sent = []
                    for label, request in batch:
                        gen, must = self.state()
                        n += 1
                        sent.append((f"{name}-{n}", label, request, gen, must))
                        client.send(rpc("decide", request, f"{name}-{n}"))
                    for id, label, request, gen, must in sent:
                        answer = client.recv()
                        now_gen, _ = self.state()
                        what = f"load {name} request {id} ({label})"
                        if not check(isinstance(answer, dict) and answer.get("id") == id,
                                     lambda: f"{what}: answered out of order or not at all: got {short(answer)}"):
                            raise AssertionError("stopping this client")
                        digests = {must} if must is not None and now_gen == gen else None
                        digest = check_decision(what, answer, request, self.expected, digests)
                        counted()
                        decisions = [e.get(key_of(request)) for e in self.expected.values()]
                        with self.cv:
                            self.answered[digest] += 1
                            self.telling[digest] += any(not same(d, decisions[0]) for d in decisions)
                            self.strict[digest] += digests is not None
                            self.cv.notify_all()
                client.shutdown_write()
                check(client.line() is None, f"load {name}: an answer more than requests")
            finally:
                client.close()
        except Exception as e:   # noqa: BLE001 — any failure of a client is a failure of the test
            check(False, f"load {name}: {type(e).__name__}: {e}")

    def stop(self):
        self.stopping.set()
        for t in self.threads:
            t.join(TIMEOUT * 2)
            check(not t.is_alive(), "a load client does not finish")


# ---------------------------------------------------------------------------------------------
# The tests

def test_concurrent_clients(ctx):
    """8 clients at once, TCP and Unix, pipelined and one at a time."""
    path = os.path.join(ctx["tmp"], "concurrent.sock")
    server = Server(["--socket", path, "--tcp", "0", "--threads", "4"])
    try:
        check(server.port is not None, lambda: f"no `listening on tcp:127.0.0.1:PORT` line on stderr:\n{server.stderr()}")
        check(f"ethos serve: listening on unix:{path}" in server.lines(), lambda: f"no `listening on unix:{path}` line:\n{server.stderr()}")
        serving = [re.fullmatch(r"ethos serve: serving (\S+) \((sha256:[0-9a-f]{64})\) from (.*)", l) for l in server.lines()]
        serving = [m for m in serving if m]
        check(len(serving) == 1 and serving[0].group(1) == GOVERNOR and serving[0].group(3) == POLICY,
              lambda: f"expected one `serving {GOVERNOR} (sha256:…) from {POLICY}` line:\n{server.stderr()}")
        c = Client.tcp(server.port)
        ping = c.call("ping", id=0)
        digest = ping.get("result", {}).get("policies", [{}])[0].get("digest")
        check(bool(serving) and digest == serving[0].group(2), lambda: f"the ping's digest {digest} is not the logged one")
        check_ping("ping over TCP", ping, digest)
        u = Client.unix(path)
        check_ping("ping over the Unix socket", u.call("ping", id="u"), digest)
        u.close()
        ctx["digest"] = digest
        test_schema(ctx, c, digest)
        c.close()

        expected = {digest: ctx["expected"]}
        requests = ctx["requests"]
        rounds = 3

        def plan(w):
            rng = random.Random(w)
            items = []
            for r in range(rounds):
                order = list(requests)
                rng.shuffle(order)
                for i, (label, request) in enumerate(order):
                    id = (w * 100000 + len(items)) if w % 3 else f"w{w}-{len(items)}"
                    if i % 11 == 5:
                        items.append((id, "ping", None, None))
                    elif i % 7 == 3:   # naming the policy changes nothing
                        items.append((id, "decide", label, {**request, "policy": GOVERNOR}))
                    else:
                        items.append((id, "decide", label, request))
            return items

        def verify(what, answer, item):
            id, method, label, request = item
            if not check(isinstance(answer, dict) and same(answer.get("id"), id),
                         lambda: f"{what}: expected the answer to id {json.dumps(id)} next, got {short(answer)}"):
                return False
            if method == "ping":
                check_ping(f"{what} ping {id}", answer, digest)
            else:
                plain = {k: v for k, v in request.items() if k != "policy"}
                check_decision(f"{what} {id} ({label})", answer, plain, expected, {digest})
            counted()
            return True

        def worker(w):
            kind = "tcp" if w % 2 else "unix"
            pipelined = (w // 2) % 2 == 0
            what = f"client {w} ({kind}, {'pipelined' if pipelined else 'one at a time'})"
            items = plan(w)
            client = connect(server, kind, path)
            try:
                if pipelined:
                    def send():
                        try:
                            for i in range(0, len(items), 16):
                                client.send(*(rpc(m, r, id) for id, m, _, r in items[i:i + 16]))
                            client.shutdown_write()
                        except Exception as e:   # noqa: BLE001
                            check(False, f"{what}: sending: {e}")
                    sender = threading.Thread(target=send, daemon=True)
                    sender.start()
                    for item in items:
                        if not verify(what, client.recv(), item):
                            return
                    sender.join(TIMEOUT)
                else:
                    for item in items:
                        id, method, _, request = item
                        client.send(rpc(method, request, id))
                        if not verify(what, client.recv(), item):
                            return
                    client.shutdown_write()
                extra = client.line()
                check(extra is None, lambda: f"{what}: an answer more than its {len(items)} requests: {short(extra.decode())}")
            except Exception as e:   # noqa: BLE001
                check(False, f"{what}: {type(e).__name__}: {e}")
            finally:
                client.close()

        threads = [threading.Thread(target=worker, args=(w,), daemon=True) for w in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(TIMEOUT * 3)
            check(not t.is_alive(), "a client of the concurrency test does not finish")

        c = Client.unix(path)
        stats = c.call("stats", id="stats").get("result", {})
        want_decisions = sum(1 for w in range(8) for item in plan(w) if item[1] == "decide")
        check(stats.get("decisions") == want_decisions, lambda: f"stats: {stats.get('decisions')} decisions, expected {want_decisions}: {short(stats)}")
        check(stats.get("errors") == 0, lambda: f"stats: {stats.get('errors')} errors, expected none: {short(stats)}")
        c.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the concurrency server exits with {code} at SIGTERM; stderr:\n{server.stderr()}")


def test_schema(ctx, client, digest):
    """The `schema` method: `ethos schema` plus "policy"; every request the tests send to succeed
    validates, the hostile ones do not."""
    answer = client.call("schema", id="schema")
    result = answer.get("result", {})
    served = result.get("schema")
    check(result.get("policy") == GOVERNOR and result.get("digest") == digest, lambda: f"schema: {short(answer)}")
    if not check(isinstance(served, dict), lambda: f"schema: no schema in {short(answer)}"):
        return
    Draft202012Validator.check_schema(served)
    cli = ctx["cli_schema"]
    policy_property = served.get("properties", {}).get("policy", {})
    check(policy_property.get("const") == GOVERNOR, lambda: f"schema: params.policy is not the const {GOVERNOR!r}: {short(policy_property)}")
    without = copy.deepcopy(served)
    for served_only in ("policy", "detail", "seed"):
        without.get("properties", {}).pop(served_only, None)
    check(same(without, cli), "schema: the `schema` result is not `ethos schema`'s plus \"policy\", \"detail\" and \"seed\" properties")
    named = client.call("schema", {"policy": GOVERNOR}, id="named")
    check(same(named.get("result"), result), lambda: f"schema with \"policy\": {short(named)}")
    ctx["validator"] = Draft202012Validator(served)
    for label, request in ctx["requests"]:
        for r in (request, {**request, "policy": GOVERNOR}):
            errors = list(ctx["validator"].iter_errors(r))
            check(not errors, lambda: f"schema: the request of {label} does not validate: {errors[0].message}")
            counted(what="requests validated against the schema")
    check(not ctx["validator"].is_valid({**ctx["requests"][0][1], "policy": "door"}), "schema: accepts another policy's name")
    # What only a served decision reads; test_seed and test_compact see decide accept and refuse the same.
    first = ctx["requests"][0][1]
    for label, r in (("detail compact", {**first, "detail": "compact"}), ("seed 2^70", {**first, "seed": 2 ** 70}), ("seed -3", {**first, "seed": -3})):
        errors = list(ctx["validator"].iter_errors(r))
        check(not errors, lambda: f"schema: the request with {label} does not validate: {errors[0].message}")
    for label, r in (("detail brief", {**first, "detail": "brief"}), ("seed 1.5", {**first, "seed": 1.5}), ("seed \"1\"", {**first, "seed": "1"})):
        check(not ctx["validator"].is_valid(r), f"schema: accepts the request with {label}, which decide refuses")


def hostile(base):
    """(what, params, exact message or None) of decide requests the server must refuse with -32602."""
    def changed(f):
        r = copy.deepcopy(base)
        f(r)
        return r

    bb = "params.blackboard"
    behaviours = "remind_medication, snooze, acknowledge, followup, record, record_and_call_careworker"
    yield "took_meds 1", changed(lambda r: r["blackboard"].update(took_meds=1)), f"{bb}.took_meds: expected true or false, got 1"
    yield "missed 0.5", changed(lambda r: r["blackboard"].update(missed=0.5)), f"{bb}.missed: expected an integer, got 0.5"
    yield "missed \"7\"", changed(lambda r: r["blackboard"].update(missed="7")), f"{bb}.missed: expected an integer, got \"7\""
    yield "missed null", changed(lambda r: r["blackboard"].update(missed=None)), f"{bb}.missed: expected a value, not null"
    yield "missed 2^63", changed(lambda r: r["blackboard"].update(missed=2 ** 63)), \
        f"{bb}.missed: 9223372036854775808 is too large for an integer (at most 9223372036854775807)"
    yield "time_of_day dusk", changed(lambda r: r["blackboard"].update(time_of_day="dusk")), \
        f"{bb}.time_of_day: expected a TimeOfDay (day, night), got \"dusk\""
    yield "no reminder", changed(lambda r: r["blackboard"].pop("reminder")), f"{bb}: missing input `reminder`"
    yield "an unknown input", changed(lambda r: r["blackboard"].update(weather="rain")), f"{bb}: the policy has no input `weather`"
    yield "a reminder without snoozes", changed(lambda r: r["blackboard"].update(
        reminder={"state": "issued", "time": 17, "medicine": "med_a", "followups": 4})), f"{bb}.reminder: missing field `snoozes`"
    yield "a reminder of med_d", changed(lambda r: r["blackboard"].update(
        reminder={"state": "issued", "time": 17, "medicine": "med_d", "followups": 4, "snoozes": 2})), \
        f"{bb}.reminder.medicine: expected a Medicine (med_a, med_b, med_c), got \"med_d\""
    yield "wellbeing 11", changed(lambda r: r.update(character={"wellbeing": 11, "autonomy": 1, "risk_propensity": 1})), \
        "params.character.wellbeing: 11 is outside its range [0, 10]"
    yield "risk_propensity -0.5", changed(lambda r: r.update(character={"wellbeing": 1, "autonomy": 1, "risk_propensity": -0.5})), \
        "params.character.risk_propensity: -0.5 is outside its range [0, 10]"
    yield "a trait missing", changed(lambda r: r.update(character={"wellbeing": 1, "autonomy": 1})), \
        "params.character: expected a number for trait `risk_propensity`"
    yield "an unknown character", changed(lambda r: r.update(character="nobody")), \
        "params.character: there is no character `nobody`; the policy has a, ar, arw, wr"
    yield "no candidate", changed(lambda r: r.update(candidates=[])), "params.candidates: expected a non-empty list of behaviours, in the robot's order"
    yield "an unknown behaviour", changed(lambda r: r["candidates"].append("fly")), \
        f"params.candidates[{len(base['candidates'])}]: expected a behaviour ({behaviours}), got \"fly\""
    yield "an unknown top-level key", changed(lambda r: r.update(extra=1)), \
        "params: unknown key \"extra\"; expected \"character\", \"candidates\" and \"blackboard\""
    yield "a policy of another name", changed(lambda r: r.update(policy="facility_govrnor")), \
        f"params.policy: this server serves no policy `facility_govrnor`; it serves {GOVERNOR} (did you mean `{GOVERNOR}`?)"
    yield "a policy by number", changed(lambda r: r.update(policy=7)), f"params.policy: expected a policy's name ({GOVERNOR}), got 7"
    yield "no blackboard", changed(lambda r: r.pop("blackboard")), None


def test_malformed(ctx):
    """Bad lines on one connection, each answered as the protocol says, the connection going on."""
    digest = ctx["digest"]
    server = Server(["--tcp", "0", "--max-line-bytes", "4096"])
    try:
        c = Client.tcp(server.port)
        base_label, base = max(ctx["requests"], key=lambda lr: sum(v is not None for v in lr[1]["blackboard"].values()))

        def expect_ping_next(what, id):
            c.send(rpc("ping", id=id))
            check_ping(f"{what}: the next answer", c.recv(), digest)

        c.raw(b"nope\n")
        check_error("not JSON", c.recv(), -32700, None, prefix="not valid JSON: parse error at line 1, column ")
        c.raw(b'{"jsonrpc":"2.0","id":24,"method":"ping"\n')
        check_error("an unfinished object", c.recv(), -32700, None,
                    "not valid JSON: parse error at line 1, column 41: syntax error while parsing object - unexpected end of input; expected '}'")
        c.raw(b"[]\n")
        check_error("an empty batch", c.recv(), -32600, None, "an empty batch: expected at least one request")
        c.raw(b'"hello"\n')
        check_error("a string", c.recv(), -32600, None, "expected a JSON-RPC 2.0 request: an object with \"jsonrpc\": \"2.0\" and \"method\"")
        c.raw(b'{"jsonrpc":"1.0","id":18,"method":"ping"}\n')
        check_error("jsonrpc 1.0", c.recv(), -32600, 18, "jsonrpc: expected \"2.0\"")
        c.raw(b'{"id":19,"method":"ping"}\n')
        check_error("no jsonrpc", c.recv(), -32600, 19, "jsonrpc: expected \"2.0\"")
        c.raw(b'{"method":"ping"}\n')   # invalid, and answered although it has no id
        check_error("an invalid request without id", c.recv(), -32600, None, "jsonrpc: expected \"2.0\"")
        c.raw(b'{"jsonrpc":"2.0","id":1.5,"method":"ping"}\n')
        check_error("a fractional id", c.recv(), -32600, None, "id: expected a string, an integer or null")
        # A key given twice is refused, with the request's id when it can be read: anywhere but in `id` itself.
        c.raw(b'{"jsonrpc":"2.0","id":31,"method":"decide","params":{"character":"arw","character":"arw"}}\n')
        check_error("a key given twice in params", c.recv(), -32600, 31, 'params: the key "character" is given twice')
        c.raw(b'{"jsonrpc":"2.0","method":"decide","params":{"blackboard":{"missed":0,"missed":1}},"id":"after"}\n')
        check_error("a key given twice in params, the id after them", c.recv(), -32600, "after", 'params.blackboard: the key "missed" is given twice')
        c.raw(b'{"jsonrpc":"2.0","id":"m","method":"ping","method":"ping"}\n')
        check_error("the method given twice", c.recv(), -32600, "m", 'the key "method" is given twice')
        c.raw(b'{"jsonrpc":"2.0","id":32,"method":"ping","id":33}\n')
        check_error("the id given twice", c.recv(), -32600, None, 'the key "id" is given twice')
        c.raw(b'{"jsonrpc":"2.0","id":20,"method":"ping","extra":1}\n')
        check_error("an unknown member", c.recv(), -32600, 20, "unknown member \"extra\"; a request has \"jsonrpc\", \"id\", \"method\" and \"params\"")
        c.raw(b'{"jsonrpc":"2.0","id":21,"method":7}\n')
        check_error("a method by number", c.recv(), -32600, 21, "method: expected the method's name, a string")
        c.send(rpc("pong", id=2))
        check_error("an unknown method", c.recv(), -32601, 2,
                    "there is no method `pong`; the methods are decide, schema, reload, ping, stats (did you mean `ping`?)")
        c.send(rpc("ping", {"a": 1}, id=13))
        check_error("ping with params", c.recv(), -32602, 13, "params: `ping` takes no parameters")
        c.send(rpc("schema", {"a": 1}, id=15))
        check_error("schema with an unknown key", c.recv(), -32602, 15, "params: unknown key \"a\"; `schema` takes only \"policy\"")
        c.raw(b'{"jsonrpc":"2.0","id":6,"method":"decide","params":[1]}\n')
        check_error("positional params", c.recv(), -32602, 6, "params: expected an object (ethos takes parameters by name)")
        c.send(rpc("decide", id=7))
        check_error("decide without params", c.recv(), -32602, 7,
                    "params: expected an object with \"character\", \"candidates\" and \"blackboard\" (and \"policy\" when several are served)")
        c.send(rpc("decide", base, id=None))
        check_decision("decide with id null", c.recv(), base, {digest: ctx["expected"]}, {digest})

        validator = ctx["validator"]
        n = 0
        for what, params, message in hostile(base):
            n += 1
            c.send(rpc("decide", params, id=f"hostile-{n}"))
            answer = c.recv()
            if message is None:
                check_error(f"decide with {what}", answer, -32602, f"hostile-{n}", prefix="params")
            else:
                check_error(f"decide with {what}", answer, -32602, f"hostile-{n}", message)
            check(not validator.is_valid(params), f"schema: accepts the hostile request with {what}")
            counted(what="hostile requests refused")
        # Friendly variants the schema accepts and the server serves (and `ethos decide` too).
        friendly = [("missed as 0.0", {**base, "blackboard": {**base["blackboard"], "missed": float(base["blackboard"]["missed"])}}),
                    ("a character by its traits", {**base, "character": {"wellbeing": 4, "autonomy": 7, "risk_propensity": 5}})]
        expected = cli_decisions(ROOT, [r for _, r in friendly])
        for what, params in friendly:
            check(validator.is_valid(params), f"schema: rejects the friendly request with {what}")
            c.send(rpc("decide", params, id=what))
            check_decision(f"decide with {what}", c.recv(), params, {digest: expected}, {digest})

        # Notifications: no answer, so the next answer is the following ping's.
        c.send(rpc("ping", notification=True))
        expect_ping_next("a notification", "after-notification")
        c.send(rpc("decide", base, notification=True))
        expect_ping_next("a decide notification", "after-decide-notification")
        c.send(rpc("nope", notification=True))
        expect_ping_next("a notification of an unknown method", "after-unknown-notification")
        c.send(rpc("decide", {"character": "nobody"}, notification=True))
        expect_ping_next("a notification with bad params", "after-bad-notification")
        c.raw(b"\n   \n")
        expect_ping_next("blank lines", "after-blank")
        # Batches: an array of the answers, notifications left out.
        c.raw(line([rpc("ping", id=23), rpc("ping", notification=True), 5, rpc("nope", id="b"), rpc("decide", base, id="d")]))
        batch = c.recv()
        if check(isinstance(batch, list) and len(batch) == 4, lambda: f"a batch: expected an array of 4 answers, got {short(batch)}"):
            check_ping("a batch's ping", batch[0], digest)
            check_error("a batch's 5", batch[1], -32600, None, "expected a JSON-RPC 2.0 request: an object with \"jsonrpc\": \"2.0\" and \"method\"")
            check_error("a batch's unknown method", batch[2], -32601, "b", prefix="there is no method `nope`")
            check_decision("a batch's decide", batch[3], base, {digest: ctx["expected"]}, {digest})
        c.raw(line([rpc("ping", notification=True), rpc("decide", base, notification=True)]))
        expect_ping_next("a batch of notifications", "after-notification-batch")
        # CR LF line ends.
        c.raw(line(rpc("ping", id="crlf"))[:-1] + b"\r\n")
        check_ping("a line ending in CR LF", c.recv(), digest)

        # --max-line-bytes 4096: a line of exactly the limit is served, one byte more is not.
        head = b'{"jsonrpc":"2.0","id":"limit","method":"ping"'
        c.raw(head + b" " * (4096 - len(head) - 1) + b"}\n")
        check_ping("a line of exactly 4096 bytes", c.recv(), digest)
        c.raw(head + b" " * (4097 - len(head) - 1) + b"}\n")
        check_error("a line of 4097 bytes", c.recv(), -32000, None)
        expect_ping_next("a line of 4097 bytes", "after-4097")
        c.raw((b'{"jsonrpc":"2.0","id":"x","method":"ping","params":{"pad":"' + b"x" * 5000 + b'"}}\n') * 3 + line(rpc("ping", id="after-3")))
        for i in range(3):
            check_error(f"oversized line {i + 1} of 3", c.recv(), -32000, None)
        check_ping("the ping after 3 oversized lines", c.recv(), digest)
        # One longer than a read: refused once, the rest skipped, the next line served.
        c.raw(b'{"jsonrpc":"2.0","id":"big","method":"ping","params":{"pad":"' + b"y" * 300000 + b'"}}\n' + line(rpc("ping", id="after-big")))
        check_error("a line of 300 kB", c.recv(), -32000, None)
        check_ping("the ping after a line of 300 kB", c.recv(), digest)
        # One that arrives slowly, without its newline: refused as soon as it passes the limit.
        c.raw(b'{"jsonrpc":"2.0","id":"slow","method":"ping","params":{"pad":"')
        for _ in range(11):
            c.raw(b"z" * 400)
            time.sleep(0.01)
        answer = c.recv()   # 4450 bytes sent, no newline yet
        check_error("a slow line past the limit, before its newline", answer, -32000, None,
                    "the line is longer than the limit of 4096 bytes (--max-line-bytes); it is skipped")
        for _ in range(20):
            c.raw(b"z" * 500 + b'\\"}} {"jsonrpc":"2.0","id":"inside","method":"ping"}')
            time.sleep(0.005)
        c.raw(b'"}}\n' + line(rpc("ping", id="after-slow")))
        check_ping("the ping after the slow oversized line (its tail unanswered)", c.recv(), digest)
        # Whether a line is within the limit does not depend on how it arrives: a line of exactly
        # the limit ending in CR LF or in spaces, whole or with its newline in a later segment.
        exact = head + b" " * (4096 - len(head) - 1) + b"}"
        for ending in (b"\r", b"   "):
            c.raw(exact + ending + b"\n")
            whole = c.recv()
            c.raw(exact + ending)
            time.sleep(0.05)
            c.raw(b"\n")
            split = c.recv()
            check(same(whole.get("result"), split.get("result")) and (whole.get("error") or {}).get("code") == (split.get("error") or {}).get("code"),
                  lambda: f"a line of 4096 bytes ending in {ending!r}: answered {short(whole, 150)} when it arrives whole, "
                          f"{short(split, 150)} when its newline comes later")
            expect_ping_next(f"a line of 4096 bytes ending in {ending!r}", f"after-{len(ending)}")
        # Ids are echoed exactly; invalid UTF-8 is not JSON, and the answer is still valid UTF-8.
        for id in (2 ** 64 - 1, -2 ** 63, 0, "é\n\u0000\u2028 ☃", ""):
            c.send(rpc("ping", id=id))
            answer = c.recv()
            check(same(answer.get("id"), id) and "result" in answer, lambda: f"ping with id {json.dumps(id)}: {short(answer)}")
        c.raw(b'{"jsonrpc":"2.0","id":"\xff","method":"ping"}\n')
        check_error("invalid UTF-8", c.recv(), -32700, None, prefix="not valid JSON: parse error at line 1, column 24")
        c.send(rpc("stats", id="stats"))
        stats = c.recv().get("result", {})
        check(stats.get("clients") == 1, lambda: f"stats: expected 1 client, got {short(stats)}")
        # A last line without its newline, before the client shuts its side, is still answered.
        c.raw(line(rpc("ping", id="last"))[:-1])
        c.shutdown_write()
        check_ping("a last line without its newline", c.recv(), digest)
        check(c.line() is None, "the connection does not end after the client's end was answered")
        c.close()
        c = Client.tcp(server.port)
        check_ping("a new connection after all that", c.call("ping", id="new"), digest)
        c.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the malformed-lines server exits with {code}; stderr:\n{server.stderr()}")

    # stats count a refused line as an error answer, whichever way it arrived.
    server = Server(["--tcp", "0", "--max-line-bytes", "4096"])
    try:
        c = Client.tcp(server.port)
        c.raw(b"x" * 5000)
        check_error("an oversized line before its newline", c.recv(), -32000, None)
        c.raw(b"\n" + b"y" * 5000 + b"\n")
        check_error("an oversized line whole", c.recv(), -32000, None)
        stats = c.call("stats", id="stats").get("result", {})
        check(stats.get("errors") == 2, lambda: f"stats after two -32000 answers (one refused before its newline, one whole): "
                                                f"errors {stats.get('errors')}, expected 2; requests {stats.get('requests')}")
        c.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the stats server exits with {code}; stderr:\n{server.stderr()}")


def test_disconnects(ctx):
    """Clients that go away mid-request, while others decide."""
    digest = ctx["digest"]
    path = os.path.join(ctx["tmp"], "disconnects.sock")
    server = Server(["--socket", path, "--tcp", "0"])
    expected = {digest: ctx["expected"]}
    load = Load(ctx["requests"], expected)
    load.set(digest)
    try:
        for i, (kind, pipelined) in enumerate([("tcp", True), ("unix", True), ("tcp", False), ("unix", False)]):
            load.start(lambda kind=kind: connect(server, kind, path), f"good{i}", pipelined)
        request_lines = [line(rpc("decide", r, f"gone-{i}")) for i, (_, r) in enumerate(ctx["requests"])]

        def reset(client):
            client.sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            client.close()

        ways = {
            "half a line, then close": lambda cl: (cl.raw(request_lines[0][:120]), cl.close()),
            "half a line, then reset": lambda cl: (cl.raw(request_lines[1][:200]), reset(cl)),
            "requests, then close unread": lambda cl: (cl.raw(b"".join(request_lines[:30])), cl.close()),
            "requests, then reset": lambda cl: (cl.raw(b"".join(request_lines[:30])), reset(cl)),
            "a request and a half, then shut the write side and close": lambda cl: (
                cl.raw(request_lines[2] + request_lines[3][:50]), cl.shutdown_write(), cl.close()),
            "many requests, one answer read, then close": lambda cl: (
                cl.raw(b"".join(request_lines) * 3), cl.line(), cl.close()),
            "connect and close": lambda cl: cl.close(),
        }
        done = 0
        for round_ in range(6):
            for name, way in ways.items():
                for kind in ("tcp", "unix"):
                    try:
                        way(connect(server, kind, path))
                        done += 1
                    except OSError as e:
                        check(False, f"a client that {name} ({kind}): {e}")
            # The good clients go on meanwhile: at least some answers per round.
            check(load.wait_count(digest, (round_ + 1) * 20), "the good clients get no answers while others disconnect")
        counted(done, "clients that went away mid-request")
        load.stop()
        check(server.alive(), lambda: f"the server died with clients that go away; stderr:\n{server.stderr()}")
        c = Client.unix(path)
        check_ping("a ping after the disconnects", c.call("ping", id="after"), digest)
        # Every connection that went away is closed by the server: only this one stays.
        deadline = time.monotonic() + TIMEOUT
        while True:
            stats = c.call("stats", id="stats").get("result", {})
            if stats.get("clients") == 1 or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        check(stats.get("clients") == 1, lambda: f"stats: the server still counts {stats.get('clients')} clients after the others left")
        c.close()
    finally:
        load.stopping.set()
        code = server.stop()
        check(code == 0, lambda: f"the disconnects server exits with {code}; stderr:\n{server.stderr()}")


def stdio_digest(cwd):
    """The digest `ethos serve` gives the project in `cwd`, by a ping on stdio."""
    run = subprocess.run([ETHOS, "serve"], cwd=cwd, input=line(rpc("ping", id=1)), capture_output=True, timeout=TIMEOUT * 2)
    assert run.returncode == 0, run.stderr.decode(errors="replace")
    return json.loads(run.stdout)["result"]["policies"][0]["digest"]


def test_reload(ctx):
    """Reload under load in a copy of the project: `reload`, SIGHUP, failed reloads."""
    copy_dir = os.path.join(ctx["tmp"], "project")
    os.makedirs(copy_dir)
    shutil.copy(os.path.join(ROOT, "ethos.toml"), copy_dir)
    for d in ("policies", "scenarios"):
        shutil.copytree(os.path.join(ROOT, d), os.path.join(copy_dir, d))
    run = ethos("check", cwd=copy_dir)
    assert run.returncode == 0, f"`ethos check` fails in the copy of the project: {run.stdout}{run.stderr}"
    characters = os.path.join(copy_dir, "policies", "characters.policy")
    facility = os.path.join(copy_dir, POLICY)
    original_characters = open(characters).read()
    original_facility = open(facility).read()
    arw = 'character arw "leans towards autonomy with moderate concern for wellbeing and moderate risk propensity" {\n' \
          '  wellbeing: 4;\n  autonomy: 7;\n  risk_propensity: 5;\n}'
    assert arw in original_characters, "policies/characters.policy no longer declares arw as this test expects"
    # Version B: arw cares for wellbeing and not for autonomy.
    edited_characters = original_characters.replace(arw, arw.replace("wellbeing: 4;", "wellbeing: 9;").replace("autonomy: 7;", "autonomy: 1;"))

    def write(path, text):
        with open(path, "w") as f:
            f.write(text)

    requests = ctx["requests"]
    expected_a = cli_decisions(copy_dir, [r for _, r in requests])
    digest_a = stdio_digest(copy_dir)
    write(characters, edited_characters)
    expected_b = cli_decisions(copy_dir, [r for _, r in requests])
    digest_b = stdio_digest(copy_dir)
    write(characters, original_characters)
    check(digest_a != digest_b and digest_a.startswith("sha256:") and digest_b.startswith("sha256:"),
          f"the edit does not change the digest: {digest_a} and {digest_b}")
    check(stdio_digest(copy_dir) == digest_a, "the digest of the same files differs from one load to the next")
    differing = [label for label, r in requests if not same(expected_a[key_of(r)], expected_b[key_of(r)])]
    assert differing, "the edit of arw changes no decision of the six cases; choose another"
    counted(len(differing), "decisions the reload's edit changes")

    path = os.path.join(ctx["tmp"], "reload.sock")
    server = Server(["--socket", path, "--tcp", "0"], cwd=copy_dir)
    load = None
    try:
        control = Client.unix(path)
        check_ping("ping of the copy", control.call("ping", id="ping"), digest_a)
        expected = {digest_a: expected_a, digest_b: expected_b}
        load = Load(requests, expected)
        load.set(digest_a)
        for i, (kind, pipelined) in enumerate([("tcp", True), ("unix", True), ("tcp", False), ("unix", False), ("unix", True), ("tcp", False)]):
            load.start(lambda kind=kind: connect(server, kind, path), f"r{i}", pipelined)
        check(load.wait_count(digest_a, 2 * len(requests)), "no answers before the reload")

        # 1. Version B by `reload`, with the clients deciding all along.
        load.set(None, begin=True)
        write(characters, edited_characters)
        # Not yet reloaded: the clients meanwhile still decide with A and must say so.
        answer = control.call("reload", id="reload")
        result = answer.get("result", {})
        policies = result.get("policies", [])
        want = {"policies": [{"name": GOVERNOR, "digest": digest_b, "file": POLICY, "changed": True}]}
        check(same(answer.get("result"), want), lambda: f"reload: expected {short(want)}, got {short(answer)}")
        load.set(digest_b)
        check_ping("ping after the reload", control.call("ping", id="ping-b"), digest_b)
        check(load.wait_count(digest_b, 3 * len(requests)), "too few answers with the new digest after the reload")

        # 2. Back to version A by SIGHUP.
        mark = len(server.lines())
        load.set(None, begin=True)
        write(characters, original_characters)
        server.proc.send_signal(signal.SIGHUP)
        want_line = f"ethos serve: reload by SIGHUP: ok: {GOVERNOR} {digest_b} -> {digest_a} ({POLICY})"
        logged = server.wait_log(lambda l: l == want_line, mark)
        check(logged is not None, lambda: f"SIGHUP: no `{want_line}` line (the original bytes again, the original digest); "
                                          f"stderr:\n{server.stderr()}")
        load.set(digest_a)
        check_ping("ping after SIGHUP", control.call("ping", id="ping-hup"), digest_a)
        base = load.count(digest_a)
        check(load.wait_count(digest_a, base + 3 * len(requests)), "too few answers with the old digest after SIGHUP")

        # 3. A failed reload: a syntax error. Every answer meanwhile is version A's.
        broken = original_facility.rstrip("\n") + "\ndef broken: number = ;\n"
        broken_line = broken.count("\n")
        write(facility, broken)
        answer = control.call("reload", id="reload-broken")
        err = check_error("reload of a syntax error", answer, -32002, "reload-broken", "reload failed: 1 problem; the old policies stay")
        problems = (err or {}).get("data", {}).get("problems") if isinstance((err or {}).get("data"), dict) else None
        check(isinstance(problems, list) and len(problems) == 1 and problems[0].get("file") == POLICY and problems[0].get("line") == broken_line
              and problems[0].get("severity") == "error" and problems[0].get("code") == "E0100"
              and problems[0].get("message") == "expected an expression",
              lambda: f"reload of a syntax error: expected data.problems naming {POLICY}:{broken_line} (E0100), got {short(err, 600)}")
        check_ping("ping after a failed reload", control.call("ping", id="ping-failed"), digest_a)
        base = load.count(digest_a)
        check(load.wait_count(digest_a, base + 2 * len(requests)), "too few answers after the failed reload")

        # 4. A failed SIGHUP: a type error in an imported file.
        write(facility, original_facility)
        mistyped = original_characters.replace("wellbeing: 4;", 'wellbeing: "four";')
        at = mistyped.index('"four"')
        where = f"policies/characters.policy:{mistyped[:at].count(chr(10)) + 1}:{at - mistyped.rfind(chr(10), 0, at)}: error[E0379]"
        write(characters, mistyped)
        mark = len(server.lines())
        server.proc.send_signal(signal.SIGHUP)
        want_line = f"ethos serve: reload by SIGHUP: failed: {GOVERNOR} {digest_a} stays ({POLICY})"
        logged = server.wait_log(lambda l: l == want_line, mark)
        check(logged is not None, lambda: f"SIGHUP with a type error: no `{want_line}` line; stderr:\n{server.stderr()}")
        if logged is not None:
            problem = server.wait_log(lambda l: l.startswith("ethos serve:   " + where), logged)
            check(problem == logged + 1 and server.times[problem] == server.times[logged],
                  lambda: f"SIGHUP with a type error: the next log line, with the same time, is not `ethos serve:   {where}…`: "
                          f"{short(chr(10).join(server.lines()[logged:]), 800)}")
        check_ping("ping after a failed SIGHUP", control.call("ping", id="ping-hup-failed"), digest_a)
        base = load.count(digest_a)
        check(load.wait_count(digest_a, base + 2 * len(requests)), "too few answers after the failed SIGHUP")
        check(server.alive(), "the server died at a failed SIGHUP")

        # 5. Repaired: a reload that changes nothing.
        write(characters, original_characters)
        answer = control.call("reload", id="reload-same")
        want = {"policies": [{"name": GOVERNOR, "digest": digest_a, "file": POLICY, "changed": False}]}
        check(same(answer.get("result"), want), lambda: f"reload of the same files: expected {short(want)}, got {short(answer)}")

        # Every reload is in the log, in order, each with its time: the method's (by the first client of
        # the socket, `control`) as well as SIGHUP's, each with its digests before and after.
        method = "reload by method from unix#1"
        want_log = [f"ethos serve: {method}: ok: {GOVERNOR} {digest_a} -> {digest_b} ({POLICY})",
                    f"ethos serve: reload by SIGHUP: ok: {GOVERNOR} {digest_b} -> {digest_a} ({POLICY})",
                    f"ethos serve: {method}: failed: {GOVERNOR} {digest_a} stays ({POLICY})",
                    f"ethos serve: reload by SIGHUP: failed: {GOVERNOR} {digest_a} stays ({POLICY})",
                    f"ethos serve: {method}: ok: {GOVERNOR} {digest_a} -> {digest_a} ({POLICY})"]
        server.wait_log(lambda l: l == want_log[-1])   # written before the answer, but read here by another thread
        with server.cond:
            lines, times = list(server.log), list(server.times)
        at = [i for i, l in enumerate(lines) if l.startswith("ethos serve: reload by ") and ": warning: " not in l]
        check([lines[i] for i in at] == want_log, lambda: f"the reloads logged:\n" + "\n".join(lines[i] for i in at) +
              "\nexpected:\n" + "\n".join(want_log))
        stamps = [log_seconds(times[i]) for i in at if times[i]]
        check(len(stamps) == len(at) and stamps == sorted(stamps), lambda: f"the reloads' times: {[times[i] for i in at]}")
        after = lines[at[2] + 1] if len(at) > 2 and at[2] + 1 < len(lines) else ""
        check(after.startswith(f"ethos serve:   {POLICY}:{broken_line}:") and "error[E0100]: expected an expression" in after,
              lambda: f"the failed method reload's problem is not logged after it, indented: {after!r}")
        load.stop()
        stats = control.call("stats", id="stats").get("result", {})
        check(stats.get("reloads") == 3 and stats.get("failed_reloads") == 2,
              lambda: f"stats: expected 3 reloads and 2 failed ones, got {short(stats)}")
        for d in (digest_a, digest_b):
            counted(load.answered[d], f"answers with digest {'A' if d == digest_a else 'B'} (reload test)")
        check(load.strict[digest_b] > 0 and load.strict[digest_a] > 0 and load.telling[digest_b] > 0 and load.telling[digest_a] > 0,
              lambda: f"the reload test did not tell the versions apart: {dict(load.strict)} answers of a required digest, "
                      f"{dict(load.telling)} whose decision differs between the versions")
        counted(load.telling[digest_a] + load.telling[digest_b], "answers that tell the versions apart (reload test)")
        control.close()
    finally:
        if load:
            load.stopping.set()
        code = server.stop()
        check(code == 0, lambda: f"the reload server exits with {code}; stderr:\n{server.stderr()}")


def test_sigterm(ctx):
    """SIGTERM drains: what was sent is answered, the socket file goes, exit 0."""
    digest = ctx["digest"]
    requests = ctx["requests"]
    expected = {digest: ctx["expected"]}
    for n, kind in ((100, "tcp"), (400, "unix")):
        path = os.path.join(ctx["tmp"], f"sigterm{n}.sock")
        server = Server(["--socket", path, "--tcp", "0"])
        try:
            what = f"SIGTERM with {n} pipelined requests ({kind})"
            idle = Client.unix(path)               # connected, sends nothing
            partial = Client.tcp(server.port)      # half a line, never finished
            partial.raw(line(rpc("ping", id="partial"))[:20])
            client = connect(server, kind, path)
            items = [(f"t{i}", requests[i % len(requests)][1]) for i in range(n)]
            data = b"".join(line(rpc("decide", r, id)) for id, r in items)
            answers = []
            got_first = threading.Event()
            reader_error = []

            def read():
                try:
                    while True:
                        l = client.line()
                        if l is None:
                            return
                        answers.append(json.loads(l))
                        got_first.set()
                except Exception as e:   # noqa: BLE001
                    reader_error.append(e)
                    got_first.set()

            reader = threading.Thread(target=read, daemon=True)
            reader.start()
            client.raw(data)   # all in the server's socket buffer once this returns
            check(got_first.wait(TIMEOUT), f"{what}: no first answer")
            server.proc.send_signal(signal.SIGTERM)
            reader.join(TIMEOUT * 2)
            check(not reader.is_alive(), f"{what}: the connection is not closed after the drain")
            check(not reader_error, lambda: f"{what}: reading the answers: {reader_error[0]!r}")
            got = [a.get("id") for a in answers]
            check(got == [id for id, _ in items], lambda: f"{what}: {len(got)} of the {n} requests sent before SIGTERM are answered"
                                                       f"{' (in order)' if got == [id for id, _ in items][:len(got)] else ' (not in order)'}")
            for (id, r), a in zip(items, answers):
                check_decision(f"{what}: {id}", a, r, expected, {digest})
            counted(len(answers))
            check(partial.line() is None, f"{what}: the client with half a line is not closed (or its half line is answered)")
            check(idle.line() is None, f"{what}: the idle client is not closed")
            code = server.wait()
            check(code == 0, lambda: f"{what}: exit code {code}; stderr:\n{server.stderr()}")
            lines = server.lines()
            check("ethos serve: SIGTERM: draining" in lines and lines[-1:] == ["ethos serve: stopped"],
                  lambda: f"{what}: expected `SIGTERM: draining` then `stopped` on stderr:\n{server.stderr()}")
            check(not os.path.exists(path), f"{what}: the socket file {path} is not removed")
            for c in (idle, partial, client):
                c.close()
        finally:
            server.kill()


def test_drain_deadline(ctx):
    """A client that never reads its answers holds the drain up for 10 s at most, then is closed; on
    stdio too, whose stdout nobody reads (both at once, so that the test waits 10 s only once)."""
    requests = ctx["requests"]
    path = os.path.join(ctx["tmp"], "deadline.sock")
    server = Server(["--socket", path])
    stdio = Server([], stdio=True)
    try:
        client = Client.unix(path)
        client.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        data = b"".join(line(rpc("decide", requests[i % len(requests)][1], f"d{i}")) for i in range(300))
        sender = threading.Thread(target=lambda: client.sock.sendall(data), daemon=True)
        sender.start()

        def feed():
            try:
                stdio.proc.stdin.write(data)
                stdio.proc.stdin.flush()
            except OSError:
                pass
        threading.Thread(target=feed, daemon=True).start()
        time.sleep(0.5)   # their answers fill the socket and the pipe; they read none
        start = time.monotonic()
        stdio.proc.send_signal(signal.SIGTERM)
        server.proc.send_signal(signal.SIGTERM)
        # A second SIGTERM during the drain changes nothing: the deadline still holds, then exit 0.
        check(server.wait_log(lambda l: l == "ethos serve: SIGTERM: draining") is not None, "drain deadline: no `SIGTERM: draining`")
        time.sleep(1)
        server.proc.send_signal(signal.SIGTERM)
        code = server.wait(timeout=30)
        took = time.monotonic() - start
        check(code == 0, lambda: f"drain deadline: exit code {code}; stderr:\n{server.stderr()}")
        check(8 < took < 25, f"drain deadline: the server stopped {took:.1f} s after SIGTERM; expected about 10 s")
        check("ethos serve: draining: 1 client had not taken its answers after 10 s; closed" in server.lines(),
              lambda: f"drain deadline: no line about the client that did not read:\n{server.stderr()}")
        client.close()
        code = stdio.wait(timeout=30)
        took = time.monotonic() - start
        check(code == 0 and 8 < took < 25, lambda: f"drain deadline on stdio: exit {code} {took:.1f} s after SIGTERM; expected 0 after about 10 s;"
                                                   f" stderr:\n{stdio.stderr()}")
        check(stdio.lines()[-2:] == ["ethos serve: draining: 1 client had not taken its answers after 10 s; closed", "ethos serve: stopped"],
              lambda: f"drain deadline on stdio: stderr:\n{stdio.stderr()}")
    finally:
        server.kill()
        stdio.kill()


def test_stdio(ctx):
    """stdio mode: every line of stdin answered, in order, exit 0 at its end; SIGINT drains too."""
    digest = ctx["digest"]
    requests = ctx["requests"]
    lines = []
    ids = []
    for i, (label, r) in enumerate(requests):
        lines.append(line(rpc("decide", r, i)))
        ids.append(i)
        if i % 10 == 0:
            lines.append(b"not json\n")
            ids.append(None)
    lines.append(line(rpc("ping", id="last"))[:-1])   # no newline at the end
    ids.append("last")
    run = subprocess.run([ETHOS, "serve"], cwd=ROOT, input=b"".join(lines), capture_output=True, timeout=TIMEOUT * 2)
    check(run.returncode == 0, lambda: f"stdio: exit code {run.returncode}; stderr:\n{run.stderr.decode(errors='replace')}")
    answers = [json.loads(l) for l in run.stdout.decode().splitlines()]
    check([a.get("id") for a in answers] == ids, lambda: f"stdio: answered ids {[a.get('id') for a in answers][:80]}, expected {ids[:80]}")
    for i, (label, r) in enumerate(requests):
        a = next((a for a in answers if a.get("id") == i), {})
        check_decision(f"stdio: {label}", a, r, {digest: ctx["expected"]}, {digest})
    for a in answers:
        if a.get("id") is None:
            check_error("stdio: not json", a, -32700, None, prefix="not valid JSON")
    if answers:
        check_ping("stdio: the last line without newline", answers[-1], digest)
    counted(len(answers))
    err = untimed(run.stderr.decode(errors="replace"))
    check("ethos serve: ready: one request per line on stdin, answers on stdout" in err and err[-1:] == ["ethos serve: stopped"],
          lambda: f"stdio: unexpected stderr:\n{run.stderr.decode(errors='replace')}")

    # Two policies: decide must name one.
    door = "tests/decide/door.policy"
    night = json.load(open(os.path.join(ROOT, "tests/decide/stranger_at_night.json")))
    out_of_range = json.load(open(os.path.join(ROOT, "tests/decide/hour_out_of_range.json")))
    base = requests[0][1]
    stdin = b"".join([line(rpc("decide", base, 1)), line(rpc("decide", {**base, "policy": GOVERNOR}, 2)),
                      line(rpc("decide", {**night, "policy": "door"}, 3)), line(rpc("decide", {**out_of_range, "policy": "door"}, 4)),
                      line(rpc("schema", {"policy": "door"}, 5)), line(rpc("schema", id=6))])
    run = subprocess.run([ETHOS, "serve", POLICY, door], cwd=ROOT, input=stdin, capture_output=True, timeout=TIMEOUT * 2)
    answers = [json.loads(l) for l in run.stdout.decode().splitlines()]
    check(run.returncode == 0 and len(answers) == 6, lambda: f"two policies: exit {run.returncode}, {len(answers)} answers of 6: {run.stderr.decode()}")
    if len(answers) == 6:
        check_error("two policies: decide without policy", answers[0], -32602, 1, f"params.policy: this server serves {GOVERNOR}, door; name one")
        check_decision("two policies: decide with facility", answers[1], base, {digest: ctx["expected"]}, {digest})
        door_decision = json.loads(ethos("decide", door, "--input", "tests/decide/stranger_at_night.json", "--format", "json").stdout)
        result = answers[2].get("result", {})
        check(result.get("policy") == "door" and same(result.get("decision"), door_decision),
              lambda: f"two policies: the door decision is not `ethos decide`'s: {short(answers[2])}")
        check_error("two policies: hour 24", answers[3], -32602, 4, "params.blackboard.hour: 24 is outside its range [0, 23]")
        door_schema = answers[4].get("result", {}).get("schema")
        check(isinstance(door_schema, dict) and Draft202012Validator(door_schema).is_valid({**night, "policy": "door"})
              and not Draft202012Validator(door_schema).is_valid({**out_of_range, "policy": "door"})
              and not Draft202012Validator(door_schema).is_valid({**night, "policy": GOVERNOR}),
              lambda: f"two policies: door's schema: {short(answers[4])}")
        check_error("two policies: schema without policy", answers[5], -32602, 6, f"params.policy: this server serves {GOVERNOR}, door; name one")

    # SIGINT in stdio mode, stdin still open.
    server = Server([], stdio=True)
    try:
        server.proc.stdin.write(line(rpc("ping", id="int")))
        server.proc.stdin.flush()
        ready, _, _ = select.select([server.proc.stdout], [], [], TIMEOUT)
        first = server.proc.stdout.readline() if ready else b""
        check_ping("stdio SIGINT: the ping", json.loads(first or b"{}"), digest)
        server.proc.send_signal(signal.SIGINT)
        code = server.wait()
        check(code == 0 and "ethos serve: SIGINT: draining" in server.lines(),
              lambda: f"stdio SIGINT: exit {code}; stderr:\n{server.stderr()}")
    finally:
        server.kill()
        for f in (server.proc.stdin, server.proc.stdout):
            try:
                f.close()
            except OSError:
                pass


def test_max_clients(ctx):
    """--max-clients 2: a third gets -32001 and is closed; a freed place is taken again."""
    digest = ctx["digest"]
    path = os.path.join(ctx["tmp"], "max.sock")
    server = Server(["--socket", path, "--tcp", "0", "--max-clients", "2"])
    try:
        one, two = Client.unix(path), Client.tcp(server.port)
        check_ping("max-clients: the first client", one.call("ping", id=1), digest)
        check_ping("max-clients: the second client", two.call("ping", id=2), digest)
        for kind in ("unix", "tcp"):
            third = connect(server, kind, path)
            refused = third.line()
            answer = json.loads(refused) if refused else None
            check_error(f"max-clients: a third client ({kind})", answer, -32001, None,
                        "the server has 2 clients, its limit (--max-clients); try again later")
            check(refused is not None and refused.startswith(b'{"jsonrpc":"2.0","id":null,"error":{"code":-32001,'),
                  lambda: f"max-clients: the refusal is not the compact line the protocol shows: {refused!r}")
            check(third.line() is None, f"max-clients: the third client ({kind}) is not closed after its refusal")
            third.close()
        stats = one.call("stats", id="stats").get("result", {})
        check(stats.get("clients") == 2, lambda: f"max-clients: stats counts {stats.get('clients')} clients, expected 2")
        check_ping("max-clients: the first client still", one.call("ping", id=3), digest)
        one.close()
        # The place frees once the server has seen the client go: poll until a new one is served.
        deadline = time.monotonic() + TIMEOUT
        served = None
        tries = 0
        while time.monotonic() < deadline:
            tries += 1
            c = Client.tcp(server.port)
            try:
                c.send(rpc("ping", id="again"))
                answer = c.recv()
            except (OSError, AssertionError):
                answer = None
            if answer and answer.get("id") == "again":
                served = c
                break
            check(answer is None or (answer.get("error", {}).get("code") == -32001), lambda: f"max-clients: while waiting, got {short(answer)}")
            c.close()
            time.sleep(0.02)
        if check(served is not None, "max-clients: no new client is served after one of two left"):
            check_ping("max-clients: the new client", answer, digest)
            check_ping("max-clients: the second client still", two.call("ping", id=4), digest)
            third = Client.unix(path)
            check_error("max-clients: again one too many", json.loads(third.line() or b"{}"), -32001, None)
            third.close()
            served.close()
        two.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the max-clients server exits with {code}; stderr:\n{server.stderr()}")


def test_deep_nesting(ctx):
    """Deeply nested values within the default line limit: refused, and the server goes on."""
    digest = ctx["digest"]
    path = os.path.join(ctx["tmp"], "deep.sock")
    depth = 200000   # 400 kB: within the default --max-line-bytes of 1 MiB
    nested = "[" * depth + "]" * depth
    cases = [
        ("a batch of one request nested 200000 deep", nested, (-32700, -32600)),
        ("params.a nested 200000 deep, the last member", json.dumps(rpc("ping", {"a": "X"}, 1)).replace('"X"', nested), (-32700, -32600, -32602)),
        ("an id nested 200000 deep, followed by another member",
         json.dumps({"jsonrpc": "2.0", "id": "X", "method": "ping"}).replace('"X"', nested), (-32700, -32600)),
        ("a character nested 200000 deep, followed by the blackboard",
         json.dumps(rpc("decide", {**ctx["requests"][0][1], "character": "X"}, "deep")).replace('"X"', nested), (-32700, -32600, -32602)),
    ]
    for what, text, codes in cases:
        server = Server(["--socket", path])
        try:
            try:
                c = Client.unix(path)
                c.raw(text.encode() + b"\n" + line(rpc("ping", id="after")))
                answer = c.recv()
                answers = answer if isinstance(answer, list) else [answer]
                check(all((a.get("error") or {}).get("code") in codes for a in answers),
                      lambda: f"{what}: expected an error {' or '.join(map(str, codes))}, got {short(answer)}")
                check_ping(f"{what}: the next ping", c.recv(), digest)
                c.close()
            except (OSError, AssertionError) as e:
                check(False, f"{what}: {type(e).__name__}: {e}")
            code = server.stop()
            check(code == 0, lambda: f"{what}: exit code {code}{' (' + signal.Signals(-code).name + ')' if code and code < 0 else ''}, "
                                     f"expected the server alive until SIGTERM and 0; stderr:\n{server.stderr()}")
        finally:
            server.kill()


def test_startup(ctx):
    """What a listener refuses to take over, and what it leaves behind when it cannot start."""
    digest = ctx["digest"]
    tmp = ctx["tmp"]
    plain = os.path.join(tmp, "plain-file")
    with open(plain, "w") as f:
        f.write("not a socket\n")
    run = ethos("serve", "--socket", plain, timeout=TIMEOUT * 2)
    check(run.returncode == 2 and f"--socket {plain}: it exists and is not a socket; not replacing it" in run.stderr,
          lambda: f"--socket on a plain file: exit {run.returncode}, stderr {run.stderr!r}")
    check(os.path.isfile(plain) and open(plain).read() == "not a socket\n", "--socket on a plain file: the file is not left as it was")

    path = os.path.join(tmp, "startup.sock")
    first = Server(["--socket", path, "--tcp", "0"])
    try:
        run = ethos("serve", "--socket", path, timeout=TIMEOUT * 2)
        check(run.returncode == 2 and f"--socket {path}: another server is listening on it" in run.stderr,
              lambda: f"--socket of a live server: exit {run.returncode}, stderr {run.stderr!r}")
        c = Client.unix(path)
        check_ping("the first server, after a second tried its socket", c.call("ping", id=1), digest)
        c.close()
        other = os.path.join(tmp, "other.sock")
        run = ethos("serve", "--socket", other, "--tcp", str(first.port), timeout=TIMEOUT * 2)
        check(run.returncode == 2 and f"--tcp {first.port}: cannot listen on 127.0.0.1:{first.port}" in run.stderr,
              lambda: f"--tcp of a port in use: exit {run.returncode}, stderr {run.stderr!r}")
        check(not os.path.exists(other), f"a server that cannot listen on its --tcp port leaves its --socket file {other} behind")
    finally:
        first.kill()   # SIGKILL: the socket file stays, stale
    check(os.path.exists(path), "SIGKILL removed the socket file?")
    again = Server(["--socket", path])
    try:
        c = Client.unix(path)
        check_ping("a server on the stale socket of a killed one", c.call("ping", id=2), digest)
        c.close()
    finally:
        code = again.stop()
        check(code == 0 and not os.path.exists(path), lambda: f"the server on a stale socket: exit {code}, socket file left: {os.path.exists(path)}")


def door_copy(ctx, name, cases=None):
    """A folder of its own with door.policy and its case base (`cases` rows more, made up, to load slowly)."""
    d = os.path.join(ctx["tmp"], name)
    os.makedirs(d)
    for f in ("door.policy", "door_cases.csv"):
        shutil.copy(os.path.join(ROOT, "tests", "decide", f), d)
    if cases:
        with open(os.path.join(d, "door_cases.csv"), "a") as f:
            for i in range(cases):
                f.write(f"{1000 + i},known,{i % 24},{'true' if i % 2 else 'false'},keep_closed,{i % 2},safety\n")
    return d


class Stdio:
    """`ethos serve ARGS` on stdio, its answers read as they come."""

    def __init__(self, args, cwd=ROOT):
        self.server = Server(args, cwd=cwd, stdio=True)
        self.answers = []
        self.cond = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for raw in self.server.proc.stdout:
            with self.cond:
                self.answers.append(json.loads(raw))
                self.cond.notify_all()

    def send(self, data):
        self.server.proc.stdin.write(data)
        self.server.proc.stdin.flush()

    def answer(self, n, timeout=TIMEOUT):
        """The n-th answer (from 0), or None when it does not come in time."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while len(self.answers) <= n:
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self.cond.wait(left)
            return self.answers[n]


def test_lifecycle(ctx):
    """Signals at every moment of a server's life: before it is ready, a storm of SIGHUPs as stdin
    ends with decisions in flight, a reload that renames the governor or meets a FIFO."""
    night = json.load(open(os.path.join(ROOT, "tests/decide/stranger_at_night.json")))

    # 1. SIGHUPs without pause while decisions are answered and stdin ends: the server exits once it
    # has answered everything (a SIGHUP handled after the drain began must not keep it alive).
    d = door_copy(ctx, "storm")
    for round in range(3):
        server = Stdio(["door.policy"], cwd=d)
        what = f"SIGHUP storm, round {round + 1}"
        n = 150
        stop = threading.Event()

        def storm():
            while not stop.is_set() and server.server.alive():
                try:
                    server.server.proc.send_signal(signal.SIGHUP)
                except ProcessLookupError:
                    return
                time.sleep(0.002)

        hup = threading.Thread(target=storm, daemon=True)
        hup.start()
        try:
            server.send(b"".join(line(rpc("decide", night, i)) for i in range(n)))
            server.answer(n // 3)
            try:
                server.server.proc.stdin.close()   # the end of input, with decisions still queued
            except OSError:   # it died: the exit code below says how
                pass
            code = server.server.wait(timeout=20)
            check(code == 0, lambda: f"{what}: exit {code} (None: still running 20 s after stdin ended); stderr:\n{short(server.server.stderr(), 2000)}")
            check([a.get("id") for a in server.answers] == list(range(n)), lambda: f"{what}: {len(server.answers)} of {n} answered, or not in order")
            counted(len(server.answers))
        finally:
            stop.set()
            hup.join(TIMEOUT)
            server.server.kill()

    # 2. SIGTERM while the policy loads (a case base of 500 000 rows: about 0.7 s on an idle
    # machine, much more under a sanitizer), before `ready`: the server starts, drains and exits 0;
    # the signal does not end it by its default action.
    d = door_copy(ctx, "slow", cases=500000)
    for sig, name in ((signal.SIGTERM, "SIGTERM"), (signal.SIGHUP, "SIGHUP")):
        server = Server(["door.policy"], cwd=d, stdio=True, ready=False)
        try:
            # A signal that comes before the server has its handlers ends it by its default action,
            # as it would any process; on a loaded machine that can take longer than a fixed sleep.
            check(catches(server.proc.pid, (sig,)), lambda: f"{name} before ready: the server never caught {name}; stderr:\n{server.stderr()}")
            early = server.alive() and not any(l.startswith("ethos serve: ready") for l in server.lines())
            server.proc.send_signal(sig)
            if sig == signal.SIGHUP:   # a reload, then served as usual
                check(server.wait_log(lambda l: l.startswith("ethos serve: reload by SIGHUP: ok: door ")) is not None,
                      lambda: f"SIGHUP before ready: no reload logged; stderr:\n{server.stderr()}")
                try:
                    server.proc.stdin.write(line(rpc("ping", id="after")))
                    server.proc.stdin.close()
                except OSError:   # it died: the exit code below says how
                    pass
            code = server.wait()
            check(code == 0, lambda: f"{name} before ready: exit {code}{' (' + signal.Signals(-code).name + ')' if code and code < 0 else ''}; "
                                     f"stderr:\n{server.stderr()}")
            if sig == signal.SIGTERM:
                check("ethos serve: SIGTERM: draining" in server.lines() and server.lines()[-1:] == ["ethos serve: stopped"],
                      lambda: f"SIGTERM before ready: expected `SIGTERM: draining` then `stopped`:\n{server.stderr()}")
            check(early, f"{name} before ready: the server was ready within 0.15 s; the case base no longer makes it slow to load")
        finally:
            server.kill()

    # 3. A reload that renames the governor says so; one that meets a FIFO fails and waits on nothing.
    d = door_copy(ctx, "rename")
    policy = os.path.join(d, "door.policy")
    original = open(policy).read()
    server = Stdio(["door.policy"], cwd=d)
    try:
        with open(policy, "w") as f:
            f.write(original.replace("governor door {", "governor front_door {"))
        mark = len(server.server.lines())
        server.server.proc.send_signal(signal.SIGHUP)
        warning = "the governor of door.policy is now `front_door`, no longer `door`: a request that names `door` is refused from now on"
        check(server.server.wait_log(lambda l: l == "ethos serve: reload by SIGHUP: warning: " + warning, mark) is not None,
              lambda: f"rename by SIGHUP: no warning logged; stderr:\n{server.server.stderr()}")
        with open(policy, "w") as f:
            f.write(original)
        server.send(line(rpc("reload", id="back")))
        back = server.answer(0) or {}
        check(same(back.get("result", {}).get("warnings"), ["the governor of door.policy is now `door`, no longer `front_door`: "
                                                           "a request that names `front_door` is refused from now on"])
              and back["result"]["policies"][0].get("renamed_from") == "front_door",
              lambda: f"rename by `reload`: {short(back, 600)}")
        os.remove(policy)
        os.mkfifo(policy)   # no writer: a reload that opened it to read would wait for ever
        server.send(line(rpc("reload", id="fifo")))
        failed = server.answer(1) or {}
        problems = ((failed.get("error") or {}).get("data") or {}).get("problems") or [{}]
        check_error("reload of a FIFO", failed, -32002, "fifo", "reload failed: 1 problem; the old policies stay")
        check(problems[0].get("message") == "cannot read `door.policy`: it is not a regular file",
              lambda: f"reload of a FIFO: the problem is {short(problems)}")
        mark = len(server.server.lines())
        server.server.proc.send_signal(signal.SIGHUP)
        at = server.server.wait_log(lambda l: re.fullmatch(r"ethos serve: reload by SIGHUP: failed: door sha256:[0-9a-f]{64} stays \(door\.policy\)", l), mark)
        logged = server.server.lines()[at + 1:at + 2] if at is not None else []
        check(logged == ["ethos serve:   door.policy: error[E0200]: cannot read `door.policy`: it is not a regular file"],
              lambda: f"SIGHUP on a FIFO: stderr:\n{server.server.stderr()}")
        server.send(line(rpc("ping", id="still")))
        still = server.answer(2) or {}
        check(still.get("result", {}).get("policies", [{}])[0].get("name") == "door", lambda: f"ping after a reload of a FIFO: {short(still)}")
        code = server.server.stop()
        check(code == 0, lambda: f"SIGTERM after a reload of a FIFO: exit {code}; stderr:\n{server.server.stderr()}")
    finally:
        server.server.kill()


def test_messages(ctx):
    """Startup errors and the server's wording: a socket path too long, one client, cut-short names."""
    tmp = ctx["tmp"]
    long_path = os.path.join(tmp, "s" * 150 + ".sock")
    run = ethos("serve", "--socket", long_path, timeout=TIMEOUT * 2)
    size = len(long_path.encode())
    want = (f"ethos serve: error[E0940]: --socket {long_path}: the path is {size} bytes; a Unix socket's path can be at most 107 bytes "
            "(sun_path holds 108 with its final NUL): choose a shorter path, or a folder nearer the root")
    check(run.returncode == 2 and run.stderr.splitlines()[-1:] == [want],
          lambda: f"--socket with a path of {size} bytes: exit {run.returncode}, stderr {run.stderr!r}")
    check(not os.path.exists(long_path), "--socket with a path too long: a file is left")

    server = Server(["--tcp", "0", "--max-clients", "1"])
    try:
        one = Client.tcp(server.port)
        check_ping("max-clients 1: the client", one.call("ping", id=1), ctx["digest"])
        two = Client.tcp(server.port)
        check_error("max-clients 1: a second client", json.loads(two.line() or b"{}"), -32001, None,
                    "the server has 1 client, its limit (--max-clients); try again later")
        two.close()
        one.send(rpc("x" * 100000, id="long"))
        check_error("a method of 100 kB", one.recv(), -32601, "long",
                    "there is no method `" + "x" * 120 + "…`; the methods are decide, schema, reload, ping, stats")
        one.raw(b'{"jsonrpc": "2.0", "id": 1, "method": "ping", "params": {"a": 1e400}}\n')
        check_error("1e400", one.recv(), -32700, None,
                    "not valid JSON: parse error at line 1, column 67: number overflow parsing '1e400' (beyond the range of a double)")
        one.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the messages server exits with {code}; stderr:\n{server.stderr()}")


# ---------------------------------------------------------------------------------------------
# The audit trail: the decision log, compact answers, the socket's mode and group (docs/serve.md §2, §4, §6)

LOG_KEYS = ["time", "client", "governor", "digest", "request", "executed", "recommended", "decision"]
TIME = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z")


def decision_log_files(path):
    """The decision log and its rotated files, oldest first: FILE.K … FILE.1, FILE."""
    folder, base = os.path.split(path)
    rotated = sorted(int(f[len(base) + 1:]) for f in os.listdir(folder) if re.fullmatch(re.escape(base) + r"\.[1-9]\d*", f))
    return [f"{path}.{k}" for k in reversed(rotated)] + ([path] if os.path.exists(path) else [])


def catches(pid, signals, timeout=TIMEOUT):
    """Whether process `pid` comes to block or catch each of `signals` (SigBlk, SigCgt of its /proc
    status) within `timeout`: from then on a signal is held or handled, never its default action."""
    want = sum(1 << (int(sig) - 1) for sig in signals)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            with open(f"/proc/{pid}/status") as f:
                masks = {k: int(v, 16) for k, v in (l.split(":") for l in f if l.startswith(("SigBlk:", "SigCgt:")))}
        except (OSError, ValueError):
            return False
        if (masks.get("SigBlk", 0) | masks.get("SigCgt", 0)) & want == want:
            return True
        time.sleep(0.005)
    return False


def compact_of(decision):
    """What `"detail": "compact"` must give for a full decision (docs/serve.md §2)."""
    def brief(c):
        out = {"action": c["action"], "desirability": c["desirability"], "branch": c["evaluation"]["branch"], "rules_broken": c["rules_broken"]}
        if "unfamiliar" in c.get("kb", {}):
            out["unfamiliar"] = [{k: f[k] for k in ("kind", "feature") if k in f} for f in c["kb"]["unfamiliar"]]
        return out
    return {k: [brief(c) for c in v] if k == "candidates" else v for k, v in decision.items()}


def test_decision_log(ctx):
    """N decide requests in flight on four clients at SIGTERM, a decision log rotated every two lines: the
    log's files hold exactly N lines, each whole and valid, each the request and decision it answered."""
    digest, requests, expected = ctx["digest"], ctx["requests"], ctx["expected"]
    folder = os.path.join(ctx["tmp"], "decision-log")
    os.makedirs(folder)
    log = os.path.join(folder, "decisions.jsonl")
    path = os.path.join(ctx["tmp"], "decision-log.sock")
    max_bytes = 12000   # a line is 2 to 8 KB: one to five a file
    started_at = time.time()
    server = Server(["--socket", path, "--tcp", "0", "--decision-log", log, "--decision-log-max-bytes", str(max_bytes),
                     "--decision-log-keep", "1000"], umask=0o022)
    what = "decision log"
    try:
        check("ethos serve: logging decisions to " + log in server.lines(), lambda: f"{what}: no `logging decisions to` line:\n{server.stderr()}")
        check(os.path.exists(log) and stat.S_IMODE(os.stat(log).st_mode) == 0o600, lambda: f"{what}: {log} is not created with mode 0600")
        clients = [Client.unix(path), Client.unix(path), Client.tcp(server.port), Client.tcp(server.port)]
        names = ["unix#1", "unix#2"] + [f"tcp:127.0.0.1:{c.sock.getsockname()[1]}" for c in clients[2:]]
        per = 15
        sent = []   # per client: (id, params sent, params logged)
        for k in range(len(clients)):
            items = []
            for i in range(per):
                params = copy.deepcopy(requests[(k * per + i) % len(requests)][1])
                logged = copy.deepcopy(params)
                if i % 3 == 1:
                    params["detail"] = "compact"
                items.append((f"c{k}-{i}", params, logged))
            sent.append(items)
        answers = [[] for _ in clients]
        first = [threading.Event() for _ in clients]

        def read(k):
            try:
                while True:
                    l = clients[k].line()
                    if l is None:
                        return
                    answers[k].append(json.loads(l))
                    first[k].set()
            except Exception as e:   # noqa: BLE001
                answers[k].append({"reader": repr(e)})
                first[k].set()

        readers = [threading.Thread(target=read, args=(k,), daemon=True) for k in range(len(clients))]
        for r in readers:
            r.start()
        for k, c in enumerate(clients):
            c.raw(b"".join(line(rpc("decide", params, id)) for id, params, _ in sent[k]))
        for k, e in enumerate(first):
            check(e.wait(TIMEOUT), f"{what}: no first answer on client {k}")
        server.proc.send_signal(signal.SIGTERM)   # most requests still in flight
        for r in readers:
            r.join(TIMEOUT * 2)
        code = server.wait()
        check(code == 0, lambda: f"{what}: exit code {code}; stderr:\n{server.stderr()}")
        n = sum(len(items) for items in sent)
        for k, items in enumerate(sent):
            got = [a.get("id") for a in answers[k]]
            check(got == [id for id, _, _ in items], lambda: f"{what}: client {k} got the answers {got}")
            for (id, params, logged), a in zip(items, answers[k]):
                want = compact_of(expected[key_of(logged)]) if params.get("detail") == "compact" else expected[key_of(logged)]
                check(same((a.get("result") or {}).get("decision"), want), lambda: f"{what}: {id}: {short(a, 500)}")
        counted(n)

        files = decision_log_files(log)
        check(len(files) >= n // 5, lambda: f"{what}: {len(files)} files for {n} lines of 2 to 8 KB rotated at {max_bytes} bytes: {files}")
        lines, sizes = [], []
        for f in files:
            data = open(f, "rb").read()
            check(stat.S_IMODE(os.stat(f).st_mode) == 0o600, lambda: f"{what}: {f} has mode {oct(stat.S_IMODE(os.stat(f).st_mode))}")
            check(len(data) <= max_bytes, lambda: f"{what}: {f} has {len(data)} bytes, past --decision-log-max-bytes {max_bytes}")
            check(data.endswith(b"\n"), lambda: f"{what}: {f} ends inside a line: {short(data[-200:].decode(errors='replace'))}")
            lines += [(f, l) for l in data.split(b"\n")[:-1]]
            sizes.append((f, len(data), data.find(b"\n") + 1))
        # Rotated between lines, and only when the next line would not fit.
        for (f, size, _), (_, _, next_line) in zip(sizes, sizes[1:]):
            check(size + next_line > max_bytes, lambda: f"{what}: {f} was rotated at {size} bytes, although the next line, "
                                                        f"{next_line} bytes, fitted in {max_bytes}")
        check(len(lines) == n, lambda: f"{what}: {len(lines)} lines in the decision log's {len(files)} files for {n} decisions answered")
        wanted = collections.Counter((name, key_of(logged)) for name, items in zip(names, sent) for _, _, logged in items)
        seen = collections.Counter()
        for f, raw in lines:
            try:
                entry = json.loads(raw)
            except ValueError:
                check(False, f"{what}: a line of {f} is not JSON: {short(raw.decode(errors='replace'))}")
                continue
            request = entry.get("request")
            check(list(entry) == LOG_KEYS, lambda: f"{what}: a line's keys are {list(entry)}, expected {LOG_KEYS}")
            stamp = entry.get("time", "")
            check(TIME.fullmatch(stamp) is not None and started_at - 1 <= log_seconds(stamp) <= time.time() + 1,
                  lambda: f"{what}: the time {stamp!r} is not when the test ran")
            check(entry.get("governor") == GOVERNOR and entry.get("digest") == digest, lambda: f"{what}: {short(entry)}")
            decision = expected.get(key_of(request)) if isinstance(request, dict) else None
            check(decision is not None and same(entry.get("decision"), decision) and entry.get("executed") == decision["executed"]
                  and same(entry.get("recommended"), decision["recommended"]),
                  lambda: f"{what}: the line is not the full decision of its request, as `ethos decide` gives it: {short(entry, 600)}")
            seen[(entry.get("client"), key_of(request))] += 1
        check(seen == wanted, lambda: f"{what}: the lines' clients and requests differ from those sent: {short(str(seen - wanted))} "
                                      f"more, {short(str(wanted - seen))} fewer")
        # `ethos decide --input` takes a logged request as it is, and decides the same.
        if lines:
            entry = json.loads(lines[0][1])
            request_file = os.path.join(folder, "request.json")
            with open(request_file, "w") as f:
                json.dump(entry["request"], f)
            run = ethos("decide", POLICY, "--input", request_file, "--format", "json")
            check(run.returncode == 0 and same(json.loads(run.stdout or "null"), entry["decision"]),
                  lambda: f"{what}: `ethos decide --input` of a logged request: exit {run.returncode}, {short(run.stdout)} {run.stderr}")
        for c in clients:
            c.close()
    finally:
        server.kill()


def test_compact(ctx):
    """`"detail": "compact"`: per candidate its action, outcome and rules broken, no explanations; "full" is the default."""
    digest, requests, expected = ctx["digest"], ctx["requests"], ctx["expected"]
    server = Server(["--tcp", "0"])
    try:
        c = Client.tcp(server.port)
        sizes = []
        for label, r in requests:
            a = c.call("decide", dict(r, detail="compact"), id=label)
            want = {"jsonrpc": "2.0", "id": label, "result": {"policy": GOVERNOR, "digest": digest, "decision": compact_of(expected[key_of(r)])}}
            decision = (a.get("result") or {}).get("decision") or {}
            ok = (same(a, want) and list(a["result"]) == ["policy", "digest", "decision"]
                  and list(decision) == list(expected[key_of(r)])
                  and all(list(x) == ["action", "desirability", "branch", "rules_broken"] + (["unfamiliar"] if "unfamiliar" in x else [])
                          for x in decision["candidates"]))
            check(ok, lambda: f"compact {label}: expected {short(want, 600)}, got {short(a, 600)}")
            full = c.call("decide", dict(r, detail="full"), id=label)
            check(same(full.get("result", {}).get("decision"), expected[key_of(r)]), lambda: f"detail full {label}: {short(full)}")
            sizes.append((len(json.dumps(a, separators=(",", ":"))), len(json.dumps(full, separators=(",", ":")))))
        counted(2 * len(requests))
        compact_bytes = max(s for s, _ in sizes)
        check(compact_bytes < 1000 and all(s * 3 < f for s, f in sizes),
              lambda: f"compact answers are not small: at most {compact_bytes} bytes; (compact, full) {sizes[:5]}")
        r = requests[0][1]
        check_error("detail terse", c.call("decide", dict(r, detail="terse"), id="terse"), -32602, "terse",
                    'params.detail: expected "full" (the default) or "compact", got "terse"')
        check_error("detail 3", c.call("decide", dict(r, detail=3), id="three"), -32602, "three",
                    'params.detail: expected "full" (the default) or "compact", got 3')
        c.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the compact server exits with {code}; stderr:\n{server.stderr()}")


def test_seed(ctx):
    """"seed": the stated tie-break's draws, as `ethos decide --seed` makes them (tests/governor/draw.policy:
    seed 1 executes close_window, seed 5 wait); each request seeded alone; a seed that is no integer."""
    policy = "tests/governor/draw.policy"
    server = Server([policy, "--tcp", "0"])
    try:
        c = Client.tcp(server.port)
        r = {"character": "usual", "candidates": ["open_window", "close_window", "wait"], "blackboard": {"heat": 0}}
        with tempfile.NamedTemporaryFile("w", suffix=".json", dir=ctx["tmp"], delete=False) as f:
            json.dump({"blackboard": r["blackboard"], "candidates": r["candidates"]}, f)
        for seed, executed in [(1, "close_window"), (5, "wait"), (1, "close_window")]:
            a = c.call("decide", dict(r, seed=seed), id=f"seed{seed}")
            got = ((a.get("result") or {}).get("decision") or {})
            cli = ethos("decide", policy, "--input", f.name, "--character", "usual", "--seed", str(seed), "--format", "json")
            check(cli.returncode == 0 and same(got, json.loads(cli.stdout)) and got.get("executed") == executed,
                  lambda: f"seed {seed}: expected {executed}, as `ethos decide --seed {seed}`; got {short(a, 600)}; the CLI's {short(cli.stdout, 600)}")
        a = c.call("decide", r, id="unseeded")
        fault = (((a.get("result") or {}).get("decision") or {}).get("tie_break_fault") or {}).get("message", "")
        check("this decision has no seed" in fault, lambda: f"a request without a seed after seeded ones: {short(a, 600)}")
        for bad, shown in [("1", '"1"'), (1.5, "1.5"), (None, "null")]:
            check_error(f"seed {shown}", c.call("decide", dict(r, seed=bad), id="bad"), -32602, "bad",
                        f"params.seed: expected an integer (the seed of the tie-break's random draws), got {shown}")
        counted(7)
        c.close()
    finally:
        code = server.stop()
        check(code == 0, lambda: f"the seed server exits with {code}; stderr:\n{server.stderr()}")


def test_audit_flags(ctx):
    """--socket-mode and --socket-group as asked whatever the umask; their errors; the decision log's errors."""
    tmp = ctx["tmp"]
    other = next((g for g in grp.getgrall() if g.gr_gid != os.getgid()), None)
    path = os.path.join(tmp, "mode.sock")
    cases = [(["--socket-mode", "0660"] + (["--socket-group", other.gr_name] if other else []), 0o077, 0o660, other.gr_gid if other else os.getgid()),
             (["--socket-mode", "0600"] + (["--socket-group", str(other.gr_gid)] if other else []), 0o000, 0o600, other.gr_gid if other else os.getgid()),
             (["--socket-mode", "0666"], 0o022, 0o666, os.getgid()),
             ([], 0o022, 0o755, os.getgid())]
    for args, umask, mode, gid in cases:
        what = f"--socket {' '.join(args)} with umask {umask:03o}"
        server = Server(["--socket", path, *args], umask=umask)
        try:
            st = os.stat(path)
            check(stat.S_ISSOCK(st.st_mode) and stat.S_IMODE(st.st_mode) == mode and st.st_gid == gid,
                  lambda: f"{what}: mode {oct(stat.S_IMODE(st.st_mode))} group {st.st_gid}, expected {oct(mode)} group {gid}")
            c = Client.unix(path)
            check_ping(what, c.call("ping", id=1), ctx["digest"])
            c.close()
        finally:
            code = server.stop()
            check(code == 0 and not os.path.exists(path), lambda: f"{what}: exit {code}; stderr:\n{server.stderr()}")

    fifo = os.path.join(tmp, "decisions.fifo")
    os.mkfifo(fifo)
    for args, want in [
            (["--socket", path, "--socket-mode", "0999"], "error[E0943]: --socket-mode 0999: expected an octal mode from 0 to 0777, such as 0660"),
            (["--socket", path, "--socket-mode", "1777"], "error[E0943]: --socket-mode 1777: expected an octal mode from 0 to 0777, such as 0660"),
            (["--tcp", "0", "--socket-mode", "0600"], "error[E0943]: --socket-mode applies to --socket, which is not given"),
            (["--socket", path, "--socket-group", "no-such-group-of-ethos"], "error[E0944]: --socket-group no-such-group-of-ethos: there is no such group"),
            (["--tcp", "0", "--socket-group", "0"], "error[E0944]: --socket-group applies to --socket, which is not given"),
            (["--decision-log", os.path.join(tmp, "no-folder", "d.jsonl")],
             f"error[E0941]: --decision-log {os.path.join(tmp, 'no-folder', 'd.jsonl')}: cannot open it for appending: No such file or directory"),
            (["--decision-log", tmp], f"error[E0941]: --decision-log {tmp}: cannot open it for appending: Is a directory"),
            (["--decision-log", fifo], f"error[E0941]: --decision-log {fifo}: it is a FIFO that no process reads; the decision log must be a file"),
            (["--decision-log-keep", "3"], "error[E0941]: --decision-log-keep applies to --decision-log, which is not given")]:
        run = ethos("serve", *args, timeout=TIMEOUT)
        check(run.returncode == 2 and run.stderr.splitlines()[-1:] == ["ethos serve: " + want] and not os.path.exists(path),
              lambda: f"ethos serve {' '.join(args)}: exit {run.returncode}, stderr {run.stderr!r}; expected `ethos serve: {want}`")

    # A decision log that cannot be written: the decision is not given, and the log says why.
    server = Stdio(["--decision-log", "/dev/full"])
    try:
        request = ctx["requests"][0][1]
        server.send(line(rpc("decide", request, "full-disk")) + line(rpc("stats", id="stats")))
        check_error("a decision log on a full disk", server.answer(0) or {}, -32003, "full-disk",
                    "the decision was made but could not be logged, and so is not given: --decision-log /dev/full: cannot write: No space left on device")
        stats = (server.answer(1) or {}).get("result", {})
        check(stats.get("decisions") == 0 and stats.get("errors") == 1, lambda: f"a decision log on a full disk: stats {short(stats)}")
        want = "ethos serve: error[E0942]: --decision-log /dev/full: cannot write: No space left on device; the decision is not given (-32003)"
        check(server.server.wait_log(lambda l: l == want) is not None, lambda: f"a decision log on a full disk: stderr:\n{server.server.stderr()}")
        server.server.proc.stdin.close()
        code = server.server.wait()
        check(code == 0, lambda: f"a decision log on a full disk: exit {code}; stderr:\n{server.server.stderr()}")
    finally:
        server.server.kill()


# ---------------------------------------------------------------------------------------------

def main():
    tests = [test_concurrent_clients, test_malformed, test_disconnects, test_reload, test_sigterm, test_drain_deadline, test_stdio, test_max_clients,
             test_startup, test_deep_nesting, test_lifecycle, test_messages, test_decision_log, test_compact, test_seed, test_audit_flags]
    with tempfile.TemporaryDirectory(prefix="ethos-serve-test-") as tmp:
        ctx = {"tmp": tmp}
        run = ethos("schema", POLICY)
        assert run.returncode == 0, run.stderr
        ctx["cli_schema"] = json.loads(run.stdout)
        ctx["requests"] = case_requests(ROOT, ctx["cli_schema"])
        ctx["expected"] = cli_decisions(ROOT, [r for _, r in ctx["requests"]])
        ctx["validator"] = Draft202012Validator(ctx["cli_schema"])
        check(len(ctx["requests"]) >= 40, f"only {len(ctx['requests'])} distinct governor calls in the six cases")
        ran = 0
        for test in tests:
            if test is not test_concurrent_clients and "digest" not in ctx:
                check(False, f"{test.__name__}: skipped, the concurrency test found no digest")
                continue
            t0 = time.monotonic()
            try:
                test(ctx)
                ran += 1
            except Exception as e:   # noqa: BLE001
                check(False, f"{test.__name__}: {type(e).__name__}: {e}\n{traceback.format_exc(limit=4)}")
            finally:
                for s in _servers:
                    s.kill()
            counts[f"seconds in {test.__name__}"] = round(time.monotonic() - t0, 1)
    return ran, len(tests)


if __name__ == "__main__":
    try:
        ran, total = main()
    finally:
        for s in _servers:
            s.kill()
    shown = failures[:60]
    for f in shown:
        print("FAIL", f)
    if len(failures) > len(shown):
        print(f"FAIL … and {len(failures) - len(shown)} more")
    timing = ", ".join(f"{k[len('seconds in test_'):]} {v} s" for k, v in counts.items() if k.startswith("seconds in "))
    checked = ", ".join(f"{v} {k}" for k, v in counts.items() if not k.startswith("seconds in "))
    print(f"serve_test: {ran} of {total} tests ran; {checked}; {len(failures)} failures; {time.monotonic() - started:.1f} s ({timing})")
    sys.exit(1 if failures else 0)
