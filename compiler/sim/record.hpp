// The run record of `rsc simulate` (NAME.runs.json, format rsc-runs/1; docs/simulate.md
// "Run record"): for a few runs, every event in enough detail to replay it in 3D
// (`rsc view --runs`, docs/viewer.md) — the human's moves with the object's poses before and
// after, the robot's actions with the joint waypoints actually followed, the held object and
// grasp and the executed cost, and for a colliding segment where the collision was found and
// which robot link (or the held object) touches what.
//
// Consumes: the Scene and World of a simulation and the events its Runner reports (sim.cpp
// calls a RunRecorder from a few places). Produces: RunRecord per run, and the JSON of the
// selected runs. Never prints; deterministic (numbers rounded to 1e-6, runs in index order).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "compiler/world/world.hpp"
#include "lang/scene.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {

struct SimOptions;
struct SimReport;
struct SimRun;

/// Where an executed segment collides (the first colliding configuration in the order the
/// robot moves, at the planner's resolution).
struct RecordedCollision {
  int segment = 0;            ///< 0-based index of the segment (waypoint `segment` → `segment + 1`)
  double t = 0;               ///< fraction of that segment where it collides
  std::vector<double> q;      ///< the colliding configuration
  CollisionChecker::Contact contact;  ///< who touches what (robot link or held object)
  int held = -1;              ///< the held object (when contact.link < 0 it is what collides)
  int hit_object = -1;        ///< Contact::Kind::Object: the scene object touched
  std::string text;           ///< "link `wrist_3_link` touches object `b`"
};

/// Tick mode: one control cycle of an action (subsampled: docs/simulate.md "Tick mode").
struct RecordedTick {
  long tick = 0;           ///< cycle index in the run (0-based)
  double t = 0;            ///< s
  int status = 0;          ///< rt::DecisionStatus value
  double progress = 0;     ///< Decision::progress
  std::vector<double> q;   ///< the arm's (true) joints at that cycle
};

/// One event of a run (one per SimEvent of the play, in order), with what a replay needs.
struct RecordedEvent {
  enum class Kind : std::uint8_t { Human, Robot, Note };
  Kind kind = Kind::Note;
  std::string text;  ///< the play's line
  // Human: object `object` moved from `from` to `to` (object frames).
  int object = -1;
  Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
  std::string from_name, to_name;
  double t = -1;       ///< tick mode: the simulated time of the move (s), else -1
  std::string during;  ///< tick mode: the robot action in progress then ("" at rest)
  // Robot: the action; motions carry their waypoints, primitives the object and grasp.
  std::string action;
  std::vector<std::vector<double>> path;  ///< transit/transfer: joint waypoints followed
  int held = -1, grasp = -1;              ///< during a motion the held object and grasp; grab/drop: object and grasp
  bool primitive = false;                 ///< grab or drop (no path)
  double cost = 0, total = 0;             ///< executed cost of the action, and of the run so far
  std::string planned;                    ///< run-time planned: the reason, else empty
  std::optional<RecordedCollision> collision;
  std::vector<RecordedTick> ticks;        ///< tick mode: the action's cycles (subsampled)
  long ticks_total = 0;                   ///< tick mode: the action's cycles before subsampling
};

/// Everything a replay needs of one run: the start, then the events.
struct RunRecord {
  std::vector<double> start_q;
  std::vector<Eigen::Isometry3d> start_frames;  ///< object frames at the start
  std::vector<RecordedEvent> events;
};

/// Collects one run's record. The Runner calls event() for every play line and the other
/// calls to add detail to the line just added.
class RunRecorder {
 public:
  RunRecorder(const Scene& scene, const World& world) : scene_(scene), world_(world) {}
  void start(const std::vector<double>& q, const std::vector<Eigen::Isometry3d>& frames);
  void event(RecordedEvent::Kind kind, const std::string& text);
  /// The last event is the human move of object i from frame `from` to `to`.
  void human(int i, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, const std::string& from_name,
             const std::string& to_name, double t = -1, const std::string& during = {});
  /// The next motion was planned at run time for `reason`.
  void planned(const std::string& reason) { planned_ = reason; }
  /// The last event is the motion `action` along `path` (held object and grasp, or -1).
  void motion(const std::string& action, const std::vector<std::vector<double>>& path, int held, int grasp, double cost,
              double total, std::optional<RecordedCollision> collision);
  /// The last event is grab/drop `action` of object i with grasp g; `frame` is the object's
  /// frame after a drop.
  void primitive(const std::string& action, int i, int g, const Eigen::Isometry3d& frame, double cost, double total);
  /// Tick mode: the last event's cycles (`total` before subsampling).
  void ticks(std::vector<RecordedTick> samples, long total) {
    if (!rec_ || rec_->events.empty()) return;
    rec_->events.back().ticks = std::move(samples);
    rec_->events.back().ticks_total = total;
  }
  /// The first colliding configuration of segment `segment` (a → b) at `resolution` and
  /// its contact, with `checker` set up as the simulation checks a motion: set_objects with
  /// every object but the held one, in index order, and the held object attached; nullopt
  /// if none is found.
  [[nodiscard]] std::optional<RecordedCollision> find_collision(CollisionChecker& checker, const double* a,
                                                                const double* b, double resolution, int segment,
                                                                int held) const;
  /// The record collected since start().
  std::shared_ptr<RunRecord> finish();

 private:
  const Scene& scene_;
  const World& world_;
  std::shared_ptr<RunRecord> rec_;
  std::string planned_;
};

/// Run `index` is one the record may hold (run 1, or a violating run): its record is kept
/// until the report is written.
[[nodiscard]] bool may_be_recorded(const SimRun& run, int index);

/// The runs to record of a report: run 1 and the violating runs, in index order, at most
/// `opts.record_runs` in all (0: none).
[[nodiscard]] std::vector<int> recorded_runs(const SimReport& rep, const SimOptions& opts);

/// The rsc-runs/1 JSON document of the recorded runs (docs/simulate.md "Run record").
[[nodiscard]] std::string runs_json(const Scene& scene, const World& world, const rt::StrategyTable& table,
                                    const SimOptions& opts, const SimReport& rep);

}  // namespace rsc
