#!/usr/bin/python3
"""`ethos schema` says exactly what `ethos decide` accepts.

For two policies (the shipped facility policy and tests/decide/door.policy), every request
below is validated against the policy's schema with Debian's python3-jsonschema (Draft 2020-12)
and given to `ethos decide`; the two must agree on every one:

- every governor call of the paper's 24 runs (the six cases with the four characters of Table 1,
  run with the facility policy and its own case base), as requests;
- the requests of tests/decide that are written for door.policy;
- hostile variants of a base request: wrong types, values out of their declared range, unknown
  and missing keys, unknown members and behaviours, null where no value is optional; and
  friendly ones that both must accept (a label for a member, 5.0 for an integer, none where
  the input is optional).

    validate.py ETHOS SOURCE_DIR
"""
import copy
import glob
import json
import os
import subprocess
import sys
import tempfile

from jsonschema import Draft202012Validator

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from trace_requests import as_request  # noqa: E402

ETHOS, ROOT = sys.argv[1], sys.argv[2]
failures = []
checked = 0


def ethos(*args, **kwargs):
    return subprocess.run([ETHOS, *args], cwd=ROOT, capture_output=True, text=True, **kwargs)


def schema_of(policy):
    run = ethos("schema", policy)
    assert run.returncode == 0, run.stderr
    schema = json.loads(run.stdout)
    Draft202012Validator.check_schema(schema)
    return schema


def agree(policy, validator, request, what, expect=None):
    """The schema and `ethos decide` agree on `request` (and on `expect`, when given)."""
    global checked
    checked += 1
    valid = validator.is_valid(request)
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(request, f)
    try:
        run = ethos("decide", policy, "--input", f.name, "--format", "json")
    finally:
        os.unlink(f.name)
    accepted = run.returncode == 0
    if valid != accepted or (expect is not None and valid != expect):
        failures.append(f"{what}: the schema {'accepts' if valid else 'rejects'} it, `ethos decide` "
                        f"{'accepts' if accepted else 'rejects'} it{'' if expect is None else ', expected ' + ('accept' if expect else 'reject')}"
                        f"\n  request: {json.dumps(request)[:300]}\n  decide: {run.stderr.strip()[:300]}")


def variants(schema, base):
    """(what, request, expected) for hostile and friendly changes of `base`."""
    defs = schema.get("$defs", {})
    inputs = schema["properties"]["blackboard"]["properties"]

    def changed(f):
        r = copy.deepcopy(base)
        f(r)
        return r

    yield "an unknown top-level key", changed(lambda r: r.update(extra=1)), False
    yield "no candidates key", changed(lambda r: r.pop("candidates")), False
    yield "no candidate", changed(lambda r: r.update(candidates=[])), False
    yield "an unknown behaviour", changed(lambda r: r["candidates"].append("dance")), False
    yield "an unknown character", changed(lambda r: r.update(character="nobody")), False
    yield "a character of no trait", changed(lambda r: r.update(character={})), False
    traits = schema["properties"]["character"]
    by_traits = next(o for o in traits.get("anyOf", [traits]) if o.get("type") == "object")
    middle = {t: (s["minimum"] + s["maximum"]) / 2 for t, s in by_traits["properties"].items()}
    yield "a character by its traits", changed(lambda r: r.update(character=dict(middle))), True
    first = next(iter(middle))
    yield "a trait above its range", changed(lambda r: r.update(character={**middle, first: by_traits["properties"][first]["maximum"] + 1})), False
    yield "an unknown trait", changed(lambda r: r.update(character={**middle, "zeal": 1})), False
    yield "no blackboard", changed(lambda r: r.pop("blackboard")), False
    yield "an unknown input", changed(lambda r: r["blackboard"].update(weather="rain")), False
    for name, s in inputs.items():
        options = s.get("anyOf", [s])
        optional = any(o.get("type") == "null" for o in options)
        plain = next(o for o in options if o.get("type") != "null")
        if "$ref" in plain:
            plain = defs[plain["$ref"].split("/")[-1]]
        yield f"no input {name}", changed(lambda r: r["blackboard"].pop(name)), False
        yield f"{name} null", changed(lambda r: r["blackboard"].update({name: None})), optional
        kind = plain.get("type")
        if kind in ("number", "integer"):
            yield f"{name} as a string", changed(lambda r: r["blackboard"].update({name: "7"})), False
            if "maximum" in plain and plain["maximum"] < 2 ** 53:
                yield f"{name} above its range", changed(lambda r: r["blackboard"].update({name: plain["maximum"] + 1})), False
                yield f"{name} at its maximum", changed(lambda r: r["blackboard"].update({name: plain["maximum"]})), True
            if "minimum" in plain and plain["minimum"] > -(2 ** 53):
                yield f"{name} below its range", changed(lambda r: r["blackboard"].update({name: plain["minimum"] - 1})), False
        if kind == "integer":
            lo = plain["minimum"] if abs(plain["minimum"]) < 2 ** 52 else 0   # where x + 0.5 is exact
            yield f"{name} as {float(lo)}", changed(lambda r: r["blackboard"].update({name: float(lo)})), True
            yield f"{name} as {lo + 0.5}", changed(lambda r: r["blackboard"].update({name: lo + 0.5})), False
        if kind == "boolean":
            yield f"{name} as 1", changed(lambda r: r["blackboard"].update({name: 1})), False
        if "enum" in plain:
            yield f"{name} an unknown member", changed(lambda r: r["blackboard"].update({name: "nothing_like_it"})), False
            for member in plain["enum"]:
                yield f"{name} = {member}", changed(lambda r: r["blackboard"].update({name: member})), True
        if kind == "object" and isinstance(base["blackboard"].get(name), dict):
            field = next(iter(plain["properties"]))
            yield f"{name} without {field}", changed(lambda r: r["blackboard"][name].pop(field)), False
            yield f"{name} with an unknown field", changed(lambda r: r["blackboard"][name].update(colour="red")), False


def check_policy(policy, requests):
    """Checks the requests and the variants of the first; gives how many requests there were."""
    schema = schema_of(policy)
    validator = Draft202012Validator(schema)
    listed = list(requests(schema))
    for what, request in listed:
        agree(policy, validator, request, what, expect=True)
    # The variants change the request that sets the most inputs (records included).
    base = max(listed, key=lambda item: sum(v is not None for v in item[1]["blackboard"].values()))[1]
    for what, request, expect in variants(schema, base):
        agree(policy, validator, request, f"{policy}: {what}", expect)
    return len(listed)


def medication_calls(schema):
    characters = ["a", "ar", "arw", "wr"]
    for case in range(1, 7):
        for character in characters:
            run = ethos("run", f"scenarios/case{case}.scenario", "--policy", "policies/facility.policy",
                        "--character", character, "--format", "json")
            assert run.returncode == 0, run.stderr
            for d in json.loads(run.stdout)["decisions"]:
                yield f"case{case} {character} step {d['step']}", as_request(schema, d, character)


def door_requests(schema):
    for path in sorted(glob.glob(os.path.join(ROOT, "tests", "decide", "*.json"))):
        # (a run with another case file says nothing of the request: its --kb may be the bad input)
        candidates = [a for a in glob.glob(os.path.join(ROOT, "tests", "decide", "*.args"))
                      if os.path.basename(path) in open(a).read() and "door.policy" in open(a).read() and "--kb" not in open(a).read()]
        if not candidates:
            continue
        try:
            request = json.load(open(path))
        except json.JSONDecodeError:
            continue   # not_json.json: not a request at all
        expected = all(open(a + ".golden").read().endswith("[exit 0]\n") for a in candidates)
        if expected:
            yield os.path.relpath(path, ROOT), request


medication_count = check_policy("policies/facility.policy", medication_calls)
check_policy("tests/decide/door.policy", door_requests)

if medication_count < 150:
    failures.append(f"only {medication_count} governor calls of the 24 runs were checked")
for f in failures:
    print("FAIL", f)
print(f"{checked} requests checked ({medication_count} governor calls of the paper's 24 runs); {len(failures)} disagreements")
sys.exit(1 if failures else 0)
