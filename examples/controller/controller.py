#!/usr/bin/env python3
"""A closed-loop controller in Python on the rsc runtime (docs/runtime.md "Python").

    controller.py TABLE.rstrat [--human-step N] [--noise M] [--seed S]

It runs against a scripted world built from the table's own geometry: the objects start
where the table's initial state has them, perception adds uniform noise (default 2 mm) to
every position, the robot executes each decision's witness motion (the joints end at its
last waypoint), grab/drop move the object with the hand, and after the robot's action
number N (default 4) a human moves an object standing at a location to a free location.
Each cycle: perceive, observe, decide, execute. Prints the decisions and `result: done`.
"""
import argparse
import random
import sys

import rsc_runtime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("table")
    ap.add_argument("--human-step", type=int, default=4)
    ap.add_argument("--noise", type=float, default=0.002)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    try:
        t = rsc_runtime.Table.load(a.table)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rng = random.Random(a.seed)
    L = len(t.locations)
    print(f"scene: {t.scene}, E_p = {t.value:g}, k = {t.human_moves}")

    # the world
    poses, used = [], 0
    for code in t.initial_locations():
        if code < L:
            poses.append(t.location_pose(code))
        else:
            poses.append(t.else_sample_pose(used % t.num_else_samples))
            used += 1
    joints = list(t.home)
    held, held_grasp = -1, -1

    def perceive():
        return [[p[0] + rng.uniform(-a.noise, a.noise), p[1] + rng.uniform(-a.noise, a.noise),
                 p[2] + rng.uniform(-a.noise, a.noise)] + p[3:] for p in poses]

    def human_move():
        occupied = set()
        for i, p in enumerate(poses):
            for l in range(L):
                q = t.location_pose(l)
                if i != held and sum((p[k] - q[k]) ** 2 for k in range(3)) ** 0.5 <= t.location_tolerance(l):
                    occupied.add((l, i))
        free = [l for l in range(L) if all(l != o[0] for o in occupied)]
        at_location = {i for _, i in occupied}
        for l, i in sorted(occupied, key=lambda x: x[1]):
            if free:
                poses[i] = t.location_pose(free[-1])
                print(f"  (a human moves {t.objects[i]} from {t.locations[l]} to {t.locations[free[-1]]})")
                return
        for i in range(len(poses)):  # nothing at a location: an object in Else to a free one
            if i != held and i not in at_location and free:
                poses[i] = t.location_pose(free[-1])
                print(f"  (a human moves {t.objects[i]} to {t.locations[free[-1]]})")
                return

    ex = rsc_runtime.Executive(t)
    actions = 0
    for _ in range(100):
        o = ex.observe(perceive(), joints, held, held_grasp)
        if not o["ok"]:
            print(f"observation refused: {o['error']}", file=sys.stderr)
            return 1
        if o["human_moves"]:
            print(f"human moved {o['human_moves']} object(s): now {o['state']}")
        d = ex.next()
        print(f"decision: {d['status']:<14} {d['name']:<22} bound {d['value']:g}"
              + (f"  -- {d['reason']}" if d["reason"] and d["status"] != "done" else ""))
        if d["status"] == "done":
            print("result: done")
            return 0
        if d["status"] in ("no action", "no progress"):
            print(f"result: stopped ({d['status']})")
            return 1
        if d["status"] == "needs planning":
            # A real controller plans here (the companion planner or its own); this scripted
            # world has no obstacles to avoid, so the connecting motion is direct.
            if d["plan"]["kind"] != "connect":
                print("result: stopped (a motion must be planned for an off-sample pose)")
                return 1
            joints = list(d["motion"][0])
        kind = d["kind"]
        if kind in ("transit", "transfer"):
            if d["motion"]:
                joints = list(d["motion"][-1])
        elif kind == "grab":
            held, held_grasp = d["object"], d["grasp"]
        elif kind == "drop":
            poses[d["object"]] = t.location_pose(d["location"])
            held, held_grasp = -1, -1
        actions += 1
        if actions == a.human_step:
            human_move()
    print("result: step limit")
    return 1


if __name__ == "__main__":
    sys.exit(main())
