#!/usr/bin/env python3
"""Exports of `handeye solve` read back by independent parsers (issue 12).

Runs the real binary on the bundled ETH set (eye-in-hand, metres), on the same set in millimetres
and on an eye-to-hand set built from it (robot poses inverted: inv(G_i)^-1 X C_i = G_i X C_i = Y),
reads the OpenCV FileStorage YAML and the ROS YAML with PyYAML and the URDF with xml.etree, and
compares every transform with the JSON document's X to 1e-9. Also measures the JSON document's
size (lean by default, per-motion rows with --include motions) and checks its indentation.

Usage: export_readback_test.py HANDEYE_BINARY EXAMPLES_DIR
Exit 77 (skipped) when PyYAML is missing.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

try:
    import yaml
except ImportError:
    print("skipped: python3-yaml is not installed")
    sys.exit(77)

TOLERANCE = 1e-9
FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL:", message)


def close(a, b, what, tolerance=TOLERANCE):
    check(abs(a - b) <= tolerance, f"{what}: {a!r} != {b!r}")


def run(binary, args):
    done = subprocess.run([binary, *args], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"handeye {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done.stdout


def rotation_from_quaternion(w, x, y, z):
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]


def rotation_from_rpy(roll, pitch, yaw):  # URDF: R = Rz(yaw) Ry(pitch) Rx(roll)
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def inverse(matrix):  # of a rigid 4x4
    r = [[matrix[c][r] for c in range(3)] for r in range(3)]
    t = [-sum(r[i][k] * matrix[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


class OpenCvLoader(yaml.SafeLoader):
    """PyYAML with OpenCV's `!!opencv-matrix` tag (a mapping)."""


OpenCvLoader.add_constructor("tag:yaml.org,2002:opencv-matrix",
                             lambda loader, node: loader.construct_mapping(node, deep=True))


def read_opencv(text):
    check(text.startswith("%YAML:1.0\n"), "OpenCV YAML starts with %YAML:1.0")
    # PyYAML knows only "%YAML 1.1"; the rest is plain YAML 1.1.
    return yaml.load(text.split("\n", 1)[1], Loader=OpenCvLoader)


def matrix_node(node, rows, cols, what):
    check(node["rows"] == rows and node["cols"] == cols and node["dt"] == "d",
          f"{what}: {rows}x{cols} of dt d")
    data = node["data"]
    return [[data[r * cols + c] for c in range(cols)] for r in range(rows)]


def compare_exports(binary, dataset_path, label, frames):
    document = json.loads(run(binary, ["solve", dataset_path]))
    x = document["X"]["matrix"]
    y = document["Y"]["matrix"]
    unit = document["X"]["length_unit"]
    metres = 1e-3 if unit == "mm" else 1.0
    configuration = document["configuration"]
    parent = frames["flange"] if configuration == "eye_in_hand" else frames["base"]
    child = frames["camera"]

    cv = read_opencv(run(binary, ["solve", dataset_path, "--format", "opencv"]))
    for key, expected in (("X", x), ("Y", y)):
        got = matrix_node(cv[key], 4, 4, f"{label} opencv {key}")
        for r in range(4):
            for c in range(4):
                close(got[r][c], expected[r][c], f"{label} opencv {key}[{r}][{c}]")
    r_x = matrix_node(cv["R_X"], 3, 3, f"{label} opencv R_X")
    t_x = matrix_node(cv["t_X"], 3, 1, f"{label} opencv t_X")
    for r in range(3):
        close(t_x[r][0], x[r][3], f"{label} opencv t_X[{r}]")
        for c in range(3):
            close(r_x[r][c], x[r][c], f"{label} opencv R_X[{r}][{c}]")
    check(cv["configuration"] == configuration, f"{label} opencv configuration")
    check(cv["length_unit"] == unit, f"{label} opencv length_unit")
    close(cv["rotation_rms_deg"], document["residuals"]["rotation_deg"]["rms"],
          f"{label} opencv rotation_rms_deg")
    close(cv["translation_rms"], document["residuals"]["translation"]["rms"],
          f"{label} opencv translation_rms")

    ros_text = run(binary, ["solve", dataset_path, "--format", "ros"])
    ros = yaml.safe_load(ros_text)
    check(ros["parent_frame"] == parent and ros["child_frame"] == child, f"{label} ros frames")
    q = ros["rotation"]
    close(math.sqrt(q["w"] ** 2 + q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2), 1.0, f"{label} ros |q|")
    rotation = rotation_from_quaternion(q["w"], q["x"], q["y"], q["z"])
    for r in range(3):
        close(ros["translation"]["xyz"[r]], x[r][3] * metres, f"{label} ros translation {r} (m)")
        for c in range(3):
            close(rotation[r][c], x[r][c], f"{label} ros rotation[{r}][{c}]")
    publisher = [line for line in ros_text.splitlines() if "static_transform_publisher" in line]
    check(len(publisher) == 1 and publisher[0].startswith("# ros2 run tf2_ros "),
          f"{label} ros: one static_transform_publisher comment")
    words = publisher[0].split() if publisher else []
    flags = {words[k]: words[k + 1] for k in range(len(words) - 1) if words[k].startswith("--")}
    check(flags.get("--frame-id") == parent and flags.get("--child-frame-id") == child,
          f"{label} ros publisher frames")
    for axis in "xyz":
        close(float(flags.get("--" + axis, "nan")), ros["translation"][axis],
              f"{label} ros publisher --{axis}")
        close(float(flags.get("--q" + axis, "nan")), q[axis], f"{label} ros publisher --q{axis}")
    close(float(flags.get("--qw", "nan")), q["w"], f"{label} ros publisher --qw")

    robot = ET.fromstring(run(binary, ["solve", dataset_path, "--format", "urdf"]))
    joints = robot.findall("joint")
    check(len(joints) == 1 and joints[0].get("type") == "fixed", f"{label} urdf: one fixed joint")
    joint = joints[0]
    check(joint.find("parent").get("link") == parent, f"{label} urdf parent")
    check(joint.find("child").get("link") == child, f"{label} urdf child")
    origin = joint.find("origin")
    xyz = [float(v) for v in origin.get("xyz").split()]
    rpy = [float(v) for v in origin.get("rpy").split()]
    rotation = rotation_from_rpy(*rpy)
    for r in range(3):
        close(xyz[r], x[r][3] * metres, f"{label} urdf xyz {r} (m)")
        for c in range(3):
            close(rotation[r][c], x[r][c], f"{label} urdf rpy -> R[{r}][{c}]")

    summary = run(binary, ["solve", dataset_path, "--format", "summary"])
    check(f"X = T_{parent}_{child}" in summary, f"{label} summary names X's frames")
    line = [l for l in summary.splitlines() if l.strip().startswith("translation:")]
    mm = [float(v) for v in line[0].split(":")[1].replace("mm", "").split(",")] if line else []
    for r in range(3):
        close(mm[r] if mm else float("nan"), x[r][3] * metres * 1e3,
              f"{label} summary translation {r} (mm)", 5e-4)


def main():
    binary, examples = sys.argv[1], sys.argv[2]
    with open(os.path.join(examples, "ethz_sr300_eye_in_hand.json"), encoding="utf-8") as f:
        eth = json.load(f)
    full_path = os.path.join(examples, "ethz_sr300_eye_in_hand.json")
    defaults = {"base": "base_link", "flange": "tool0", "camera": "camera_optical_frame",
                "target": "target"}
    with tempfile.TemporaryDirectory() as tmp:
        small = dict(eth, pairs=eth["pairs"][:30])
        sets = []

        path = os.path.join(tmp, "eye_in_hand.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(small, f)
        sets.append((path, "eye_in_hand, m, default frames", defaults))

        millimetres = json.loads(json.dumps(small))
        millimetres["units"] = {"length": "mm", "angle": "rad"}
        frames = {"base": "ur_base", "flange": "ur_tool0", "camera": "sr300_ir",
                  "target": "board"}
        millimetres["frames"] = frames
        for pair in millimetres["pairs"]:
            for side in ("robot", "camera"):
                for r in range(3):
                    pair[side]["matrix"][r][3] *= 1e3
        path = os.path.join(tmp, "eye_in_hand_mm.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(millimetres, f)
        sets.append((path, "eye_in_hand, mm, named frames", frames))

        to_hand = json.loads(json.dumps(small))
        to_hand["configuration"] = "eye_to_hand"
        to_hand["frames"] = frames
        for pair in to_hand["pairs"]:
            pair["robot"]["matrix"] = inverse(pair["robot"]["matrix"])
        path = os.path.join(tmp, "eye_to_hand.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(to_hand, f)
        sets.append((path, "eye_to_hand, m, named frames", frames))

        for path, label, expected_frames in sets:
            compare_exports(binary, path, label, expected_frames)

        output = os.path.join(tmp, "x.yaml")
        check(run(binary, ["solve", sets[0][0], "--format", "ros", "-o", output]) == "",
              "-o writes nothing to stdout")
        with open(output, encoding="utf-8") as f:
            check("parent_frame: tool0" in f.read(), "-o writes the export to the file")

    lean = run(binary, ["solve", full_path])
    full = run(binary, ["solve", full_path, "--include", "motions", "--compact"])
    compact = run(binary, ["solve", full_path, "--compact"])
    lean_doc, full_doc = json.loads(lean), json.loads(full)
    check("per_motion" not in lean_doc["residuals"], "per-motion residuals left out by default")
    check(len(lean_doc["residuals"]["per_pose"]) == 169, "per-pose residuals stay")
    check(len(full_doc["residuals"]["per_motion"]) == full_doc["motions_used"],
          "--include motions adds one row per motion used")
    check(len(lean.encode()) <= 64 * 1024, f"169-stop document {len(lean.encode())} B > 64 KB")
    check(compact.count("\n") == 1, "--compact prints one line")
    check(lean.splitlines()[1].startswith('  "') and not lean.splitlines()[1].startswith('   '),
          "indented by two spaces")
    print(f"figure: 169-stop calibration document {len(lean.encode())} B "
          f"({lean.count(chr(10))} lines), with --include motions {len(full.encode())} B")
    if FAILURES:
        print(f"{len(FAILURES)} failure(s)")
        return 1
    print("all exports read back")
    return 0


if __name__ == "__main__":
    sys.exit(main())
