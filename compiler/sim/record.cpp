// The run record of `rsc simulate` (compiler/sim/record.hpp; docs/simulate.md "Run record").
#include "compiler/sim/record.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "compiler/sim/sim.hpp"
#include "rsc/executive.hpp"

namespace rsc {

namespace {

using Json = nlohmann::ordered_json;

/// Rounded to 1e-6 (joints in rad, positions in m): enough to replay, and small.
double r6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;  // no "-0.0"
}

Json pose_json(const Eigen::Isometry3d& t) {
  Eigen::Quaterniond q(t.rotation());
  if (q.w() < 0) q.coeffs() *= -1;  // one sign for the same rotation
  return Json{{"p", {r6(t.translation().x()), r6(t.translation().y()), r6(t.translation().z())}},
              {"q", {r6(q.x()), r6(q.y()), r6(q.z()), r6(q.w())}}};
}

Json config_json(const std::vector<double>& q) {
  Json j = Json::array();
  for (double v : q) j.push_back(r6(v));
  return j;
}

const char* event_kind(RecordedEvent::Kind k) {
  switch (k) {
    case RecordedEvent::Kind::Human: return "human";
    case RecordedEvent::Kind::Robot: return "robot";
    case RecordedEvent::Kind::Note: return "note";
  }
  return "note";
}

const char* contact_kind(CollisionChecker::Contact::Kind k) {
  switch (k) {
    case CollisionChecker::Contact::Kind::None: return "none";
    case CollisionChecker::Contact::Kind::Limits: return "joint limits";
    case CollisionChecker::Contact::Kind::Link: return "link";
    case CollisionChecker::Contact::Kind::Obstacle: return "obstacle";
    case CollisionChecker::Contact::Kind::Position: return "position";
    case CollisionChecker::Contact::Kind::Object: return "object";
  }
  return "none";
}

bool violating(const SimRun& run) {
  return std::any_of(run.issues.begin(), run.issues.end(), [](const SimIssueRecord& i) { return is_violation(i.kind); });
}

}  // namespace

void RunRecorder::start(const std::vector<double>& q, const std::vector<Eigen::Isometry3d>& frames) {
  rec_ = std::make_shared<RunRecord>();
  rec_->start_q = q;
  rec_->start_frames = frames;
  planned_.clear();
}

void RunRecorder::event(RecordedEvent::Kind kind, const std::string& text) {
  if (!rec_) return;
  RecordedEvent e;
  e.kind = kind;
  e.text = text;
  rec_->events.push_back(std::move(e));
}

void RunRecorder::human(int i, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, const std::string& from_name,
                        const std::string& to_name, double t, const std::string& during) {
  if (!rec_ || rec_->events.empty()) return;
  RecordedEvent& e = rec_->events.back();
  e.object = i;
  e.from = from;
  e.to = to;
  e.from_name = from_name;
  e.to_name = to_name;
  e.t = t;
  e.during = during;
}

void RunRecorder::motion(const std::string& action, const std::vector<std::vector<double>>& path, int held, int grasp,
                         double cost, double total, std::optional<RecordedCollision> collision) {
  if (!rec_ || rec_->events.empty()) return;
  RecordedEvent& e = rec_->events.back();
  e.action = action;
  e.path = path;
  e.held = held;
  e.grasp = grasp;
  e.cost = cost;
  e.total = total;
  e.planned = std::move(planned_);
  planned_.clear();
  e.collision = std::move(collision);
}

void RunRecorder::primitive(const std::string& action, int i, int g, const Eigen::Isometry3d& frame, double cost,
                            double total) {
  if (!rec_ || rec_->events.empty()) return;
  RecordedEvent& e = rec_->events.back();
  e.to = frame;
  e.action = action;
  e.primitive = true;
  e.held = i;
  e.grasp = g;
  e.cost = cost;
  e.total = total;
}

std::optional<RecordedCollision> RunRecorder::find_collision(CollisionChecker& checker, const double* a, const double* b,
                                                             double resolution, int segment, int held) const {
  std::vector<int> objects;  // set_objects index -> object
  for (int j = 0; j < static_cast<int>(scene_.objects.size()); ++j)
    if (j != held) objects.push_back(j);
  // The configurations motion_valid checks (a, b and every i/n between), in the robot's order.
  const std::size_t dof = world_.dof();
  double d = 0;
  for (std::size_t k = 0; k < dof; ++k) d = std::max(d, std::abs(b[k] - a[k]));
  const int n = resolution > 0 ? std::max(1, static_cast<int>(std::ceil(d / resolution))) : 1;
  std::vector<double> q(dof);
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    for (std::size_t k = 0; k < dof; ++k) q[k] = i == n ? b[k] : a[k] + t * (b[k] - a[k]);
    const CollisionChecker::Contact c = checker.first_contact(q.data());
    if (c.kind == CollisionChecker::Contact::Kind::None) continue;
    RecordedCollision rc;
    rc.segment = segment;
    rc.t = t;
    rc.q = q;
    rc.contact = c;
    rc.held = held;
    const std::string who = c.link >= 0 ? "link `" + c.link_name + "`"
                            : held >= 0 ? "the held object `" + scene_.objects[static_cast<std::size_t>(held)].name + "`"
                                        : "the held object";
    switch (c.kind) {
      case CollisionChecker::Contact::Kind::None: break;
      case CollisionChecker::Contact::Kind::Limits: rc.text = "a joint is outside its limits"; break;
      case CollisionChecker::Contact::Kind::Link: rc.text = who + " touches link `" + c.other_name + "`"; break;
      case CollisionChecker::Contact::Kind::Obstacle: rc.text = who + " touches obstacle `" + c.other_name + "`"; break;
      case CollisionChecker::Contact::Kind::Position:
        rc.text = who + " touches the object at " + world_.position_name(static_cast<std::uint32_t>(c.index));
        break;
      case CollisionChecker::Contact::Kind::Object:
        if (c.index >= 0 && static_cast<std::size_t>(c.index) < objects.size()) {
          rc.hit_object = objects[static_cast<std::size_t>(c.index)];
          rc.text = who + " touches object `" + scene_.objects[static_cast<std::size_t>(rc.hit_object)].name + "`";
        } else {
          rc.text = who + " touches an object";
        }
        break;
    }
    return rc;
  }
  return std::nullopt;
}

std::shared_ptr<RunRecord> RunRecorder::finish() {
  planned_.clear();
  return std::move(rec_);
}

bool may_be_recorded(const SimRun& run, int index) { return index == 0 || violating(run); }

std::vector<int> recorded_runs(const SimReport& rep, const SimOptions& opts) {
  std::vector<int> out;
  for (std::size_t i = 0; i < rep.runs.size() && static_cast<int>(out.size()) < opts.record_runs; ++i)
    if (rep.runs[i].record && (i == 0 || violating(rep.runs[i]))) out.push_back(static_cast<int>(i));
  return out;
}

std::string runs_json(const Scene& scene, const World& world, const rt::StrategyTable& table, const SimOptions& opts,
                      const SimReport& rep) {
  Json j;
  j["format"] = "rsc-runs/1";
  j["scene"] = scene.name;
  j["E_p"] = std::isfinite(table.value) ? Json(table.value) : Json(nullptr);
  j["k"] = table.human_moves;
  j["human"] = to_string(opts.human.kind);
  j["seed"] = opts.seed;
  j["runs_simulated"] = rep.runs.size();
  j["violations"] = rep.violations;
  j["joints"] = scene.robot.joints;
  Json objs = Json::array();
  for (const Object& o : scene.objects) objs.push_back(o.name);
  j["objects"] = objs;
  Json grasps = Json::array();
  for (const Grasp& g : scene.grasps) grasps.push_back(g.name);
  j["grasps"] = grasps;
  j["links"] = world.link_names();
  // The static obstacles the runs were simulated with (a table simulated with --scene may
  // have others than the page's): primitive shapes in full, meshes by name only.
  Json obstacles = Json::array();
  for (const Obstacle& ob : scene.world) {
    Json shape;
    const Shape& sh = ob.shape;
    switch (sh.kind) {
      case Shape::Kind::Box: shape = {{"kind", "box"}, {"size", {sh.size[0], sh.size[1], sh.size[2]}}}; break;
      case Shape::Kind::Cylinder: shape = {{"kind", "cylinder"}, {"radius", sh.radius}, {"length", sh.length}}; break;
      case Shape::Kind::Sphere: shape = {{"kind", "sphere"}, {"radius", sh.radius}}; break;
      case Shape::Kind::Capsule: shape = {{"kind", "capsule"}, {"radius", sh.radius}, {"length", sh.length}}; break;
      case Shape::Kind::Mesh: shape = {{"kind", "mesh"}}; break;
    }
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(ob.pose.xyz[0], ob.pose.xyz[1], ob.pose.xyz[2]));
    t.rotate(Eigen::Quaterniond(ob.pose.quat[3], ob.pose.quat[0], ob.pose.quat[1], ob.pose.quat[2]).normalized());
    obstacles.push_back(Json{{"name", ob.name}, {"shape", shape}, {"pose", pose_json(t)}});
  }
  j["obstacles"] = obstacles;
  if (opts.tick.rate > 0) {  // tick mode (docs/simulate.md "Tick mode"): robot events carry their cycles
    const TickOptions& to = opts.tick;
    j["tick"] = Json{{"rate", to.rate},
                     {"joint_speed", to.joint_speed},
                     {"primitive_duration", to.primitive_duration},
                     {"noise", to.noise},
                     {"joint_noise", to.joint_noise},
                     {"time_limit", to.time_limit},
                     {"samples_per_action", to.samples_per_action},
                     {"statuses", [] {
                        Json a = Json::array();
                        for (int s = 0; s <= 10; ++s) a.push_back(rt::to_string(static_cast<rt::DecisionStatus>(s)));
                        return a;
                      }()},
                     {"note", "per robot event, `ticks` holds at most samples_per_action of its cycles, evenly "
                              "subsampled (first and last kept; `ticks_total` is the count before): [tick, t, status "
                              "index into `statuses`, progress, q]"}};
  }
  Json runs = Json::array();
  for (int i : recorded_runs(rep, opts)) {
    const SimRun& run = rep.runs[static_cast<std::size_t>(i)];
    const RunRecord& rec = *run.record;
    Json r;
    r["run"] = opts.first_run + i + 1;
    r["violation"] = violating(run);
    r["completed"] = run.completed;
    r["guarantee_lost"] = run.guarantee_lost;
    r["cost"] = run.cost;
    r["human_moves"] = run.human_moves;
    r["robot_actions"] = run.robot_actions;
    if (opts.tick.rate > 0) {
      Json by = Json::array();
      for (long c : run.tick.by_status) by.push_back(c);
      r["ticks"] = run.tick.ticks;
      r["ticks_by_status"] = by;
    }
    Json issues = Json::array();
    for (const SimIssueRecord& is : run.issues)
      issues.push_back(Json{{"kind", to_string(is.kind)}, {"violation", is_violation(is.kind)}, {"detail", is.detail}});
    r["issues"] = issues;
    Json frames = Json::array();
    for (const Eigen::Isometry3d& f : rec.start_frames) frames.push_back(pose_json(f));
    r["start"] = Json{{"q", config_json(rec.start_q)}, {"objects", frames}};
    Json events = Json::array();
    for (const RecordedEvent& e : rec.events) {
      Json ej;
      ej["kind"] = event_kind(e.kind);
      ej["text"] = e.text;
      if (e.kind == RecordedEvent::Kind::Human && e.object >= 0) {
        ej["object"] = e.object;
        ej["from"] = pose_json(e.from);
        ej["to"] = pose_json(e.to);
        ej["from_name"] = e.from_name;
        ej["to_name"] = e.to_name;
        if (e.t >= 0) {  // tick mode
          ej["t"] = e.t;
          if (!e.during.empty()) ej["during"] = e.during;
        }
      }
      if (e.kind == RecordedEvent::Kind::Robot && !e.action.empty()) {
        ej["action"] = e.action;
        ej["cost"] = e.cost;
        ej["total"] = e.total;
        if (e.primitive) {
          ej["primitive"] = e.action.rfind("grab", 0) == 0 ? "grab" : "drop";
          ej["object"] = e.held;
          ej["grasp"] = e.grasp;
          if (e.action.rfind("drop", 0) == 0) ej["pose"] = pose_json(e.to);
        } else {
          Json path = Json::array();
          for (const auto& q : e.path) path.push_back(config_json(q));
          ej["path"] = path;
          ej["held"] = e.held;
          ej["grasp"] = e.grasp;
          if (!e.planned.empty()) ej["planned"] = e.planned;
        }
        if (opts.tick.rate > 0) {
          Json ticks = Json::array();
          for (const RecordedTick& tk : e.ticks)
            ticks.push_back(Json::array({tk.tick, r6(tk.t), tk.status, r6(tk.progress), config_json(tk.q)}));
          ej["ticks"] = ticks;
          ej["ticks_total"] = e.ticks_total;
        }
        if (e.collision) {
          const RecordedCollision& c = *e.collision;
          Json cj;
          cj["segment"] = c.segment;
          cj["t"] = r6(c.t);
          cj["q"] = config_json(c.q);
          cj["tcp"] = pose_json(world.fk(c.q));
          cj["link"] = c.contact.link >= 0 ? Json(c.contact.link_name) : Json(nullptr);
          cj["held_object"] = c.contact.link < 0 ? Json(c.held) : Json(nullptr);
          cj["hits"] = contact_kind(c.contact.kind);
          Json what;
          switch (c.contact.kind) {
            case CollisionChecker::Contact::Kind::None:
            case CollisionChecker::Contact::Kind::Limits: what = nullptr; break;
            case CollisionChecker::Contact::Kind::Link:
            case CollisionChecker::Contact::Kind::Obstacle: what = c.contact.other_name; break;
            case CollisionChecker::Contact::Kind::Position:
              what = world.position_name(static_cast<std::uint32_t>(c.contact.index));
              break;
            case CollisionChecker::Contact::Kind::Object:
              what = c.hit_object >= 0 ? Json(scene.objects[static_cast<std::size_t>(c.hit_object)].name) : Json(nullptr);
              break;
          }
          cj["what"] = what;
          if (c.hit_object >= 0) cj["object"] = c.hit_object;
          cj["text"] = c.text;
          ej["collision"] = cj;
        }
      }
      events.push_back(ej);
    }
    r["events"] = events;
    runs.push_back(r);
  }
  j["runs"] = runs;
  // '<' is escaped so that the document can be inlined in an HTML page as is.
  std::string text = j.dump();
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    if (ch == '<') out += "\\u003c";
    else out += ch;
  }
  out += '\n';
  return out;
}

}  // namespace rsc
