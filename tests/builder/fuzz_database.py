#!/usr/bin/env python3
"""Damaged databases through the tools, as a user would meet them: copies of a
good database truncated or with bits flipped anywhere (the datasets included),
each given to `handdb inspect`, `handdb verify` and `handmatch run`. Every run
must end in a clean one-line error (exit 2), a reported difference (verify,
exit 1), or an output identical to the good database's (the flip hit padding);
never a crash, never other results.

usage: fuzz_database.py HANDDB HANDMATCH DB.h5 CLIP_DIR [--copies N] [--seed S]
Prints the counts; exits 1 when a run crashed or served damaged data.
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=120)
    return p.returncode, p.stdout, p.stderr


def normalise(text):
    # What differs between two good runs: timings and the file's name.
    text = re.sub(r'"latency_us":[0-9.]+', "", text)
    return re.sub(r"\S*\.h5", "DB", text)


def main():
    a = argparse.ArgumentParser()
    a.add_argument("handdb")
    a.add_argument("handmatch")
    a.add_argument("db")
    a.add_argument("clip")
    a.add_argument("--copies", type=int, default=40)
    a.add_argument("--seed", type=int, default=1)
    args = a.parse_args()
    rng = random.Random(args.seed)
    work = tempfile.mkdtemp()
    good = open(args.db, "rb").read()
    out = os.path.join(work, "out.jsonl")

    def tools(path):
        yield "inspect", [args.handdb, "inspect", path]
        yield "verify", [args.handdb, "verify", path, "--sample", "3"]
        yield "run", [args.handmatch, "run", "--db", path, "--cam0", args.clip + "/cam0.avi",
                      "--cam1", args.clip + "/cam1.avi", "--max-frames", "5", "--placement",
                      "fixed", "--out", out]

    def output(tool, stdout):
        if tool == "run":
            return normalise(open(out).read()) if os.path.exists(out) else ""
        return normalise(stdout)

    reference = {}
    for tool, cmd in tools(args.db):
        rc, stdout, _ = run(cmd)
        if rc != 0:
            sys.exit(f"fuzz_database: {tool} fails on the good database")
        reference[tool] = output(tool, stdout)
    counts = {"clean error": 0, "reported by verify": 0, "harmless": 0, "crash": 0,
              "undetected damage": 0}
    bad = []
    for copy in range(args.copies):
        data = bytearray(good)
        if copy % 2 == 0:
            what = f"truncated to {rng.randrange(len(data))} bytes"
            del data[int(what.split()[2]):]
        else:
            at = [rng.randrange(len(data)) for _ in range(rng.randint(1, 4))]
            for i in at:
                data[i] ^= 1 << rng.randrange(8)
            what = f"bits flipped at {at}"
        path = os.path.join(work, f"copy{copy}.h5")
        open(path, "wb").write(data)
        for tool, cmd in tools(path):
            if os.path.exists(out):
                os.remove(out)
            rc, stdout, stderr = run(cmd)
            if rc == 2 and len(stderr.strip().splitlines()) == 1:
                counts["clean error"] += 1
            elif rc == 1 and tool == "verify":
                counts["reported by verify"] += 1
            elif rc == 0 and output(tool, stdout) == reference[tool]:
                counts["harmless"] += 1
            elif rc == 0:
                counts["undetected damage"] += 1
                bad.append(f"{tool} on copy {copy} ({what}): other output, exit 0")
            else:
                counts["crash"] += 1
                bad.append(f"{tool} on copy {copy} ({what}): exit {rc}: {stderr.strip()[-200:]}")
        os.remove(path)
    shutil.rmtree(work)
    runs = 3 * args.copies
    print(f"fuzz_database: {args.copies} damaged copies, {runs} runs: " +
          ", ".join(f"{n} {k}" for k, n in counts.items()))
    for line in bad[:10]:
        print("  " + line)
    sys.exit(1 if bad else 0)


main()
