#!/usr/bin/env python3
"""Closed-loop quality on hard scenes: plan + tracking against classic IBVS,
both on the same simulator (vsplan-robot --sim, the scenario's true camera,
scene and noise) in the same run, judged against the true scene.

For every scene whose straight line breaks a true constraint
(`straight_line_breaks`): `vsplan synth` renders the request a user sends,
`vsplan plan` plans it (the scene's own planner), then the plan file is
tracked offline (`vsplan-robot --plan`, simulated clock, deterministic) by
  tracking  Shen–Chesi (43) along the plan (the default law)
  ibvs      classic IBVS straight to the desired features (--law ibvs; it
            needs the plan file only for the features and their depths)
Success: reached (final true image error within 1 px + 2 sigma of the noise,
against the true desired view), every feature in the image at every step,
every obstacle clear (the judgement of ../shared/eval/check_robot.py).
Seeded (the scenarios' seeds), bounded (--max-time-s per run, a timeout per
process). Prints a table and the failure reasons; --json FILE writes them.

usage: closed_loop_quality.py BUILD_DIR SCENARIO_DIR [--limit N] [--jobs J] [--json FILE]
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

try:
    import numpy as np
except ImportError:
    if os.path.realpath(sys.executable) != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise


def project(cam, P):
    xi = float(cam.get("xi", 0.0)) if cam.get("model", "pinhole") == "unified" else 0.0
    rho = np.linalg.norm(P, axis=1)
    den = P[:, 2] + xi * rho
    x, y = P[:, 0] / den, P[:, 1] / den
    return np.column_stack([cam["fx"] * x + cam.get("skew", 0.0) * y + cam["cx"], cam["fy"] * y + cam["cy"]]), den


def judge(sc, log_path):
    cam = sc["camera_true"]
    P = np.asarray(sc["points_initial_m"], float)
    obstacles = sc.get("constraints", {}).get("obstacles", [])
    steps = [json.loads(line) for line in open(log_path) if line.strip()] if os.path.exists(log_path) else []
    steps = [s for s in steps if "R" in s]
    if not steps:
        return "no log"
    dead = float(cam.get("dead_zone_radius_px", 0.0))
    for s in steps:
        R, t = np.asarray(s["R"], float), np.asarray(s["t"], float)
        uv, den = project(cam, (P - t) @ R)
        u, v = uv[:, 0], uv[:, 1]
        inside = (u >= -0.5) & (u <= cam["width"] - 0.5) & (v >= -0.5) & (v <= cam["height"] - 0.5)
        if dead > 0:
            inside &= np.hypot(u - cam["cx"], v - cam["cy"]) >= dead
        if np.any(den <= 0) or not np.all(inside):
            return "feature left the image"
        for o in obstacles:
            if np.linalg.norm(t - np.asarray(o["center_m"])) < o["safe_distance_m"]:
                return "obstacle breached"
    R, t = np.asarray(steps[-1]["R"], float), np.asarray(steps[-1]["t"], float)
    Rd, td = np.asarray(sc["T_initial_desired"]["R"], float), np.asarray(sc["T_initial_desired"]["t_m"], float)
    uv, _ = project(cam, (P - t) @ R)
    uv_d, _ = project(cam, (P - td) @ Rd)
    rms = float(np.sqrt(np.mean(np.sum((uv - uv_d) ** 2, axis=1))))
    limit = 1.0 + 2.0 * float(sc.get("noise_px", {}).get("magnitude", 0.0))
    return None if rms <= limit else "not reached (final error %.1f px, %s)" % (rms, steps[-1].get("state", "?"))


def run_scene(build, path, max_time_s):
    sc = json.load(open(path))
    result = {"scene": os.path.basename(path)}
    with tempfile.TemporaryDirectory() as tmp:
        request, plan = os.path.join(tmp, "request.json"), os.path.join(tmp, "plan.json")
        with open(request, "w") as out:
            if subprocess.run([os.path.join(build, "clients/vsplan"), "synth", path], stdout=out,
                              stderr=subprocess.DEVNULL, timeout=60).returncode != 0:
                return dict(result, tracking="no request", ibvs="no request")
        p = subprocess.run([os.path.join(build, "clients/vsplan"), "plan", request, "--out", plan],
                           capture_output=True, text=True, timeout=120)
        result["certified"] = p.returncode == 0
        if not os.path.exists(plan):
            why = "no plan (vsplan plan exit %d)" % p.returncode
            return dict(result, tracking=why, ibvs=why)
        for law in ("tracking", "ibvs"):
            log = os.path.join(tmp, law + ".jsonl")
            try:
                r = subprocess.run([os.path.join(build, "clients/robot/vsplan-robot"), "--sim", path, "--plan", plan,
                                    "--law", law, "--log", log, "--max-time-s", str(max_time_s)],
                                   capture_output=True, text=True, timeout=600)
                result[law] = judge(sc, log) if r.returncode in (0, 5) else "robot exit %d" % r.returncode
            except subprocess.TimeoutExpired:
                result[law] = "robot timed out"
    return result


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build")
    parser.add_argument("scenarios")
    parser.add_argument("--limit", type=int, default=1000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--max-time-s", type=float, default=60.0)
    parser.add_argument("--json")
    a = parser.parse_args()
    files = [f for f in sorted(glob.glob(os.path.join(a.scenarios, "*.json")))
             if any(json.load(open(f)).get("straight_line_breaks", {}).values())][:a.limit]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda f: run_scene(a.build, f, a.max_time_s), files))
    n = len(results)
    print("| law | success | of %d hard scenes |" % n)
    print("| --- | ---: | ---: |")
    for law in ("tracking", "ibvs"):
        ok = sum(r[law] is None for r in results)
        print("| %s | %d | %.1f %% |" % ("plan + tracking" if law == "tracking" else "classic IBVS", ok, 100.0 * ok / n))
    for law in ("tracking", "ibvs"):
        reasons = collections.Counter(
            (r[law].split(" (")[0] if r[law] else "success") for r in results)
        print("%s: %s" % (law, dict(reasons)))
    for r in results:
        if r["tracking"]:
            print("  tracking failed on %s: %s" % (r["scene"], r["tracking"]))
    if a.json:
        json.dump(results, open(a.json, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
