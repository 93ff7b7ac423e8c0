"""ethos's PythonRandom (engine/numerics/python_random.hpp) against CPython's random.Random.

For 110 seeds (0, negative, >= 2^32 and >= 2^64 among them), the draws tests/random/driver.cpp
prints are made here with `random` and compared line by line: random() (as x * 2^53, exactly),
randrange over n > 2^32 not a power of two, over small n, with steps either way and over a width
above 2^63, choice among 13, getrandbits, a shuffle of 1,200 elements, and the words after it.
Then, given ETHOS and tests/random/draws.scenario, the scenario's notes of its draws through the
built-ins (shuffle, choice, randrange, random) are compared with the same draws made here, for its
own `seed 2026` and for seeds given by --seed (0, negative, above 2^64).
Usage: python_random.py DRIVER [ETHOS DRAWS_SCENARIO]
"""
import random
import re
import subprocess
import sys

BIG = [2**40 + 12345, 3 * 2**33 + 1, 2**62 + 7, 10**18 + 9]
LO, HI = -2**63, 2**63 - 1


def seeds():
    fixed = [0, 1, -1, 42, -42, 2**31 - 1, 2**32 - 1, 2**32, 2**32 + 1, -2**32, 2**63 - 1, -2**63,
             2**64 - 1, 2**64, 2**64 + 1, -2**64, 2**100 + 3, -2**127, 10**40 + 7, 12345678901234567890123]
    pick = random.Random(31)
    more = []
    for i in range(90):
        n = pick.getrandbits(pick.choice([8, 31, 32, 33, 63, 64, 65, 96, 200]))
        more.append(-n if i % 3 == 0 else n)
    return fixed + more


def line(label, values):
    return " ".join([label] + [str(v) for v in values])


def expected(seed):
    r = random.Random(seed)
    out = [f"seed {seed}"]
    out.append(line("random", [int(r.random() * 2**53) for _ in range(1000)]))
    out.append(line("big", [r.randrange(BIG[i % 4]) for i in range(1000)]))
    out.append(line("small", [r.randrange(i % 10 + 1) for i in range(1000)]))
    out.append(line("step", [r.randrange(-50, 50, 7) for _ in range(200)]))
    out.append(line("down", [r.randrange(100, -100, -3) for _ in range(200)]))
    out.append(line("wide", [r.randrange(LO, HI) for _ in range(100)]))
    out.append(line("wide5", [r.randrange(LO, HI, 5) for _ in range(100)]))
    letters = list(range(13))
    out.append(line("choice", [r.choice(letters) for _ in range(1000)]))
    out.append(line("bits", [r.getrandbits(i * 3 + 7) for i in range(20)]))
    items = list(range(1200))
    r.shuffle(items)
    out.append(line("shuffle", items))
    out.append(line("after", [r.getrandbits(32) for _ in range(5)]))
    return out


def main():
    all_seeds = seeds()
    got = subprocess.run([sys.argv[1]] + [str(s) for s in all_seeds], capture_output=True, text=True, check=True)
    got_lines = got.stdout.splitlines()
    want_lines = [l for s in all_seeds for l in expected(s)]
    if len(got_lines) != len(want_lines):
        print(f"FAIL: {len(got_lines)} lines from the driver, {len(want_lines)} expected")
        return 1
    seed = None
    for g, w in zip(got_lines, want_lines):
        if w.startswith("seed "):
            seed = w[5:]
        if g != w:
            gw, ww = g.split(), w.split()
            at = next((i for i, (a, b) in enumerate(zip(gw, ww)) if a != b), min(len(gw), len(ww)))
            print(f"FAIL: seed {seed}, `{ww[0]}` differs at draw {at}: ethos {gw[at:at + 3]}, python {ww[at:at + 3]}")
            return 1
    replayed = ""
    if len(sys.argv) > 3:
        for seed in [None, 0, -7, 2**64 + 1, 10**30]:
            failure = replay(sys.argv[2], sys.argv[3], seed)
            if failure:
                print(f"FAIL: {failure}")
                return 1
        replayed = "; draws.scenario replayed for 5 seeds"
    print(f"ok: {len(all_seeds)} seeds, {len(want_lines)} lines identical to python {sys.version.split()[0]}{replayed}")
    return 0


NOTE = re.compile(r"step (\d+): (\w+) at (\d+), p = ([^,]+), stepped (-?\d+), order \[([^\]]*)\]")


def replay(ethos, scenario, seed):
    """The notes of `ethos run draws.scenario` against python's draws; a failure's text, or None."""
    args = [ethos, "run", scenario, "--scenario", "seeded"] + ([] if seed is None else ["--seed", str(seed)])
    out = subprocess.run(args, capture_output=True, text=True).stdout
    notes = NOTE.findall(out)
    r = random.Random(2026 if seed is None else seed)
    order = [1, 2, 3, 4, 5]
    r.shuffle(order)
    want = []
    for step in range(1, 5):
        who, hour, p, stepped = r.choice(["known", "stranger"]), r.randrange(24), r.random(), r.randrange(-10, 10, 3)
        want.append((str(step), who, str(hour), p, str(stepped), ", ".join(map(str, order))))
    got = [(s, w, h, float(p), st, o) for (s, w, h, p, st, o) in notes]
    if got != want:
        return f"draws.scenario with seed {seed}: ethos noted {got}, python drew {want}"
    return None


if __name__ == "__main__":
    sys.exit(main())
