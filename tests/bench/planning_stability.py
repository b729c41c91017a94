#!/usr/bin/env python3
"""Planning stability: does a plan's outcome depend on the ninth decimal of a pixel?

For every scene: `vsplan synth` renders the request a user sends; `vsplan
plan` plans it as sent and again with every pixel nudged by a seeded uniform
draw of +-1e-9 px (--nudges copies), with and without a pose_prior (the
closed-loop bench's, scene_geometry.with_pose_prior). No measurement tells
such copies apart, so a planner that certifies one and not another is
fragile, not cautious. Prints the outcomes (certified, or the plan's status,
or the exit code when there is no plan) and the solver statuses of the
uncertified ones, per column, and every scene whose outcome changed with a
nudge; --json FILE writes them.

usage: planning_stability.py BUILD_DIR SCENARIO_DIR [--nudges K] [--jobs J] [--json FILE]
"""
import argparse
import collections
import concurrent.futures
import glob
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_geometry import with_pose_prior  # noqa: E402 (re-runs with Debian's python when numpy is missing)
import numpy as np  # noqa: E402

NUDGE_PX = 1e-9


def nudged(request, seed):
    """The request with every pixel moved by a uniform draw in [-NUDGE_PX, NUDGE_PX]."""
    rng = np.random.default_rng(seed)
    copy = json.loads(json.dumps(request))
    for c in copy["correspondences"]:
        for key in ("initial", "desired"):
            c[key] = [v + rng.uniform(-NUDGE_PX, NUDGE_PX) for v in c[key]]
    return copy


def outcome(build, request, tmp, name):
    """(outcome, solver status): 'certified', the plan's status, or 'exit N' without a plan."""
    request_path, plan_path = os.path.join(tmp, name + "_request.json"), os.path.join(tmp, name + "_plan.json")
    json.dump(request, open(request_path, "w"))
    p = subprocess.run([os.path.join(build, "clients/vsplan"), "plan", request_path, "--out", plan_path],
                       capture_output=True, text=True, timeout=300)
    if not os.path.exists(plan_path):
        return "exit %d" % p.returncode, None
    plan = json.load(open(plan_path))
    return plan.get("status"), plan.get("solver", {}).get("status")


def run_scene(build, path, nudges):
    sc = json.load(open(path))
    result = {"scene": os.path.basename(path)}
    with tempfile.TemporaryDirectory() as tmp:
        s = subprocess.run([os.path.join(build, "clients/vsplan"), "synth", path], capture_output=True, text=True,
                           timeout=60)
        if s.returncode != 0:
            return dict(result, error="synth exit %d" % s.returncode)
        request = json.loads(s.stdout)
        seed = int(sc.get("noise_px", {}).get("seed", 0))
        for column, base in (("plain", request), ("prior", with_pose_prior(request, sc))):
            copies = [base] + [nudged(base, seed * 1000 + k) for k in range(1, nudges + 1)]
            result[column] = [outcome(build, c, tmp, "%s_%d" % (column, k)) for k, c in enumerate(copies)]
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("build")
    parser.add_argument("scenarios")
    parser.add_argument("--nudges", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json")
    args = parser.parse_args()
    paths = sorted(glob.glob(os.path.join(args.scenarios, "*.json")))
    paths = [p for p in paths if "points_initial_m" in open(p).read()]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda p: run_scene(args.build, p, args.nudges), paths))
    results = [r for r in results if "error" not in r]
    print("%d scenes, each planned as sent and with %d nudges of +-%g px" % (len(results), args.nudges, NUDGE_PX))
    print("| column | plans | outcomes | solver status of the uncertified | scenes whose outcome a nudge changed |")
    print("| --- | ---: | --- | --- | --- |")
    for column in ("plain", "prior"):
        outcomes = collections.Counter(o for r in results for o, _ in r[column])
        solver = collections.Counter(s for r in results for o, s in r[column] if o != "certified" and s)
        changed = [r["scene"] for r in results if len({o for o, _ in r[column]}) > 1]
        print("| %s | %d | %s | %s | %d%s |" % (
            column, sum(outcomes.values()), ", ".join("%s %d" % kv for kv in outcomes.most_common()),
            ", ".join("%s %d" % kv for kv in solver.most_common()) or "-", len(changed),
            (": " + ", ".join(changed)) if changed else ""))
    if args.json:
        json.dump(results, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
