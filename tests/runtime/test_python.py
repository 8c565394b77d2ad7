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
assert rsc_runtime.version() == rsc_runtime.__version__ and rsc_runtime.version().count(".") == 2
assert t.object_index("b") == 1 and t.object_index("zz") == -1 and t.location_index("l2") == 2
ex = rsc_runtime.Executive(t)
assert ex.next()["status"] == "not observed" and not ex.observed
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
# the tick model: one call per cycle with the time; at rest the same decision every tick,
# then executing along the motion, arrival confirms and the next action comes
d0 = ex.tick(poses, t.home, 0.0)
assert d0["status"] == "ok" and d0["motion"], d0
for k in range(1, 5):
    dk = ex.tick(poses, t.home, 0.01 * k)
    assert dk["status"] == "ok" and dk["name"] == d0["name"], dk
mid = [0.5 * (a + b) for a, b in zip(d0["motion"][0], d0["motion"][1])]
dm = ex.tick(poses, mid, 0.1)
assert dm["status"] == "executing" and 0 < dm["progress"] < 1, dm
da = ex.tick(poses, d0["motion"][-1], 0.2)
assert da["confirmed"] and da["status"] == "ok" and da["name"] != d0["name"], da
# an object out of the hand without a drop voids the guarantee, and the dict says so
ex.reset()
ex.observe_symbolic([len(t.locations) + 1, len(t.locations)], "location", location=0)
dv = ex.next()
assert dv["guarantee_voided"] and not dv["guaranteed"] and dv["status"] != "ok", dv
assert "void" in ex.void_reason, ex.void_reason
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
