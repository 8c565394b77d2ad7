/* A closed-loop controller in C through rsc_runtime.h, against a scripted world built from
 * the table's own geometry: each cycle perceive (object poses with noise, the joints, the
 * gripper), observe, decide, execute the witness motion (the joints end at its last
 * waypoint; grab attaches the object, drop puts it at the location). After the robot's
 * second action a human moves an object standing at a location to a free location.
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
  int held = -1, grasp = -1, actions = 0, step, moved = 0;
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
  for (step = 0; step < 100; ++step) {
    for (i = 0; i < 7 * n; ++i) seen[i] = poses[i] + ((i % 7) < 3 ? 0.004 * ((double)rand() / RAND_MAX - 0.5) : 0.0);
    if (rsc_exec_observe_continuous(ex, seen, n, joints, dof, held, grasp, &err) != RSC_OK) {
      printf("observation refused: %s\n", rsc_error_message(err));
      rsc_error_free(err);
      rsc_exec_free(ex);
      return 1;
    }
    {
      rsc_observation o = RSC_OBSERVATION_INIT;
      rsc_exec_last_observation(ex, &o);
      if (o.human_moves > 0) printf("human moved %u object(s): now %s\n", o.human_moves, rsc_exec_state_name(ex));
    }
    if (rsc_exec_next(ex, &d) != RSC_OK) break;
    if (step == 0) printf("scene %s: first decision %s %s, bound %g\n", rsc_table_scene(t), rsc_status_string(d.status), d.name, d.value);
    printf("decision: %-14s %-20s bound %g%s%s\n", rsc_status_string(d.status), d.name, d.value,
           d.reason[0] && d.status != RSC_STATUS_DONE ? "  -- " : "", d.status != RSC_STATUS_DONE ? d.reason : "");
    if (d.status == RSC_STATUS_DONE) {
      printf("result: done\n");
      rsc_exec_free(ex);
      return 0;
    }
    if (d.status == RSC_STATUS_NO_ACTION || d.status == RSC_STATUS_NO_PROGRESS ||
        (d.status == RSC_STATUS_NEEDS_PLANNING && d.plan_kind != RSC_PLAN_CONNECT))
      break;
    switch (d.action_kind) {
      case RSC_ACTION_TRANSIT:
      case RSC_ACTION_TRANSFER:
        if (d.num_waypoints > 0) memcpy(joints, rsc_exec_path_waypoint(ex, d.path, d.num_waypoints - 1), dof * sizeof(double));
        break;
      case RSC_ACTION_GRAB:
        held = (int)d.object;
        grasp = (int)d.grasp;
        break;
      case RSC_ACTION_DROP:
        rsc_table_location_pose(t, d.location, &poses[7 * d.object], NULL, NULL);
        held = grasp = -1;
        break;
      default: break;
    }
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
  printf("result: stopped\n");
  rsc_exec_free(ex);
  return 1;
}
