/* C API of the rsc runtime (docs/runtime.md): load a .rstrat strategy table and run its
 * executive. Opaque handles; every function is noexcept (no C++ exception crosses this
 * boundary); errors are returned as codes plus an rsc_error object with a message.
 * Object locations use the LocCode encoding: 0..L-1 a location, L = ELSE, L+1+g = in the
 * hand with grasp g. */
#ifndef RSC_RUNTIME_H
#define RSC_RUNTIME_H

#include <stddef.h>
#include <stdint.h>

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
  RSC_ERR_INVALID_ARGUMENT = 100, /* NULL handle, wrong array size, ... */
  RSC_ERR_BAD_OBSERVATION = 101,  /* an observation the executive refused */
  RSC_ERR_INTERNAL = 102          /* out of memory or another internal failure */
};

/* Decision status (same values as rsc::rt::DecisionStatus). */
enum { RSC_STATUS_OK = 0, RSC_STATUS_DONE = 1, RSC_STATUS_NOT_GUARANTEED = 2, RSC_STATUS_NO_ACTION = 3 };
/* Action kinds (same values as rsc::rt::ActionKind). */
enum { RSC_ACTION_TRANSIT = 0, RSC_ACTION_GRAB = 1, RSC_ACTION_TRANSFER = 2, RSC_ACTION_DROP = 3 };
/* End-effector kinds (same values as rsc::rt::EeKind). */
enum { RSC_EE_HOME = 0, RSC_EE_AT = 1, RSC_EE_ELSE = 2, RSC_EE_LOCATION = 3 };

/* Symbolic end-effector: kind, and object+grasp (AT) or location (LOCATION). */
typedef struct rsc_ee {
  int32_t kind;
  uint32_t object;
  uint32_t grasp;
  uint32_t location;
} rsc_ee;

/* The executive's answer. `name` and `reason` stay valid until the next rsc_exec_next or
 * rsc_exec_free on the same executive. The witness path is read with rsc_table_path_*. */
typedef struct rsc_decision {
  int32_t status;        /* RSC_STATUS_* */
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
} rsc_decision;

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
/* Witness path: number of waypoints and a pointer to waypoint w (dof doubles); 0 / NULL if out of range. */
size_t rsc_table_path_num_waypoints(const rsc_table* t, int32_t path);
const double* rsc_table_path_waypoint(const rsc_table* t, int32_t path, size_t w);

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
/* The next action. Returns RSC_OK (out filled) or RSC_ERR_INVALID_ARGUMENT. */
int rsc_exec_next(rsc_exec* e, rsc_decision* out);
/* The robot finished the last action: returns 1 if it was pending, 0 otherwise. */
int rsc_exec_action_done(rsc_exec* e);
uint32_t rsc_exec_human_moves(const rsc_exec* e);
uint32_t rsc_exec_dfa_state(const rsc_exec* e);

#ifdef __cplusplus
}
#endif
#endif /* RSC_RUNTIME_H */
