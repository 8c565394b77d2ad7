/* A closed-loop controller in C through rsc_runtime.h at a fixed control rate (100 Hz,
 * simulated time; docs/runtime.md "The tick model"), against a scripted world built from
 * the table's own geometry: each cycle perceive (object poses with noise, the joints, the
 * gripper), rsc_exec_tick, and advance the arm along the decision's witness motion at
 * 1 rad/s (grab / drop: 0.1 s, the gripper). After the robot's fourth action a human moves
 * an object standing at a location to a free location.
 *   controller_c TABLE.rstrat
 * Prints "first decision ok" and "result: done"; exit 0 when the task is done. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rsc_runtime.h"

#define MAX_OBJECTS 64
#define MAX_DOF 32

static double dist3(const double* a, const double* b) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* the object standing within location l's tolerance, or -1 */
static int object_at(const rsc_table* t, const double* poses, size_t n, int held, size_t l) {
  double pose[7], tol;
  size_t i;
  rsc_table_location_pose(t, l, pose, &tol, NULL);
  for (i = 0; i < n; ++i)
    if ((int)i != held && dist3(&poses[7 * i], pose) <= tol) return (int)i;
  return -1;
}

int main(int argc, char** argv) {
  rsc_error* err = NULL;
  rsc_table* t;
  rsc_exec* ex;
  rsc_decision d = RSC_DECISION_INIT;
  double poses[7 * MAX_OBJECTS], seen[7 * MAX_OBJECTS], joints[MAX_DOF];
  int32_t locs[MAX_OBJECTS];
  rsc_ee ee;
  size_t n, dof, L, i, k, sample = 0;
  int held = -1, grasp = -1, actions = 0, moved = 0, kind = -1, phase = -1;
  long cycle;
  int32_t path = -1;
  uint32_t object = 0, location = 0;
  size_t waypoint = 0;
  double rest[MAX_DOF], phase_t = 0;
  if (argc != 2) {
    fprintf(stderr, "usage: %s TABLE.rstrat\n", argv[0]);
    return 2;
  }
  t = rsc_table_load(argv[1], &err);
  if (!t) {
    fprintf(stderr, "error %d (%s): %s\n", rsc_error_code(err), rsc_error_string(rsc_error_code(err)),
            rsc_error_message(err));
    rsc_error_free(err);
    return 2;
  }
  n = rsc_table_num_objects(t);
  dof = rsc_table_dof(t);
  L = rsc_table_num_locations(t);
  ex = rsc_exec_create(t, &err);
  rsc_table_free(t); /* the executive keeps the table: read it through rsc_exec_table */
  if (!ex || n > MAX_OBJECTS || dof == 0 || dof > MAX_DOF || rsc_table_num_else_samples(rsc_exec_table(ex)) == 0) {
    fprintf(stderr, "error: %s\n", err ? rsc_error_message(err) : "table too large or without geometry");
    rsc_error_free(err);
    rsc_exec_free(ex);
    return 2;
  }
  t = (rsc_table*)rsc_exec_table(ex);
  /* the world starts in the executive's initial state */
  rsc_exec_state(ex, locs, n, &ee);
  for (i = 0; i < n; ++i) {
    if ((size_t)locs[i] < L) rsc_table_location_pose(t, (size_t)locs[i], &poses[7 * i], NULL, NULL);
    else rsc_table_else_sample_pose(t, sample++ % rsc_table_num_else_samples(t), &poses[7 * i], NULL);
  }
  memcpy(joints, rsc_table_home(t), dof * sizeof(double));
  srand(1);
  for (cycle = 0; cycle < 60000; ++cycle) {
    const double now = cycle * 0.01;
    for (i = 0; i < 7 * n; ++i) seen[i] = poses[i] + ((i % 7) < 3 ? 0.004 * ((double)rand() / RAND_MAX - 0.5) : 0.0);
    if (rsc_exec_tick(ex, seen, n, joints, dof, held, grasp, now, &d) != RSC_OK) break;
    if (d.new_human_moves > 0) printf("human moved %u object(s): now %s\n", d.new_human_moves, rsc_exec_state_name(ex));
    if (d.status == RSC_STATUS_DONE) {
      printf("result: done\n");
      rsc_exec_free(ex);
      return 0;
    }
    if (d.status == RSC_STATUS_OK || d.status == RSC_STATUS_NOT_GUARANTEED ||
        (d.status == RSC_STATUS_NEEDS_PLANNING && d.plan_kind == RSC_PLAN_CONNECT)) {
      if (actions == 0 || d.confirmed || (int)d.action_kind != kind || d.object != object || d.location != location) {
        if (actions == 0)
          printf("scene %s: first decision %s %s, bound %g\n", rsc_table_scene(t), rsc_status_string(d.status), d.name, d.value);
        printf("%.2f s: %-14s %-20s bound %g%s%s\n", now, rsc_status_string(d.status), d.name, d.value,
               d.reason[0] ? "  -- " : "", d.reason);
        kind = (int)d.action_kind, object = d.object, location = d.location;
        path = d.path, waypoint = 0, phase = (kind == RSC_ACTION_GRAB || kind == RSC_ACTION_DROP) ? 0 : -1, phase_t = 0;
        memcpy(rest, joints, dof * sizeof(double));
        if (++actions >= 4 && !moved) { /* a human moves an object from a location to a free one */
          for (i = 0; i < L && !moved; ++i) {
            int obj = object_at(t, poses, n, held, i);
            if (obj < 0) continue;
            for (k = L; k-- > 0 && !moved;)
              if (object_at(t, poses, n, held, k) < 0) {
                rsc_table_location_pose(t, k, &poses[7 * obj], NULL, NULL);
                printf("  (a human moves %s from %s to %s)\n", rsc_table_object_name(t, (size_t)obj),
                       rsc_table_location_name(t, i), rsc_table_location_name(t, k));
                moved = 1;
              }
          }
        }
      }
    } else if (d.status != RSC_STATUS_EXECUTING) {
      printf("%.2f s: %s: %s\n", now, rsc_status_string(d.status), d.reason);
      break;
    }
    /* advance the arm by 10 ms: 0.01 rad (max-norm) along the path, or the grab / drop */
    if (path >= 0 && waypoint < rsc_exec_path_num_waypoints(ex, path)) {
      const double* b = rsc_exec_path_waypoint(ex, path, waypoint);
      double gap = 0, step = 0.01;
      for (i = 0; i < dof; ++i) gap = fabs(b[i] - joints[i]) > gap ? fabs(b[i] - joints[i]) : gap;
      if (gap <= step) {
        memcpy(joints, b, dof * sizeof(double));
        ++waypoint;
      } else {
        for (i = 0; i < dof; ++i) joints[i] += (b[i] - joints[i]) * step / gap;
      }
    } else if (phase >= 0 && phase <= 2) {
      phase_t += 0.01;
      memcpy(joints, rest, dof * sizeof(double));
      if (phase == 0) joints[dof - 1] += 0.1 * (phase_t < 0.1 ? phase_t / 0.1 : 1.0);
      if (phase == 2) joints[dof - 1] += 0.1 * (phase_t < 0.1 ? 1.0 - phase_t / 0.1 : 0.0);
      if (phase == 1) {
        if (kind == RSC_ACTION_GRAB) {
          held = (int)object;
          grasp = (int)d.grasp;
        } else {
          rsc_table_location_pose(t, location, &poses[7 * object], NULL, NULL);
          held = grasp = -1;
        }
        joints[dof - 1] += 0.1;
        phase = 2, phase_t = 0;
      } else if (phase_t >= 0.1) {
        phase = phase == 0 ? 1 : 3, phase_t = 0;
      }
    }
  }
  printf("result: stopped\n");
  rsc_exec_free(ex);
  return 1;
}
