// The C API (rsc_runtime.h) over the C++ loader and executive. No exception crosses it.
#include "rsc_runtime.h"

#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "rsc/executive.hpp"

struct rsc_error {
  int code = 0;
  std::string message;
};
struct rsc_table {
  std::shared_ptr<const rsc::rt::StrategyTable> t;
};
struct rsc_exec {
  rsc_table table;  // keeps the table alive; rsc_exec_table returns it
  rsc::rt::Executive ex;
  rsc::rt::ContinuousObs obs;  // reused: a steady-state observation allocates nothing
  std::string state_name;
};

namespace {

void set_error(rsc_error** err, int code, std::string msg) noexcept {
  if (!err) return;
  try {
    *err = new rsc_error{code, std::move(msg)};
  } catch (...) {
    *err = nullptr;
  }
}

/// set_error, then `code`: the return of a failed C API call.
int fail(rsc_error** err, int code, std::string msg) noexcept {
  set_error(err, code, std::move(msg));
  return code;
}

/// set_error, then nullptr: the return of a failed C API call that returns a pointer.
std::nullptr_t no_result(rsc_error** err, int code, std::string msg) noexcept {
  set_error(err, code, std::move(msg));
  return nullptr;
}

/// RSC_OK, or RSC_ERR_BAD_OBSERVATION with the executive's reason.
int observed(const rsc::rt::ObserveResult& r, rsc_error** err) {
  return r.ok ? RSC_OK : fail(err, RSC_ERR_BAD_OBSERVATION, r.error);
}

rsc_table* load(rsc::rt::LoadResult&& r, rsc_error** err) noexcept {
  try {
    if (!r.ok()) {
      return no_result(err, static_cast<int>(r.error), r.message);
    }
    auto* t = new rsc_table{std::make_shared<const rsc::rt::StrategyTable>(std::move(r.table))};
    return t;
  } catch (...) {
    return no_result(err, RSC_ERR_INTERNAL, "out of memory");
  }
}

const char* name_at(const std::vector<std::string>& v, size_t i) { return i < v.size() ? v[i].c_str() : nullptr; }

// Structs that grow carry their size first: the caller's (sizeof in its header). The
// smallest accepted is this release's (the first with a size field); a later release copies
// only the fields that fit the caller's size.
template <class T>
bool size_ok(const T* p) {
  return p && p->size >= sizeof(T);
}

void fill(const rsc::rt::Decision& d, rsc_decision* out) {
  rsc_decision o{};
  o.size = out->size;
  o.status = static_cast<int32_t>(d.status);
  o.guaranteed = d.guaranteed ? 1 : 0;
  o.action_kind = static_cast<int32_t>(d.action.kind);
  o.object = d.action.object;
  o.grasp = d.action.grasp;
  o.location = d.action.location;
  o.row = d.row;
  o.path = d.path;
  o.cost = d.cost;
  o.value = d.value;
  o.human_moves = d.human_moves;
  o.q = d.q;
  o.name = d.name.c_str();
  o.reason = d.reason.c_str();
  o.num_waypoints = d.motion.size();
  o.plan_kind = static_cast<int32_t>(d.plan.kind);
  for (int k = 0; k < 3; ++k) o.plan_pose[k] = d.plan.pose.xyz[static_cast<size_t>(k)];
  for (int k = 0; k < 4; ++k) o.plan_pose[3 + k] = d.plan.pose.quat[static_cast<size_t>(k)];
  o.start_gap = d.plan.start_gap;
  o.plan_target = d.plan.target.empty() ? nullptr : d.plan.target.data();
  o.confirmed = d.confirmed ? 1 : 0;
  o.new_human_moves = d.new_human_moves;
  o.guarantee_voided = d.guarantee_voided ? 1 : 0;
  o.progress = d.progress;
  o.elapsed = d.elapsed;
  o.tube_distance = d.tube_distance;
  std::memcpy(out, &o, sizeof o < out->size ? sizeof o : out->size);
}

int32_t index_or_none(int i) { return static_cast<int32_t>(i); }

}  // namespace

extern "C" {

int rsc_error_code(const rsc_error* err) { return err ? err->code : RSC_ERR_INVALID_ARGUMENT; }
const char* rsc_error_message(const rsc_error* err) { return err ? err->message.c_str() : "no error object"; }
void rsc_error_free(rsc_error* err) { delete err; }

const char* rsc_error_string(int code) {
  if (code >= 0 && code <= static_cast<int>(rsc::rt::LoadError::BadRow))
    return rsc::rt::to_string(static_cast<rsc::rt::LoadError>(code));
  switch (code) {
    case RSC_ERR_INVALID_ARGUMENT: return "invalid argument";
    case RSC_ERR_BAD_OBSERVATION: return "bad observation";
    case RSC_ERR_INTERNAL: return "internal error";
    default: return "unknown error";
  }
}

const char* rsc_status_string(int status) {
  if (status >= 0 && status <= static_cast<int>(rsc::rt::DecisionStatus::ObservationRefused))
    return rsc::rt::to_string(static_cast<rsc::rt::DecisionStatus>(status));
  return "unknown status";
}

const char* rsc_version(void) { return rsc::rt::runtime_version(); }
void rsc_version_numbers(int* major, int* minor, int* patch) {
  int v[3] = {0, 0, 0};
  std::sscanf(rsc::rt::runtime_version(), "%d.%d.%d", &v[0], &v[1], &v[2]);
  if (major) *major = v[0];
  if (minor) *minor = v[1];
  if (patch) *patch = v[2];
}
uint32_t rsc_format_version(void) { return rsc::rt::kFormatVersion; }

rsc_table* rsc_table_load(const char* path, rsc_error** err) {
  if (err) *err = nullptr;
  if (!path) {
    return no_result(err, RSC_ERR_INVALID_ARGUMENT, "path is NULL");
  }
  try {
    return load(rsc::rt::load_table_file(path), err);
  } catch (...) {
    return no_result(err, RSC_ERR_INTERNAL, "out of memory");
  }
}

rsc_table* rsc_table_load_bytes(const void* data, size_t size, rsc_error** err) {
  if (err) *err = nullptr;
  if (!data && size > 0) {
    return no_result(err, RSC_ERR_INVALID_ARGUMENT, "data is NULL");
  }
  try {
    return load(rsc::rt::load_table(std::string_view(static_cast<const char*>(data), data ? size : 0)), err);
  } catch (...) {
    return no_result(err, RSC_ERR_INTERNAL, "out of memory");
  }
}

void rsc_table_free(rsc_table* t) { delete t; }
const char* rsc_table_scene(const rsc_table* t) { return t ? t->t->scene.c_str() : nullptr; }
double rsc_table_value(const rsc_table* t) { return t ? t->t->value : 0.0; }
double rsc_table_budget(const rsc_table* t) { return t ? t->t->budget : 0.0; }
int rsc_table_winning(const rsc_table* t) { return t && t->t->winning ? 1 : 0; }
uint32_t rsc_table_human_moves(const rsc_table* t) { return t ? t->t->human_moves : 0; }
size_t rsc_table_num_objects(const rsc_table* t) { return t ? t->t->objects.size() : 0; }
size_t rsc_table_num_locations(const rsc_table* t) { return t ? t->t->locations.size() : 0; }
size_t rsc_table_num_grasps(const rsc_table* t) { return t ? t->t->grasps.size() : 0; }
size_t rsc_table_num_rows(const rsc_table* t) { return t ? t->t->rows.size() : 0; }
size_t rsc_table_dof(const rsc_table* t) { return t ? t->t->dof : 0; }
const char* rsc_table_object_name(const rsc_table* t, size_t i) { return t ? name_at(t->t->objects, i) : nullptr; }
const char* rsc_table_location_name(const rsc_table* t, size_t i) { return t ? name_at(t->t->locations, i) : nullptr; }
const char* rsc_table_grasp_name(const rsc_table* t, size_t i) { return t ? name_at(t->t->grasps, i) : nullptr; }
int32_t rsc_table_object_index(const rsc_table* t, const char* name) {
  return t && name ? index_or_none(rsc::rt::find_object(*t->t, name)) : -1;
}
int32_t rsc_table_location_index(const rsc_table* t, const char* name) {
  return t && name ? index_or_none(rsc::rt::find_location(*t->t, name)) : -1;
}
int32_t rsc_table_grasp_index(const rsc_table* t, const char* name) {
  return t && name ? index_or_none(rsc::rt::find_grasp(*t->t, name)) : -1;
}

size_t rsc_table_num_paths(const rsc_table* t) { return t ? t->t->paths.size() : 0; }
size_t rsc_table_row_num_paths(const rsc_table* t, size_t row) {
  return t && row < t->t->rows.size() ? t->t->rows[row].paths.size() : 0;
}
int32_t rsc_table_row_path(const rsc_table* t, size_t row, size_t k) {
  if (!t || row >= t->t->rows.size() || k >= t->t->rows[row].paths.size()) return -1;
  return static_cast<int32_t>(t->t->rows[row].paths[k]);
}
double rsc_table_joint_tolerance(const rsc_table* t) { return t ? t->t->joint_tolerance : 0.0; }
const double* rsc_table_home(const rsc_table* t) { return t && t->t->dof > 0 ? t->t->home.data() : nullptr; }
static void put_pose(const rsc::rt::PlaceGeom& g, double pose[7]) {
  for (int k = 0; k < 3; ++k) pose[k] = g.xyz[static_cast<size_t>(k)];
  for (int k = 0; k < 4; ++k) pose[3 + k] = g.quat[static_cast<size_t>(k)];
}
int rsc_table_location_pose(const rsc_table* t, size_t l, double pose[7], double* tolerance, double* angle_tolerance) {
  if (!t || !pose || l >= t->t->location_geom.size()) return RSC_ERR_INVALID_ARGUMENT;
  const auto& g = t->t->location_geom[l];
  put_pose(g, pose);
  if (tolerance) *tolerance = g.tolerance;
  if (angle_tolerance) *angle_tolerance = g.angle_tolerance;
  return RSC_OK;
}
size_t rsc_table_num_else_samples(const rsc_table* t) { return t ? t->t->else_samples.size() : 0; }
int rsc_table_else_sample_pose(const rsc_table* t, size_t s, double pose[7], double* tolerance) {
  if (!t || !pose || s >= t->t->else_samples.size()) return RSC_ERR_INVALID_ARGUMENT;
  put_pose(t->t->else_samples[s], pose);
  if (tolerance) *tolerance = t->t->else_samples[s].tolerance;
  return RSC_OK;
}
const double* rsc_table_pregrasp(const rsc_table* t, uint32_t position, uint32_t grasp, uint32_t object) {
  if (!t) return nullptr;
  const double* any = nullptr;
  for (const auto& c : t->t->grasp_configs) {
    if (c.position != position || c.grasp != grasp || c.q.empty()) continue;
    if (c.object == object) return c.q.data();
    if (c.object == rsc::rt::kAnyObject) any = c.q.data();
  }
  return any;
}

size_t rsc_table_path_num_waypoints(const rsc_table* t, int32_t path) {
  if (!t || path < 0 || static_cast<size_t>(path) >= t->t->paths.size()) return 0;
  return t->t->paths[static_cast<size_t>(path)].waypoints.size();
}
const double* rsc_table_path_waypoint(const rsc_table* t, int32_t path, size_t w) {
  if (!t || path < 0 || static_cast<size_t>(path) >= t->t->paths.size()) return nullptr;
  const auto& wp = t->t->paths[static_cast<size_t>(path)].waypoints;
  return w < wp.size() ? wp[w].data() : nullptr;
}

rsc_exec* rsc_exec_create(const rsc_table* t, rsc_error** err) {
  if (err) *err = nullptr;
  if (!t) {
    return no_result(err, RSC_ERR_INVALID_ARGUMENT, "table is NULL");
  }
  try {
    auto* e = new rsc_exec{rsc_table{t->t}, rsc::rt::Executive(t->t), {}, {}};
    e->obs.objects.resize(t->t->objects.size());  // sized once: no call allocates
    e->obs.joints.reserve(t->t->dof);
    return e;
  } catch (const std::invalid_argument& e) {
    return no_result(err, RSC_ERR_INVALID_ARGUMENT, e.what());
  } catch (...) {
    return no_result(err, RSC_ERR_INTERNAL, "out of memory");
  }
}

void rsc_exec_free(rsc_exec* e) { delete e; }
void rsc_exec_reset(rsc_exec* e) {
  if (e) e->ex.reset();
}

int rsc_exec_observe_symbolic(rsc_exec* e, const int32_t* locs, size_t n, const rsc_ee* ee, rsc_error** err) {
  if (err) *err = nullptr;
  if (!e || !ee || (!locs && n > 0)) {
    return fail(err, RSC_ERR_INVALID_ARGUMENT, "NULL argument");
  }
  if (ee->kind < 0 || ee->kind > RSC_EE_HOVER) {
    return fail(err, RSC_ERR_BAD_OBSERVATION, "ee kind out of range");
  }
  if (n != e->ex.table().objects.size()) {
    return fail(err, RSC_ERR_INVALID_ARGUMENT, "expected " + std::to_string(e->ex.table().objects.size()) +
                                                   " object locations, got " + std::to_string(n));
  }
  try {
    std::vector<int> v(locs, locs + n);
    rsc::rt::EeObs o{static_cast<rsc::rt::EeKind>(ee->kind), ee->object, ee->grasp, ee->location};
    const rsc::rt::ObserveResult& r = e->ex.observe_symbolic(v, o);
    return observed(r, err);
  } catch (...) {
    return fail(err, RSC_ERR_INTERNAL, "out of memory");
  }
}

int rsc_exec_observe_continuous(rsc_exec* e, const double* poses, size_t n, const double* joints, size_t dof,
                                int32_t held_object, int32_t held_grasp, rsc_error** err) {
  if (err) *err = nullptr;
  if (!e || (!poses && n > 0) || (!joints && dof > 0)) {
    return fail(err, RSC_ERR_INVALID_ARGUMENT, "NULL argument");
  }
  const rsc::rt::StrategyTable& tab = e->ex.table();
  if (n != tab.objects.size() || dof != tab.dof) {
    return fail(err, RSC_ERR_INVALID_ARGUMENT, "expected " + std::to_string(tab.objects.size()) + " poses and " +
                                                   std::to_string(tab.dof) + " joints, got " + std::to_string(n) +
                                                   " and " + std::to_string(dof));
  }
  try {
    rsc::rt::ContinuousObs& obs = e->obs;
    obs.objects.resize(n);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) obs.objects[i].xyz[k] = poses[7 * i + k];
      for (int k = 0; k < 4; ++k) obs.objects[i].quat[k] = poses[7 * i + 3 + k];
    }
    obs.joints.assign(joints, joints + dof);
    obs.held_object = held_object;
    obs.held_grasp = held_grasp;
    const rsc::rt::ObserveResult& r = e->ex.observe_continuous(obs);
    return observed(r, err);
  } catch (...) {
    return fail(err, RSC_ERR_INTERNAL, "out of memory");
  }
}

int rsc_exec_next(rsc_exec* e, rsc_decision* out) {
  if (!e || !size_ok(out)) return RSC_ERR_INVALID_ARGUMENT;
  try {
    fill(e->ex.next(), out);
    return RSC_OK;
  } catch (...) {
    return RSC_ERR_INTERNAL;
  }
}

int rsc_exec_tick(rsc_exec* e, const double* poses, size_t n, const double* joints, size_t dof, int32_t held_object,
                  int32_t held_grasp, double t, rsc_decision* out) {
  if (!e || !size_ok(out) || (!poses && n > 0) || (!joints && dof > 0)) return RSC_ERR_INVALID_ARGUMENT;
  const rsc::rt::StrategyTable& tab = e->ex.table();
  if (n != tab.objects.size() || dof != tab.dof) return RSC_ERR_INVALID_ARGUMENT;
  try {
    rsc::rt::ContinuousObs& obs = e->obs;
    obs.objects.resize(n);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) obs.objects[i].xyz[k] = poses[7 * i + k];
      for (int k = 0; k < 4; ++k) obs.objects[i].quat[k] = poses[7 * i + 3 + k];
    }
    obs.joints.assign(joints, joints + dof);
    obs.held_object = held_object;
    obs.held_grasp = held_grasp;
    fill(e->ex.tick(obs, t), out);
    return RSC_OK;
  } catch (...) {
    return RSC_ERR_INTERNAL;
  }
}

int rsc_exec_set_planned_motion(rsc_exec* e, const double* waypoints, size_t n, size_t dof) {
  if (!e) return 0;
  try {
    return e->ex.set_planned_motion(waypoints, n, dof) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

const char* rsc_exec_void_reason(const rsc_exec* e) { return e ? e->ex.void_reason().c_str() : ""; }
int rsc_exec_observed(const rsc_exec* e) { return e && e->ex.observed() ? 1 : 0; }

int rsc_exec_action_done(rsc_exec* e) {
  if (!e) return 0;
  try {
    return e->ex.action_done() ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

uint32_t rsc_exec_human_moves(const rsc_exec* e) { return e ? e->ex.human_moves() : 0; }
uint32_t rsc_exec_dfa_state(const rsc_exec* e) { return e ? e->ex.dfa_state() : 0; }
int rsc_exec_guarantee_lost(const rsc_exec* e) { return e && e->ex.guarantee_lost() ? 1 : 0; }

int rsc_exec_last_observation(const rsc_exec* e, rsc_observation* out) {
  if (!e || !size_ok(out)) return RSC_ERR_INVALID_ARGUMENT;
  const rsc::rt::ObserveResult& r = e->ex.last_observation();
  out->robot_action_confirmed = r.ok && r.robot_action_confirmed ? 1 : 0;
  out->unexplained = r.ok && r.unexplained ? 1 : 0;
  out->human_moves = r.ok ? r.human_moves : 0;
  return RSC_OK;
}

int rsc_exec_state(const rsc_exec* e, int32_t* locs, size_t n, rsc_ee* ee) {
  if (!e || !ee || (!locs && n > 0) || n != e->ex.state().loc.size()) return RSC_ERR_INVALID_ARGUMENT;
  const rsc::rt::AbstractState& v = e->ex.state();
  for (size_t i = 0; i < n; ++i) locs[i] = static_cast<int32_t>(v.loc[i]);
  ee->kind = static_cast<int32_t>(v.ee.kind);
  ee->object = v.ee.object;
  ee->grasp = v.ee.grasp;
  ee->location = v.ee.location;
  return RSC_OK;
}

const char* rsc_exec_state_name(rsc_exec* e) {
  if (!e) return "";
  try {
    e->state_name = rsc::rt::state_name(e->ex.table(), e->ex.state());
    return e->state_name.c_str();
  } catch (...) {
    return "";
  }
}

const rsc_table* rsc_exec_table(const rsc_exec* e) { return e ? &e->table : nullptr; }
size_t rsc_exec_path_num_waypoints(const rsc_exec* e, int32_t path) {
  return e ? rsc_table_path_num_waypoints(&e->table, path) : 0;
}
const double* rsc_exec_path_waypoint(const rsc_exec* e, int32_t path, size_t w) {
  return e ? rsc_table_path_waypoint(&e->table, path, w) : nullptr;
}

int rsc_exec_get_options(const rsc_exec* e, rsc_exec_options* out) {
  if (!e || !size_ok(out)) return RSC_ERR_INVALID_ARGUMENT;
  const rsc::rt::ExecutiveOptions& o = e->ex.options();
  rsc_exec_options c{};
  c.size = out->size;
  c.position_hysteresis = o.position_hysteresis;
  c.angle_hysteresis = o.angle_hysteresis;
  c.joint_hysteresis = o.joint_hysteresis;
  c.quaternion_norm_tolerance = o.quaternion_norm_tolerance;
  c.grasp_angle_tolerance = o.grasp_angle_tolerance;
  c.max_repeats = o.max_repeats;
  c.grasp_position_tolerance = o.grasp_position_tolerance;
  c.min_object_separation = o.min_object_separation;
  c.workspace_margin = o.workspace_margin;
  c.max_height_above_support = o.max_height_above_support;
  c.tube_radius = o.tube_radius;
  c.stall_timeout = o.stall_timeout;
  c.action_timeout = o.action_timeout;
  std::memcpy(out, &c, sizeof c < out->size ? sizeof c : out->size);
  return RSC_OK;
}

int rsc_exec_set_options(rsc_exec* e, const rsc_exec_options* in) {
  if (!e || !size_ok(in)) return RSC_ERR_INVALID_ARGUMENT;
  rsc::rt::ExecutiveOptions o;
  o.position_hysteresis = in->position_hysteresis;
  o.angle_hysteresis = in->angle_hysteresis;
  o.joint_hysteresis = in->joint_hysteresis;
  o.quaternion_norm_tolerance = in->quaternion_norm_tolerance;
  o.grasp_angle_tolerance = in->grasp_angle_tolerance;
  o.max_repeats = in->max_repeats;
  o.grasp_position_tolerance = in->grasp_position_tolerance;
  o.min_object_separation = in->min_object_separation;
  o.workspace_margin = in->workspace_margin;
  o.max_height_above_support = in->max_height_above_support;
  o.tube_radius = in->tube_radius;
  o.stall_timeout = in->stall_timeout;
  o.action_timeout = in->action_timeout;
  return e->ex.set_options(o) ? RSC_OK : RSC_ERR_INVALID_ARGUMENT;
}

}  // extern "C"
