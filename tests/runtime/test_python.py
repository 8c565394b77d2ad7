"""The Python bindings (runtime/python): load errors, observation checks, decisions with
motions, and the example controller's closed loop with a human move.
    test_python.py SAMPLE.rstrat CONTROLLER.py"""
import subprocess
import sys

import rsc_runtime

table_path, controller = sys.argv[1], sys.argv[2]

try:
    rsc_runtime.Table.load("/nonexistent.rstrat")
    raise SystemExit("a missing table was loaded")
except ValueError as e:
    assert "cannot read" in str(e), e
try:
    rsc_runtime.Table.from_bytes(b"not a table")
    raise SystemExit("a damaged table was loaded")
except ValueError:
    pass

t = rsc_runtime.Table.load(table_path)
assert t.scene == "sample" and t.dof == 2 and t.objects == ["a", "b"], (t.scene, t.dof, t.objects)
assert rsc_runtime.format_version == 5
ex = rsc_runtime.Executive(t)
poses = [t.location_pose(0), t.else_sample_pose(0)]
# a zero quaternion (perception not ready) is refused
bad = ex.observe([[0.5, 0, 0, 0, 0, 0, 0], poses[1]], t.home)
assert not bad["ok"] and "quaternion" in bad["error"], bad
o = ex.observe(poses, t.home)
assert o["ok"] and o["human_moves"] == 0, o
d = ex.next()
assert d["status"] == "ok" and d["guaranteed"], d
assert d["kind"] == "transit" and d["motion"], d
# the motion starts at the arm and ends at the pre-grasp of the object it goes to
assert max(abs(x - y) for x, y in zip(d["motion"][0], t.home)) <= t.joint_tolerance
pos = t.initial_locations()[d["object"]]
pos = pos if pos < len(t.locations) else len(t.locations)  # sample 0
want = t.pregrasp(pos, d["grasp"], d["object"])
assert want is not None and max(abs(x - y) for x, y in zip(d["motion"][-1], want)) <= t.joint_tolerance, (d, want)
# the arm arrives at that pre-grasp but a human has taken the object away (to somewhere
# else): the transit is confirmed, one human move counted, and the hand hovers there
moved = list(poses)
moved[d["object"]] = [0.9, 0.9, 0.0, 0, 0, 0, 1]
o = ex.observe(moved, want)
assert o["ok"] and o["robot_action_confirmed"] and o["human_moves"] == 1, o
st = ex.state
assert st["ee"] == "hover" and st["location"] == pos and st["grasp"] == d["grasp"], st
assert "hover:" in st["name"], st
ex.reset()
# wrong sizes are refused, the executive cannot be built on nothing
assert not ex.observe(poses[:1], t.home)["ok"]
try:
    rsc_runtime.Executive(t, position_hysteresis=-1)
    raise SystemExit("negative hysteresis accepted")
except ValueError:
    pass

out = subprocess.run([sys.executable, controller, table_path], capture_output=True, text=True)
print(out.stdout, out.stderr)
assert out.returncode == 0, out.returncode
assert "human moved" in out.stdout and "result: done" in out.stdout
print("python bindings: ok")
