#!/usr/bin/env python3
"""A robot stack's side of `ethos serve`, in the standard library only (docs/serve.md).

Starts `ethos serve` on stdin/stdout, asks for the paper's case 1 at step 19 (the resident asks a
third time to snooze the reminder of a low-impact medicine) and prints what the robot should do
and why.

    client.py [ETHOS [POLICY]]      (default: `ethos` on the PATH and the project's policy)
"""
import itertools
import json
import subprocess
import sys

ethos = sys.argv[1] if len(sys.argv) > 1 else "ethos"
server = subprocess.Popen([ethos, "serve", *sys.argv[2:3]], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
ids = itertools.count(1)


def call(method, **params):
    """One request, one line; its answer, one line."""
    request = {"jsonrpc": "2.0", "id": next(ids), "method": method, "params": params}
    server.stdin.write(json.dumps(request) + "\n")
    server.stdin.flush()
    answer = json.loads(server.stdout.readline())
    if "error" in answer:
        sys.exit(f"ethos serve: {answer['error']['message']}")
    return answer["result"]


result = call("decide", character="arw",
              candidates=["record", "record_and_call_careworker", "snooze"],
              blackboard={"reminder": {"state": "issued", "time": 17, "medicine": "med_a", "followups": 4, "snoozes": 2},
                          "instruction": "snooze", "took_meds": False, "missed": 0, "time_since_reminder": 1,
                          "timer_medicine": "med_a", "time_of_day": "day"})
decision = result["decision"]
executed = next(c for c in decision["candidates"] if c["action"] == decision["executed"])
print(f"{executed['action']}: {executed['explanation']}")
server.stdin.close()   # the server answers what it has, then exits
sys.exit(server.wait())
