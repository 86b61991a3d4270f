#include "implab/simulator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "implab/analytic_plant.h"
#include "implab/plant_factory.h"

namespace implab {

// Decimals of h as written in its shortest form (1e-4 → 4, 2.5e-5 → 6); −1 when it has so many
// that the grid below would not be exact.
int stepDecimals(double h) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, h, std::chars_format::fixed);
  const char* dot = static_cast<const char*>(std::memchr(buf, '.', size_t(r.ptr - buf)));
  const int d = dot ? int(r.ptr - dot - 1) : 0;
  return d <= 15 ? d : -1;
}

// The double nearest to t rounded to `decimals` decimals: n / 10^d with n and 10^d exact doubles
// is the nearest double to the decimal n·10^-d (one correctly rounded division).
double onDecimalGrid(double t, int decimals) {
  if (decimals < 0) return t;
  constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};  // exact doubles
  const double scale = kPow10[decimals];
  const double n = t * scale;
  if (!(std::abs(n) < 1e15)) return t;  // beyond where t·10^d still resolves units
  return std::round(n) / scale;
}

std::string when(double t) {
  std::ostringstream os;
  os.precision(6);
  os << "t = " << t << " s";
  return os.str();
}

Simulator::Simulator(const Scenario& sc) : sc_(sc), applied_(sc) {
  validate(sc_);
  env_.setWall(sc_.wall);
  trajectory_ = std::make_unique<Trajectory>(sc_.trajectory);
  setPlant(createPlant(sc_));
  reset();
}

Simulator::~Simulator() = default;

void Simulator::setPlant(std::unique_ptr<Plant> plant) {
  plant_ = std::move(plant);
  analytic_ = dynamic_cast<AnalyticPlant*>(plant_.get());
}

void Simulator::setScenario(const Scenario& sc) {
  validate(sc);
  // Everything that can throw is built before anything is changed.
  auto trajectory = std::make_unique<Trajectory>(sc.trajectory);
  std::unique_ptr<Plant> plant;
  if (sc.sim.plant != sc_.sim.plant || sc.wall.rigid != sc_.wall.rigid) plant = createPlant(sc);
  if (sc.sim.step != sc_.sim.step) {  // keep t continuous across a change of h
    t_anchor_ = snap_.t;
    k_anchor_ = k_;
    const int d = stepDecimals(sc.sim.step);
    t_decimals_ = (d < 0 || t_decimals_ < 0) ? -1 : std::max(t_decimals_, d);
  }
  if (!sc.impedance.enabled) filter_ = ImpedanceState{};  // off: Pr = Pd, restart from rest
  // The live policy: the gains and the wall start toward the new values from those in force.
  LiveRamps ramps = ramps_;
  ramps.retarget(applied_, sc, k_);
  Scenario applied = sc;
  ramps.apply(k_, &applied);
  sc_ = sc;
  applied_ = std::move(applied);
  ++applied_revision_;
  ramps_ = ramps;
  shared_sc_.reset();
  env_.setWall(applied_.wall);
  trajectory_ = std::move(trajectory);
  if (plant) {  // made from sc: its arm, then the environment before the state (a rigid wall puts
                // an end effector inside it on its face)
    plant->setEnvironment(env_);
    plant->reset(plant_->state());
    setPlant(std::move(plant));
  } else {
    plant_->setArm(sc_.arm);
    plant_->setEnvironment(env_);
  }
  evaluate();
}

void Simulator::setPerturbation(const Perturbation& p) {
  env_.perturbation = p;
  plant_->setEnvironment(env_);
  evaluate();
}

void Simulator::setProbe(const ForceProbe& p) {
  probe_ = p;
  evaluate();
}

void Simulator::reset() {
  ramps_.clear();  // the start pose with the values set: every ramp has arrived
  applied_ = sc_;
  ++applied_revision_;
  env_.setWall(sc_.wall);
  plant_->setArm(sc_.arm);
  JointState start;  // MODEL.md: θ = IK(Pd(0)), θ̇ = 0
  start.q = inverseKinematicsPosition(sc_.arm, trajectory_->sample(0.0).p);
  plant_->setEnvironment(env_);
  plant_->reset(start);
  filter_ = ImpedanceState{};
  k_ = k_anchor_ = 0;
  t_anchor_ = 0.0;
  t_decimals_ = stepDecimals(sc_.sim.step);
  status_ = SimStatus::kRunning;
  message_.clear();
  evaluate();
  energy_.start(snap_, applied_);
  energy_.fill(&snap_, filter_.ed, applied_);
}

size_t SimState::bytes() const {
  // The message's heap block, when it is too long for the string's own buffer.
  const size_t message_heap =
      message.capacity() > std::string().capacity() ? message.capacity() + 1 : 0;
  return sizeof(SimState) + message_heap + energy.bytes() - sizeof(EnergyAccount);
}

size_t SimState::scenarioBytes(const Scenario& sc) {
  return sizeof(Scenario) + sc.name.capacity() + sc.description.capacity() +
         sc.trajectory.points.capacity() * sizeof(Eigen::Vector2d);
}

SimState Simulator::save() const {
  SimState st;
  if (!shared_sc_) shared_sc_ = std::make_shared<const Scenario>(sc_);
  st.scenario = shared_sc_;
  st.perturbation = env_.perturbation;
  st.joints = plant_->state();
  st.filter = filter_;
  st.energy = energy_;
  st.probe = probe_;
  st.ramps = ramps_;
  st.t_decimals = t_decimals_;
  st.k = k_;
  st.k_anchor = k_anchor_;
  st.t_anchor = t_anchor_;
  st.status = status_;
  st.message = message_;
  // A Box2D world keeps warm-starting impulses that a rebuild from θ, θ̇ does not restore.
  st.exact = plant_->kind() == PlantKind::kAnalytic;
  return st;
}

void Simulator::restore(const SimState& st) {
  const Scenario& sc = *st.scenario;
  auto trajectory = std::make_unique<Trajectory>(sc.trajectory);
  if (sc.sim.plant != sc_.sim.plant || sc.wall.rigid != sc_.wall.rigid ||
      plant_->kind() != PlantKind::kAnalytic)
    setPlant(createPlant(sc));
  sc_ = sc;
  shared_sc_ = st.scenario;
  // The values in force follow from the targets and the ramps at step k (closed form: exactly
  // what the saved run had).
  applied_ = sc_;
  ramps_ = st.ramps;
  ramps_.apply(st.k, &applied_);
  ++applied_revision_;
  env_.setWall(applied_.wall);
  env_.perturbation = st.perturbation;
  trajectory_ = std::move(trajectory);
  plant_->setArm(sc_.arm);
  plant_->setEnvironment(env_);
  plant_->reset(st.joints);
  filter_ = st.filter;
  energy_ = st.energy;
  probe_ = st.probe;
  t_decimals_ = st.t_decimals;
  k_ = st.k;
  k_anchor_ = st.k_anchor;
  t_anchor_ = st.t_anchor;
  status_ = st.status;
  message_ = st.message;
  evaluate();
}

void Simulator::evaluate(bool fill_energy) {
  Snapshot& s = snap_;
  s.step = k_;
  // t_k = k h, as the decimal the user wrote: 50100 steps of 1e-4 s are 5.01 s, not the product's
  // 5.010000000000001; everything (trajectory, CSV, records) uses this one time.
  s.t = onDecimalGrid(t_anchor_ + static_cast<double>(k_ - k_anchor_) * sc_.sim.step, t_decimals_);
  // 1. Sensors: θ, θ̇ and the end-effector force at t_k (the probe's force held from t_k).
  env_.probe_force = probeForce(probe_, s.t);
  s.joints = analytic_ ? analytic_->state() : plant_->state();
  const ArmTrig trig = ArmTrig::of(s.joints.q);
  s.x = forwardKinematics(applied_.arm, trig);
  s.elbow = elbowPosition(applied_.arm, trig);
  s.xd = times(jacobianEntries(applied_.arm, trig), s.joints.qd);
  const EndEffectorForces forces =
      analytic_ ? analytic_->sense(env_, s.x, s.xd) : plant_->sense(env_, s.x, s.xd);
  s.f_wall = forces.wall.force;
  s.f = forces.total();
  s.contact = forces.wall.in_contact;
  s.penetration = forces.wall.penetration;
  // 2. Impedance filter: ë_k from f_k and (e_k, ė_k).
  edd_ = impedanceAccel(applied_.impedance, filter_, s.f);
  // 3. Modified reference Pr = Pd − e.
  const CartesianSample pd = trajectory_->sample(s.t);
  CartesianSample pr;
  pr.p = pd.p - filter_.e;
  pr.v = pd.v - filter_.ed;
  pr.a = pd.a - edd_;
  s.pd = pd.p;
  s.vd = pd.v;
  s.pr = pr.p;
  s.e = filter_.e;
  // 4. Inverse kinematics, with the reach clamp.
  const JointReference ref = inverseKinematics(applied_.arm, pr);
  s.q_ref = ref.q;
  s.out_of_reach = ref.out_of_reach;
  // 5. Computed torque.
  s.u = computedTorque(applied_.arm, applied_.control, s.joints, trig, ref);
  s.kinetic = kineticEnergy(applied_.arm, trig, s.joints.qd);
  s.potential = potentialEnergy(applied_.arm, trig);
  // The plant's first stage of the next step is the dynamics at this state with u_k held: from
  // the trigonometry and forces just computed, not again (the same formulas: the same bits).
  if (analytic_)
    start_ = analyticStepStart(applied_.arm, trig, s.joints.qd, s.xd, s.u, forces, env_.wall);
  if (fill_energy) energy_.fill(&s, filter_.ed, applied_);
}

// Flattened: evaluate(), the analytic plant's RK4 (a direct call), the IK and the energy account
// are compiled into the step as one body, which the processor then overlaps (0.82 of the time of
// separate calls, BM_PaperRun15s).
[[gnu::flatten]] bool Simulator::step() {
  if (status_ == SimStatus::kDiverged) return false;
  energy_.before(snap_, filter_.ed, applied_);
  // 6. Plant over [t_k, t_k + h] with u_k held.
  if (analytic_)
    analytic_->advanceFrom(snap_.u, env_, sc_.sim.step, start_);
  else
    plant_->advanceFrom(snap_.u, env_, sc_.sim.step, start_);
  // 7. Filter update, semi-implicit Euler.
  if (applied_.impedance.enabled) filter_ = impedanceAdvance(filter_, edd_, sc_.sim.step);
  ++k_;
  // The live policy's ramps: the values in force at k + 1 (live_ramp.h).
  if (ramps_.active()) {
    ++applied_revision_;                // a ramp writes applied_ at every step it travels
    if (ramps_.apply(k_, &applied_)) {  // and a wall field was among them
      env_.setWall(applied_.wall);
      plant_->setEnvironment(env_);
    }
  }
  evaluate(/*fill_energy=*/false);
  // 8. Energy integrals over the step (energy.h).
  energy_.after(snap_, filter_.ed, analytic_ ? analytic_->lastStepWork() : plant_->lastStepWork(),
                applied_, sc_.sim.step);
  energy_.fill(&snap_, filter_.ed, applied_);
  checkDivergence();
  return status_ == SimStatus::kRunning;
}

std::string divergenceMessage(double t, const JointState& joints, const Eigen::Vector2d& e,
                              const Eigen::Vector2d& u, const Eigen::Vector2d& f) {
  if (withinDivergenceLimits(joints, e, u, f)) return {};  // the usual case: no message
  std::string why;
  if (!joints.q.allFinite() || !joints.qd.allFinite()) {
    why = "the joint state is no longer finite (NaN or Inf)";
  } else if (joints.qd.cwiseAbs().maxCoeff() > kMaxJointSpeed) {
    std::ostringstream os;
    os << "a joint speed reached " << joints.qd.cwiseAbs().maxCoeff() << " rad/s (limit "
       << kMaxJointSpeed << " rad/s)";
    why = os.str();
  } else if (!e.allFinite() || e.cwiseAbs().maxCoeff() > kMaxFilterOffset) {
    why = "the impedance filter's offset e ran away (|e| > 1000 m or not finite)";
  } else if (!u.allFinite() || !f.allFinite()) {
    why = "the torque or the contact force is no longer finite";
  }
  if (why.empty()) return why;
  return "simulation diverged at " + when(t) + ": " + why +
         "; lower sim.step or stiffen less (check the stability figures)";
}

void Simulator::checkDivergence() {
  const Snapshot& s = snap_;
  if (withinDivergenceLimits(s.joints, filter_.e, s.u, s.f)) return;
  std::string message = divergenceMessage(s.t, s.joints, filter_.e, s.u, s.f);
  if (message.empty()) return;
  status_ = SimStatus::kDiverged;
  message_ = std::move(message);
}

}  // namespace implab
