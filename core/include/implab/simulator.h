// The closed loop of the paper, wired in one place, stepped at a fixed step h.
//
//            Pd, ṗd, p̈d                Pr, ṗr, p̈r            θd, θ̇d, θ̈d           u
//  Trajectory ──────────► Impedance ──────────► Inverse ──────────► Computed ─────► Plant ──┐
//                          filter  ▲            kinematics            torque  ▲    (RK4 or  │ θ, θ̇
//                                  │ f (sensed)                               │    Box2D)   │
//                                  └──────────── Environment (wall, ◄─────────┴─────────────┘
//                                                perturbation) at X(θ), Ẋ
//
// Step k, in MODEL.md's order: sense θ, θ̇, f_k at t_k; ë_k from the filter; Pr, ṗr, p̈r; IK; u_k.
// Then the plant advances over [t_k, t_k + h] with u_k held (the environment force evaluated at
// each integrator stage); then the filter's semi-implicit Euler update. The snapshot always
// describes the current state together with the control computed from it, so the last one is
// complete too.
//
// Every parameter can change between two steps (setScenario); nothing else is reset. The gains and
// the wall travel to a new value under the scenario's live policy (live_policy.h, live_ramp.h):
// scenario() is what was set (the targets), applied() the values in force at this step. A state
// that turns non-finite or runaway stops the run with status kDiverged and a message saying when
// and why.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "implab/analytic_plant.h"
#include "implab/energy.h"
#include "implab/force_probe.h"
#include "implab/live_ramp.h"
#include "implab/scenario.h"

namespace implab {

struct Snapshot {
  long step = 0;  // k
  double t = 0.0;  // t_k = k·h [s], the double nearest to it in h's decimals (5.01, not 5.0100…01)
  JointState joints;                                // θ [rad], θ̇ [rad/s]
  Eigen::Vector2d x = Eigen::Vector2d::Zero();      // end effector X [m]
  Eigen::Vector2d xd = Eigen::Vector2d::Zero();     // Ẋ [m/s]
  Eigen::Vector2d elbow = Eigen::Vector2d::Zero();  // link-1 tip [m]
  Eigen::Vector2d pd = Eigen::Vector2d::Zero();     // desired Pd [m]
  Eigen::Vector2d vd = Eigen::Vector2d::Zero();     // desired ṗd [m/s]
  Eigen::Vector2d pr = Eigen::Vector2d::Zero();  // modified Pr = Pd − e, before the reach clamp [m]
  Eigen::Vector2d e = Eigen::Vector2d::Zero();  // impedance filter e [m]
  Eigen::Vector2d f = Eigen::Vector2d::Zero();  // sensed force of the arm on its surroundings [N]
  Eigen::Vector2d f_wall = Eigen::Vector2d::Zero();  // the wall's part of f [N]
  Eigen::Vector2d u = Eigen::Vector2d::Zero();       // joint torques u_k [N·m]
  Eigen::Vector2d q_ref = Eigen::Vector2d::Zero();   // θd [rad]
  double penetration = 0.0;                          // δ [m] (negative: distance to the face)
  bool contact = false;
  bool out_of_reach = false;              // Pr was clamped onto the reach limits
  double kinetic = 0.0, potential = 0.0;  // [J]
  EnergyFigures energy;                   // balance, dissipation, passivity flag (energy.h)
};

enum class SimStatus { kRunning, kDiverged };

// Beyond these the state is not a physical arm any more: a run stops before NaN spreads.
// The time of step k: the double nearest k·h written in h's own decimals (50100 steps of 1e-4 s
// are 5.01 s, not 5.010000000000001). stepDecimals(h) is the number of decimals of h in its
// shortest form (1e-4 → 4), −1 when too many for an exact grid; onDecimalGrid(t, d) rounds t to d
// decimals (t itself for d < 0). The Simulator and the batch engine both time steps this way.
int stepDecimals(double h);
double onDecimalGrid(double t, int decimals);

constexpr double kMaxJointSpeed = 1e4;    // |θ̇| [rad/s]
constexpr double kMaxFilterOffset = 1e3;  // |e| [m]

// Whether the state is finite and within the limits above: the test divergenceMessage makes, inline
// for the step's usual case, where it passes (a NaN fails each comparison).
inline bool withinDivergenceLimits(const JointState& joints, const Eigen::Vector2d& e,
                                   const Eigen::Vector2d& u, const Eigen::Vector2d& f) {
  const auto below = [](const Eigen::Vector2d& v, double limit) {
    return std::abs(v(0)) <= limit && std::abs(v(1)) <= limit;
  };
  constexpr double kFinite = std::numeric_limits<double>::max();
  return below(joints.q, kFinite) && below(joints.qd, kMaxJointSpeed) &&
         below(e, kMaxFilterOffset) && below(u, kFinite) && below(f, kFinite);
}

// The message a run stops with when the state at t (θ, θ̇, the filter's e, the torque u and the
// sensed force f) is no longer finite or has run away; empty when the state is fine. The one text
// of a divergence, used by the Simulator and by the batch engine.
std::string divergenceMessage(double t, const JointState& joints, const Eigen::Vector2d& e,
                              const Eigen::Vector2d& u, const Eigen::Vector2d& f);

// The simulator's full state, for the timeline's keyframes: everything step() reads. Restoring it
// and stepping gives bit for bit what the saved simulator gave, for the analytic plant (exact).
// A Box2D plant is rebuilt from θ, θ̇ read back in float, without its warm-starting impulses:
// such a state is marked not exact, and the timeline re-simulates from an exact one instead.
struct SimState {
  std::shared_ptr<const Scenario> scenario;  // shared by the states saved while it ran
  Perturbation perturbation;
  JointState joints;      // the plant's θ [rad], θ̇ [rad/s]
  ImpedanceState filter;  // e [m], ė [m/s]
  EnergyAccount energy;   // the running energy integrals and the passivity window
  ForceProbe probe;       // a measurement's probe force
  LiveRamps ramps;        // the live policy's ramps in progress (applied values follow from them)
  int t_decimals = 0;     // h's decimals: the time grid of t_k
  long k = 0, k_anchor = 0;
  double t_anchor = 0.0;  // [s]
  SimStatus status = SimStatus::kRunning;
  std::string message;
  bool exact = true;     // restoring it reproduces the saved run bit for bit
  size_t bytes() const;  // inline size and message, for the history's memory budget
  static size_t scenarioBytes(const Scenario& sc);
};

class Simulator {
 public:
  // Validates (throws ScenarioError) and starts at the scenario's initial state, t = 0.
  explicit Simulator(const Scenario& sc);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Live change between two steps: validates first and throws, changing nothing, if invalid.
  // The state, time and filter state are kept (a plant change carries θ, θ̇ over).
  void setScenario(const Scenario& sc);
  const Scenario& scenario() const { return sc_; }
  // The parameters in force at this step: scenario() with the ramped gains and wall values where
  // a live change under slew or filter has not arrived yet (equal to scenario() under instant).
  const Scenario& applied() const { return applied_; }
  // Changes whenever applied() may have (a change, a ramp's step, a reset, a restore): a view
  // that draws the values in force compares it instead of the scenarios.
  long appliedRevision() const { return applied_revision_; }
  bool ramping() const { return ramps_.active(); }

  // The user's perturbation of the end effector (environment.h); takes effect at once.
  void setPerturbation(const Perturbation& p);
  // A known force on the end effector (force_probe.h), F(t_k) held over each step; at once.
  void setProbe(const ForceProbe& p);

  // Back to t = 0: θ = IK(Pd(0)), θ̇ = 0, e = ė = 0; clears a divergence.
  void reset();

  // Full state save and restore (keyframes). restore validates nothing: the state came from
  // save() of a simulator of the same build.
  SimState save() const;
  void restore(const SimState& st);

  // Advances one step; returns false (and does nothing) once the run has diverged.
  bool step();

  const Snapshot& snapshot() const { return snap_; }
  SimStatus status() const { return status_; }
  const std::string& statusMessage() const { return message_; }
  PlantKind plantKind() const { return plant_->kind(); }

 private:
  // Sensing, filter, IK and torque for the current state, into snap_; with fill_energy, the
  // snapshot's energy figures too (step() fills them once its integrals are updated).
  void evaluate(bool fill_energy = true);
  void checkDivergence();

  Scenario sc_;       // the targets: what was set
  Scenario applied_;  // the values in force (sc_ with the ramps' values); the loop runs on these
  LiveRamps ramps_;
  mutable std::shared_ptr<const Scenario> shared_sc_;  // sc_ for save(), made when first needed
  Environment env_;
  std::unique_ptr<Trajectory> trajectory_;
  std::unique_ptr<Plant> plant_;
  long applied_revision_ = 0;
  AnalyticPlant* analytic_ = nullptr;  // plant_ when it is analytic: the step calls it directly
  void setPlant(std::unique_ptr<Plant> plant);
  ImpedanceState filter_;
  EnergyAccount energy_;  // the running energy integrals (energy.h), part of the state
  ForceProbe probe_;
  Eigen::Vector2d edd_ = Eigen::Vector2d::Zero();  // ë_k of the current snapshot
  StepStart start_;    // the next step's start as evaluate() computed it (analytic plant)
  long k_ = 0;         // step count since reset
  long k_anchor_ = 0;  // step index at which t_anchor_ holds (moved when h changes)
  double t_anchor_ = 0.0;
  int t_decimals_ = 0;  // decimals of h (and of t_anchor_): t is rounded to them; −1 none
  Snapshot snap_;
  SimStatus status_ = SimStatus::kRunning;
  std::string message_;
};

}  // namespace implab
