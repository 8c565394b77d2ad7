/* C API of the rsc runtime (docs/runtime.md): load a .rstrat strategy table and run its
 * executive. Opaque handles; every function is noexcept (no C++ exception crosses this
 * boundary); errors are returned as codes plus an rsc_error object with a message.
 * Object locations use the LocCode encoding: 0..L-1 a location, L = ELSE, L+1+g = in the
 * hand with grasp g. */
#ifndef RSC_RUNTIME_H
#define RSC_RUNTIME_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* The runtime's release (semver, CHANGELOG.md; docs/runtime.md "Versioning"): the header's
 * and, from rsc_version(), the linked library's. */
#define RSC_VERSION_MAJOR 0
#define RSC_VERSION_MINOR 2
#define RSC_VERSION_PATCH 0
#define RSC_VERSION_STRING "0.2.0"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rsc_table rsc_table; /* a loaded, validated strategy table */
typedef struct rsc_exec rsc_exec;   /* an executive over a table (keeps the table alive) */
typedef struct rsc_error rsc_error; /* an error: code and message */

/* Load error codes (same values as rsc::rt::LoadError), plus API errors from 100. */
enum {
  RSC_OK = 0,
  RSC_ERR_IO = 1,
  RSC_ERR_TOO_SHORT = 2,
  RSC_ERR_BAD_MAGIC = 3,
  RSC_ERR_UNSUPPORTED_VERSION = 4,
  RSC_ERR_BAD_LENGTH = 5,
  RSC_ERR_BAD_CHECKSUM = 6,
  RSC_ERR_TRUNCATED = 7,
  RSC_ERR_BAD_SECTION = 8,
  RSC_ERR_BAD_COUNT = 9,
  RSC_ERR_BAD_INDEX = 10,
  RSC_ERR_BAD_VALUE = 11,
  RSC_ERR_BAD_DFA = 12,
  RSC_ERR_BAD_STATE = 13,
  RSC_ERR_BAD_ROW = 14,
  RSC_ERR_INVALID_ARGUMENT = 100, /* NULL handle, array size other than the table's, bad option */
  RSC_ERR_BAD_OBSERVATION = 101,  /* values the executive refused (not finite, non-unit quaternion, ...) */
  RSC_ERR_INTERNAL = 102          /* out of memory or another internal failure */
};

/* Decision status (same values as rsc::rt::DecisionStatus). */
enum {
  RSC_STATUS_OK = 0,
  RSC_STATUS_DONE = 1,
  RSC_STATUS_NOT_GUARANTEED = 2,
  RSC_STATUS_NO_ACTION = 3,
  RSC_STATUS_NEEDS_PLANNING = 4, /* the table has no witness for this: plan (see plan_kind) */
  RSC_STATUS_NO_PROGRESS = 5,    /* the same decision over and over with no effect: stop */
  RSC_STATUS_EXECUTING = 6,      /* rsc_exec_tick: the action in progress, the arm on its motion */
  RSC_STATUS_STALLED = 7,        /* rsc_exec_tick: the action stopped advancing (timeouts in s) */
  RSC_STATUS_DIVERGED = 8,       /* rsc_exec_tick: the arm left the tube around the motion */
  RSC_STATUS_NOT_OBSERVED = 9,   /* no observation accepted since create / reset */
  RSC_STATUS_OBSERVATION_REFUSED = 10 /* the last observation was refused (reason) */
};
/* What to plan for RSC_STATUS_NEEDS_PLANNING (same values as rsc::rt::PlanKind). */
enum { RSC_PLAN_NONE = 0, RSC_PLAN_TARGET = 1, RSC_PLAN_CONNECT = 2 };
/* Action kinds (same values as rsc::rt::ActionKind). */
enum { RSC_ACTION_TRANSIT = 0, RSC_ACTION_GRAB = 1, RSC_ACTION_TRANSFER = 2, RSC_ACTION_DROP = 3 };
/* End-effector kinds (same values as rsc::rt::EeKind). */
enum { RSC_EE_HOME = 0, RSC_EE_AT = 1, RSC_EE_ELSE = 2, RSC_EE_LOCATION = 3, RSC_EE_HOVER = 4 };

/* Symbolic end-effector: kind, and object+grasp (AT), location (LOCATION) or location+grasp
 * (HOVER: the empty hand at that pre-grasp, aligned with no object; location = the number of
 * locations for an Else sample). */
typedef struct rsc_ee {
  int32_t kind;
  uint32_t object;
  uint32_t grasp;
  uint32_t location;
} rsc_ee;

/* The executive's answer. `name` and `reason` stay valid until the next rsc_exec_next,
 * rsc_exec_tick or rsc_exec_free on the same executive. The witness path is read with
 * rsc_exec_path_* (valid while the executive lives, even after rsc_table_free).
 * Set `size` to sizeof(rsc_decision) before the call (RSC_DECISION_INIT): a library of a
 * later release writes only the fields that fit, so structs of older headers keep working. */
typedef struct rsc_decision {
  size_t size;           /* in: sizeof(rsc_decision) of the caller's header */
  int32_t status;        /* RSC_STATUS_* */
  int32_t guaranteed;    /* 1 if the bound `value` holds */
  int32_t action_kind;   /* RSC_ACTION_* (meaningful when a row was chosen: row >= 0) */
  uint32_t object, grasp, location;
  int32_t row;           /* row index, or -1 */
  int32_t path;          /* witness path index, or -1 */
  double cost;           /* the action's cost */
  double value;          /* remaining guaranteed bound (row value) */
  uint32_t human_moves;  /* human moves counted since reset */
  uint32_t q;            /* current DFA state */
  const char* name;      /* readable action, e.g. "transit(w1,top)" ("" if none) */
  const char* reason;    /* why not OK ("" when OK) */
  size_t num_waypoints;  /* waypoints of `path` (0 if none) */
  int32_t plan_kind;     /* RSC_PLAN_*: what to plan when status is RSC_STATUS_NEEDS_PLANNING */
  double plan_pose[7];   /* RSC_PLAN_TARGET: the object's observed pose x y z qx qy qz qw */
  double start_gap;      /* RSC_PLAN_CONNECT: max-norm distance (rad) from the joints to the path's start */
  const double* plan_target; /* the wanted end configuration (dof doubles), NULL if it depends on the pose */
  /* what the observations since the previous decision did */
  int32_t confirmed;         /* 1: the previous decision's action was confirmed */
  uint32_t new_human_moves;  /* human moves counted (included in human_moves) */
  int32_t guarantee_voided;  /* 1: an unexplained change voided the guarantee (rsc_exec_void_reason) */
  /* rsc_exec_tick: the action in progress */
  double progress;       /* 0..1 along the motion (grab / drop: 0, 0.5 once the gripper changed) */
  double elapsed;        /* s since the action's decision */
  double tube_distance;  /* max-norm distance (rad) of the joints from the motion */
} rsc_decision;
/* A zeroed rsc_decision with its size: `rsc_decision d = RSC_DECISION_INIT;` */
static inline rsc_decision rsc_decision_init(void) {
  rsc_decision d;
  memset(&d, 0, sizeof d);
  d.size = sizeof d;
  return d;
}
#define RSC_DECISION_INIT rsc_decision_init()

/* What the last observation did (size: as rsc_decision). */
typedef struct rsc_observation {
  size_t size;                    /* in: sizeof(rsc_observation) */
  int32_t robot_action_confirmed; /* 1 if the pending action's successor was reached */
  int32_t unexplained;            /* 1 if an object change neither the robot nor a human move explains voided the guarantee */
  uint32_t human_moves;           /* human moves counted in this observation */
} rsc_observation;
static inline rsc_observation rsc_observation_init(void) {
  rsc_observation o;
  memset(&o, 0, sizeof o);
  o.size = sizeof o;
  return o;
}
#define RSC_OBSERVATION_INIT rsc_observation_init()

/* Settings of γ and the safeguards (rsc::rt::ExecutiveOptions; docs/runtime.md "Settings").
 * size: as rsc_decision (get: set it before the call; set: the size of the caller's struct). */
typedef struct rsc_exec_options {
  size_t size;                     /* sizeof(rsc_exec_options) */
  double position_hysteresis;      /* m */
  double angle_hysteresis;         /* rad */
  double joint_hysteresis;         /* rad, max-norm */
  double quaternion_norm_tolerance;
  double grasp_angle_tolerance;    /* rad; INFINITY: never plan for a rotated object */
  uint32_t max_repeats;
  double grasp_position_tolerance; /* m */
  double min_object_separation;    /* m: closer objects are refused */
  double workspace_margin;         /* m: objects farther outside the places' box are refused */
  double max_height_above_support; /* m: objects higher above the highest place are refused */
  double tube_radius;              /* rad: rsc_exec_tick's tube around the motion */
  double stall_timeout;            /* s */
  double action_timeout;           /* s */
} rsc_exec_options;
static inline rsc_exec_options rsc_exec_options_init(void) {
  rsc_exec_options o;
  memset(&o, 0, sizeof o);
  o.size = sizeof o;
  return o;
}
#define RSC_EXEC_OPTIONS_INIT rsc_exec_options_init()

/* The linked library's release, e.g. "0.2.0" (compare with RSC_VERSION_STRING), and its
 * parts; the .rstrat format version it reads. */
const char* rsc_version(void);
void rsc_version_numbers(int* major, int* minor, int* patch);
uint32_t rsc_format_version(void);

/* --- errors */
int rsc_error_code(const rsc_error* err);
const char* rsc_error_message(const rsc_error* err);
void rsc_error_free(rsc_error* err);
/* Readable name of an error code / a status. Never NULL. */
const char* rsc_error_string(int code);
const char* rsc_status_string(int status);

/* --- tables. On failure the load functions return NULL and, if err != NULL, store a new
 * error in *err (free it with rsc_error_free). */
rsc_table* rsc_table_load(const char* path, rsc_error** err);
rsc_table* rsc_table_load_bytes(const void* data, size_t size, rsc_error** err);
void rsc_table_free(rsc_table* t);
const char* rsc_table_scene(const rsc_table* t);
double rsc_table_value(const rsc_table* t);   /* E_p (may be +inf) */
double rsc_table_budget(const rsc_table* t);  /* E */
int rsc_table_winning(const rsc_table* t);
uint32_t rsc_table_human_moves(const rsc_table* t); /* k */
size_t rsc_table_num_objects(const rsc_table* t);
size_t rsc_table_num_locations(const rsc_table* t);
size_t rsc_table_num_grasps(const rsc_table* t);
size_t rsc_table_num_rows(const rsc_table* t);
size_t rsc_table_dof(const rsc_table* t);
const char* rsc_table_object_name(const rsc_table* t, size_t i);   /* NULL if out of range */
const char* rsc_table_location_name(const rsc_table* t, size_t i);
const char* rsc_table_grasp_name(const rsc_table* t, size_t i);
/* Index of the object / location / grasp with this name, -1 if none (or NULL). */
int32_t rsc_table_object_index(const rsc_table* t, const char* name);
int32_t rsc_table_location_index(const rsc_table* t, const char* name);
int32_t rsc_table_grasp_index(const rsc_table* t, const char* name);
/* Witness path: number of waypoints and a pointer to waypoint w (dof doubles); 0 / NULL if out of range. */
size_t rsc_table_num_paths(const rsc_table* t);
size_t rsc_table_path_num_waypoints(const rsc_table* t, int32_t path);
const double* rsc_table_path_waypoint(const rsc_table* t, int32_t path, size_t w);
/* A row's witness paths: their number and the k-th path index (-1 if out of range). */
size_t rsc_table_row_num_paths(const rsc_table* t, size_t row);
int32_t rsc_table_row_path(const rsc_table* t, size_t row, size_t k);
/* Geometry for γ. Poses are 7 doubles x y z qx qy qz qw; functions return 0 on success and
 * RSC_ERR_INVALID_ARGUMENT if an index is out of range or a pointer NULL. */
double rsc_table_joint_tolerance(const rsc_table* t);
const double* rsc_table_home(const rsc_table* t); /* dof doubles, NULL if dof = 0 */
int rsc_table_location_pose(const rsc_table* t, size_t l, double pose[7], double* tolerance, double* angle_tolerance);
size_t rsc_table_num_else_samples(const rsc_table* t);
int rsc_table_else_sample_pose(const rsc_table* t, size_t s, double pose[7], double* tolerance);
/* The pre-grasp (= pre-place) configuration of (position, grasp) for object i: position
 * 0..L-1 a location, L+s Else sample s. dof doubles, NULL if there is none. */
const double* rsc_table_pregrasp(const rsc_table* t, uint32_t position, uint32_t grasp, uint32_t object);

/* --- executive */
rsc_exec* rsc_exec_create(const rsc_table* t, rsc_error** err);
void rsc_exec_free(rsc_exec* e);
void rsc_exec_reset(rsc_exec* e);
/* Symbolic observation: n object location codes and the ee. Returns RSC_OK or an error code
 * (and *err when err != NULL). */
int rsc_exec_observe_symbolic(rsc_exec* e, const int32_t* locs, size_t n, const rsc_ee* ee, rsc_error** err);
/* Continuous observation: n object poses (7 doubles each: x y z qx qy qz qw), dof joints,
 * the held object (-1 none) and its grasp (-1: the grasp of the robot's grab). */
int rsc_exec_observe_continuous(rsc_exec* e, const double* poses, size_t n, const double* joints, size_t dof,
                                int32_t held_object, int32_t held_grasp, rsc_error** err);
/* The next action. Returns RSC_OK (out filled), RSC_ERR_INVALID_ARGUMENT (NULL argument,
 * out->size too small) or RSC_ERR_INTERNAL (out of memory; out is not filled). */
int rsc_exec_next(rsc_exec* e, rsc_decision* out);
/* One control cycle (docs/runtime.md "The tick model"): the continuous observation (as
 * rsc_exec_observe_continuous) taken at time t (s, monotonic) and the decision into out.
 * Returns RSC_OK (also when the observation was refused: out->status says so,
 * RSC_STATUS_OBSERVATION_REFUSED, and out->reason why), RSC_ERR_INVALID_ARGUMENT (NULL, a
 * size other than the table's, out->size too small) or RSC_ERR_INTERNAL. No allocation. */
int rsc_exec_tick(rsc_exec* e, const double* poses, size_t n, const double* joints, size_t dof, int32_t held_object,
                  int32_t held_grasp, double t, rsc_decision* out);
/* rsc_exec_tick: the motion the controller executes for the action in progress when it was
 * decided RSC_STATUS_NEEDS_PLANNING (n waypoints of dof joint values, row after row: the
 * joints first, the target last). From the next tick on it is judged like a witness motion
 * (tube, progress, stall_timeout). Returns 1 if accepted, 0 if no such action is in progress,
 * n is 0, dof is not the table's or a value is not finite. No allocation up to 256 waypoints. */
int rsc_exec_set_planned_motion(rsc_exec* e, const double* waypoints, size_t n, size_t dof);
/* Why the guarantee is void ("" while it holds); valid until the next call on e. */
const char* rsc_exec_void_reason(const rsc_exec* e);
/* 1 once an observation was accepted since create / reset. */
int rsc_exec_observed(const rsc_exec* e);
/* The robot finished the last action: returns 1 if it was pending, 0 otherwise. */
int rsc_exec_action_done(rsc_exec* e);
uint32_t rsc_exec_human_moves(const rsc_exec* e);
uint32_t rsc_exec_dfa_state(const rsc_exec* e);
/* 1 once humans exceeded k or the DFA had no edge for an observed letter. */
int rsc_exec_guarantee_lost(const rsc_exec* e);
/* What the last successful observation did. RSC_OK or RSC_ERR_INVALID_ARGUMENT. */
int rsc_exec_last_observation(const rsc_exec* e, rsc_observation* out);
/* The current abstract state: n = number of objects location codes into locs, and the ee.
 * RSC_OK or RSC_ERR_INVALID_ARGUMENT (NULL, or n other than the number of objects). */
int rsc_exec_state(const rsc_exec* e, int32_t* locs, size_t n, rsc_ee* ee);
/* Readable current state, e.g. "(table_1, else | ee=home)"; valid until the next call on e. */
const char* rsc_exec_state_name(rsc_exec* e);
/* The table the executive runs (borrowed; valid while e lives, even after rsc_table_free). */
const rsc_table* rsc_exec_table(const rsc_exec* e);
/* A witness path of the executive's table (as rsc_table_path_*, through the executive). */
size_t rsc_exec_path_num_waypoints(const rsc_exec* e, int32_t path);
const double* rsc_exec_path_waypoint(const rsc_exec* e, int32_t path, size_t w);
/* Settings: get, and set (RSC_OK, or RSC_ERR_INVALID_ARGUMENT for NULL / negative / NaN). */
int rsc_exec_get_options(const rsc_exec* e, rsc_exec_options* out);
int rsc_exec_set_options(rsc_exec* e, const rsc_exec_options* in);

#ifdef __cplusplus
}
#endif
#endif /* RSC_RUNTIME_H */
