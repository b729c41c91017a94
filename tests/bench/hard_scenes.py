#!/usr/bin/env python3
"""A seeded generator of hard scenes of the kind users send, in the scenario
format (../shared/scenarios/README.md), for the closed-loop benchmark.

Drawn as the development set is described (not fitted to its files): 4–12
target points, planar when fewer than 8 and otherwise half the time (a
printed target, tilted up to 35 deg from facing the camera), a box of depth
otherwise; about a quarter narrow-field pinholes (f 900–1150 px), the rest
half pinhole (f 350–900 px), half unified (f 255–330 px, xi 0.8–1.3);
640 x 480; the desired camera around the target (its viewing direction
15–75 deg from the initial one, 0.6–1.4 times the distance, looking at the
target, rolled up to 120 deg); Gaussian noise 0 / 0.3 / 1 px; intrinsics
believed off by 0 / 2 / 5 %; image margins 0 / 5 / 15 px; half the scenes
with an obstacle whose safe sphere the straight path enters (centre 35–65 %
along it, up to 0.3 radii off it, radius 12–30 % of the displacement,
clear of both ends and of the target). Every feature is in the image, past
the margin, in both views.

Only hard scenes are written: those whose straight path (slerp rotation,
linear translation, 201 instants) breaks a true constraint — a feature out
of the image past the margin, a feature behind the camera, an obstacle's
safe sphere entered — recorded in straight_line_breaks as the scenario
files do.

usage: hard_scenes.py OUT_DIR [--count N] [--seed S]
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_geometry import in_image, project, rotation_about, slerp_rotation  # noqa: E402 (re-runs with Debian's python when numpy is missing)
import numpy as np  # noqa: E402

WIDTH, HEIGHT = 640, 480


def draw_camera(rng, narrow):
    if narrow:
        f = rng.uniform(900.0, 1150.0)
        return {"model": "pinhole", "fx": f, "fy": f, "cx": 320.0, "cy": 240.0, "width": WIDTH, "height": HEIGHT}
    cam = {"fx": 0.0, "fy": 0.0, "cx": 320.0 + rng.uniform(-10, 10), "cy": 240.0 + rng.uniform(-8, 8),
           "width": WIDTH, "height": HEIGHT}
    if rng.random() < 0.5:
        cam["model"], f = "pinhole", rng.uniform(350.0, 900.0)
    else:
        cam["model"], f, cam["xi"] = "unified", rng.uniform(255.0, 330.0), rng.uniform(0.8, 1.3)
    cam["fx"], cam["fy"] = f, f * rng.uniform(0.99, 1.01)
    return {k: cam[k] for k in ("model", "fx", "fy", "cx", "cy", "xi", "width", "height") if k in cam}


def believed_camera(rng, cam, error):
    """The intrinsics a user believes: focal lengths off by up to `error`, the centre by up to error * 50 px."""
    est = dict(cam)
    est["fx"] = cam["fx"] * (1 + rng.uniform(-error, error))
    est["fy"] = cam["fy"] * (1 + rng.uniform(-error, error))
    est["cx"] = cam["cx"] + rng.uniform(-1, 1) * error * 50.0
    est["cy"] = cam["cy"] + rng.uniform(-1, 1) * error * 50.0
    if "xi" in est:
        est["xi"] = cam["xi"] * (1 + rng.uniform(-error, error) / 2)
    return est


def unit_perpendicular(rng, d):
    e = np.cross(d, rng.normal(size=3))
    return e / np.linalg.norm(e)


def draw_points(rng, cam, n, planar):
    """Target points in the initial camera frame (metres): centroid ahead, extent filling part of the image."""
    Z = rng.uniform(0.5, 1.3)
    centroid = np.array([rng.uniform(-0.1, 0.1) * Z, rng.uniform(-0.1, 0.1) * Z, Z])
    half = Z * (rng.uniform(0.15, 0.35) * WIDTH / cam["fx"] if cam["model"] == "pinhole" else rng.uniform(0.3, 0.8))
    if planar:
        normal = rotation_about(unit_perpendicular(rng, np.array([0, 0, 1.0])),
                                math.radians(rng.uniform(0, 35))) @ np.array([0, 0, -1.0])
        a = unit_perpendicular(rng, normal)
        b = np.cross(normal, a)
        ab = rng.uniform(-half, half, size=(n, 2))
        return centroid + ab[:, :1] * a + ab[:, 1:] * b, normal
    depth = rng.uniform(0.2, 0.6) * half
    return centroid + rng.uniform([-half, -half, -depth], [half, half, depth], size=(n, 3)), None


def draw_desired_pose(rng, points, narrow):
    """T_initial_desired (R, t): around the target, looking at it, rolled."""
    centroid = points.mean(axis=0)
    back = -centroid / np.linalg.norm(centroid)  # from the target towards the initial camera
    angle = math.radians(rng.uniform(20, 60) if narrow else rng.uniform(15, 75))
    view = rotation_about(unit_perpendicular(rng, back), angle) @ back
    centre = centroid + np.linalg.norm(centroid) * rng.uniform(0.6, 1.4) * view
    z = centroid + rng.uniform(-0.05, 0.05, 3) - centre
    z /= np.linalg.norm(z)
    x = np.cross(np.array([0, 1.0, 0]), z)
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])  # columns: the desired camera's axes in the initial frame
    roll = math.radians(rng.uniform(-120, 120))
    return R @ rotation_about([0, 0, 1.0], roll), centre


def visible(cam, points, R, t, margin):
    uv, den = project(cam, (points - t) @ R)
    return bool(np.all(in_image(cam, uv, den, margin)))


def draw_obstacle(rng, t, points):
    """A safe sphere the straight path enters, clear of both ends and of the target; None if none was found."""
    length = np.linalg.norm(t)
    for _ in range(50):
        radius = rng.uniform(0.12, 0.30) * length
        centre = rng.uniform(0.35, 0.65) * t + rng.uniform(0, 0.3) * radius * unit_perpendicular(rng, t)
        clear = min(np.linalg.norm(centre), np.linalg.norm(centre - t)) > 1.3 * radius
        if clear and np.min(np.linalg.norm(points - centre, axis=1)) > 1.3 * radius:
            return {"center_m": centre.tolist(), "safe_distance_m": float(radius)}
    return None


def straight_line_breaks(cam, points, R, t, margin, obstacles):
    breaks = {"image": False, "depth": False, "obstacle": False}
    for s in np.linspace(0.0, 1.0, 201):
        Rs, ts = slerp_rotation(R, s), s * t
        uv, den = project(cam, (points - ts) @ Rs)
        breaks["depth"] |= bool(np.any(den <= 0))
        breaks["image"] |= bool(np.any(~in_image(cam, uv, den, margin) & (den > 0)))
        breaks["obstacle"] |= any(np.linalg.norm(ts - np.asarray(o["center_m"])) < o["safe_distance_m"]
                                  for o in obstacles)
    return breaks


def draw_scene(rng, index, narrow):
    """One scene with every feature visible in both views, or None (the caller draws again)."""
    cam = draw_camera(rng, narrow)
    n = int(rng.integers(4, 13))
    points, normal = draw_points(rng, cam, n, planar=n < 8 or rng.random() < 0.5)
    R, t = draw_desired_pose(rng, points, narrow)
    margin = float(rng.choice([0.0, 5.0, 15.0]))
    in_front_of_plane = normal is None or normal @ (t - points.mean(axis=0)) > 0
    if not (in_front_of_plane and visible(cam, points, np.eye(3), np.zeros(3), margin) and
            visible(cam, points, R, t, margin)):
        return None
    constraints = {"image_margin_px": margin}
    if rng.random() < 0.5:
        obstacle = draw_obstacle(rng, t, points)
        if obstacle is None:
            return None
        constraints["obstacles"] = [obstacle]
    return {
        "name": "hard-%04d" % index,
        "description": "tests/bench/hard_scenes.py, a seeded random hard scene",
        "camera_true": cam,
        "camera_estimate": believed_camera(rng, cam, float(rng.choice([0.0, 0.02, 0.05]))),
        "points_initial_m": points.tolist(),
        "T_initial_desired": {"R": R.tolist(), "t_m": t.tolist()},
        "noise_px": {"distribution": "gaussian", "magnitude": float(rng.choice([0.0, 0.3, 1.0])),
                     "seed": int(rng.integers(1, 2**31))},
        "scale": {"distance_m": float(np.linalg.norm(t))},
        "constraints": constraints,
        "planner": {"method": "maxmin", "rotation_degree": 2, "translation_degree": 2},
        "straight_line_breaks": straight_line_breaks(cam, points, R, t, margin, constraints.get("obstacles", [])),
    }


def generate(count, seed):
    rng = np.random.default_rng(seed)
    scenes = []
    while len(scenes) < count:
        scene = draw_scene(rng, len(scenes), narrow=rng.random() < 0.25)
        if scene is not None and any(scene["straight_line_breaks"].values()):
            scenes.append(scene)
    return scenes


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--count", type=int, default=120)
    parser.add_argument("--seed", type=int, default=20261217)
    a = parser.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for scene in generate(a.count, a.seed):
        with open(os.path.join(a.out, scene["name"] + ".json"), "w") as f:
            json.dump(scene, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
