"""The scenario geometry the closed-loop benchmark and the hard-scene
generator share: the unified projection of a scenario's camera (Shen–Chesi
(2), xi = 0 the pinhole), a rotation about an axis, and the pose prior a
robot's kinematics would give. Frames as in the
scenario files: T_a_b maps points in frame b to frame a; camera z forward,
x right, y down."""
import math
import os
import sys

try:
    import numpy as np
except ImportError:  # a virtualenv's python without numpy: rerun the script with Debian's
    if os.path.realpath(sys.executable) != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise


def project(cam, P):
    """Pixels (N x 2) and the denominators z + xi * |P| (N) of camera-frame points P (N x 3)."""
    xi = float(cam.get("xi", 0.0)) if cam.get("model", "pinhole") == "unified" else 0.0
    rho = np.linalg.norm(P, axis=1)
    den = P[:, 2] + xi * rho
    x, y = P[:, 0] / den, P[:, 1] / den
    return np.column_stack([cam["fx"] * x + cam.get("skew", 0.0) * y + cam["cx"], cam["fy"] * y + cam["cy"]]), den


def in_image(cam, uv, den, margin_px=0.0):
    """Per point: in front (positive denominator) and inside the image shrunk by margin_px, out of the dead zone."""
    u, v = uv[:, 0], uv[:, 1]
    inside = (den > 0) & (u >= -0.5 + margin_px) & (u <= cam["width"] - 0.5 - margin_px) & \
        (v >= -0.5 + margin_px) & (v <= cam["height"] - 0.5 - margin_px)
    dead = float(cam.get("dead_zone_radius_px", 0.0))
    if dead > 0:
        inside &= np.hypot(u - cam["cx"], v - cam["cy"]) >= dead
    return inside


def rotation_about(axis, angle):
    """Rodrigues: the rotation by `angle` (rad) about `axis`."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def slerp_rotation(R, s):
    """R^s: the straight rotation from the identity to R at s in [0, 1]."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))
    if angle < 1e-12:
        return np.eye(3)
    if angle > math.pi - 1e-6:  # axis from the symmetric part
        w, V = np.linalg.eigh((R + R.T) / 2.0)
        return rotation_about(V[:, np.argmax(w)], s * angle)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return rotation_about(axis, s * angle)


def with_pose_prior(request, sc):
    """The request plus the scenario's true pose, seeded-perturbed, as a pose_prior."""
    rng = np.random.default_rng(int(sc.get("noise_px", {}).get("seed", 0)) + 1)
    R, t = np.asarray(sc["T_initial_desired"]["R"], float), np.asarray(sc["T_initial_desired"]["t_m"], float)
    return dict(request, pose_prior={
        "R_initial_desired": (rotation_about(rng.normal(size=3), math.radians(2.0)) @ R).tolist(),
        "t_initial_desired": (t + rng.normal(0.0, 0.01, 3)).tolist(),
        "rotation_sigma_deg": 5.0, "translation_sigma_m": 0.02})
