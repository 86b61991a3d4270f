#include "implab/simulator.h"

#include <cmath>
#include <sstream>

#include "implab/plant_factory.h"

namespace implab {

namespace {
// Beyond these the state is not a physical arm any more: stop before NaN spreads.
constexpr double kMaxJointSpeed = 1e4;    // [rad/s]
constexpr double kMaxFilterOffset = 1e3;  // |e| [m]

std::string when(double t) {
  std::ostringstream os;
  os.precision(6);
  os << "t = " << t << " s";
  return os.str();
}
}  // namespace

Simulator::Simulator(const Scenario& sc) : sc_(sc) {
  validate(sc_);
  env_.setWall(sc_.wall);
  trajectory_ = std::make_unique<Trajectory>(sc_.trajectory);
  plant_ = createPlant(sc_);
  reset();
}

Simulator::~Simulator() = default;

void Simulator::setScenario(const Scenario& sc) {
  validate(sc);
  // Everything that can throw is built before anything is changed.
  auto trajectory = std::make_unique<Trajectory>(sc.trajectory);
  std::unique_ptr<Plant> plant;
  if (sc.sim.plant != sc_.sim.plant || sc.wall.rigid != sc_.wall.rigid) {
    plant = createPlant(sc);
    plant->reset(plant_->state());
  }
  if (sc.sim.step != sc_.sim.step) {  // keep t continuous across a change of h
    t_anchor_ = snap_.t;
    k_anchor_ = k_;
  }
  if (!sc.impedance.enabled) filter_ = ImpedanceState{};  // off: Pr = Pd, restart from rest
  sc_ = sc;
  shared_sc_.reset();
  env_.setWall(sc_.wall);
  trajectory_ = std::move(trajectory);
  if (plant) plant_ = std::move(plant);
  plant_->setArm(sc_.arm);
  plant_->setEnvironment(env_);
  evaluate();
}

void Simulator::setPerturbation(const Perturbation& p) {
  env_.perturbation = p;
  plant_->setEnvironment(env_);
  evaluate();
}

void Simulator::reset() {
  plant_->setArm(sc_.arm);
  JointState start;  // MODEL.md: θ = IK(Pd(0)), θ̇ = 0
  start.q = inverseKinematicsPosition(sc_.arm, trajectory_->sample(0.0).p);
  plant_->reset(start);
  plant_->setEnvironment(env_);
  filter_ = ImpedanceState{};
  k_ = k_anchor_ = 0;
  t_anchor_ = 0.0;
  status_ = SimStatus::kRunning;
  message_.clear();
  evaluate();
}

size_t SimState::bytes() const { return sizeof(SimState) + message.capacity(); }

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
    plant_ = createPlant(sc);
  sc_ = sc;
  shared_sc_ = st.scenario;
  env_.setWall(sc_.wall);
  env_.perturbation = st.perturbation;
  trajectory_ = std::move(trajectory);
  plant_->setArm(sc_.arm);
  plant_->reset(st.joints);
  plant_->setEnvironment(env_);
  filter_ = st.filter;
  k_ = st.k;
  k_anchor_ = st.k_anchor;
  t_anchor_ = st.t_anchor;
  status_ = st.status;
  message_ = st.message;
  evaluate();
}

void Simulator::evaluate() {
  Snapshot& s = snap_;
  s.step = k_;
  s.t = t_anchor_ + static_cast<double>(k_ - k_anchor_) * sc_.sim.step;
  // 1. Sensors: θ, θ̇ and the end-effector force at t_k.
  s.joints = plant_->state();
  const ArmTrig trig = ArmTrig::of(s.joints.q);
  s.x = forwardKinematics(sc_.arm, trig);
  s.elbow = elbowPosition(sc_.arm, trig);
  s.xd = jacobian(sc_.arm, trig) * s.joints.qd;
  const EndEffectorForces forces = plant_->sense(env_, s.x, s.xd);
  s.f_wall = forces.wall.force;
  s.f = forces.total();
  s.contact = forces.wall.in_contact;
  s.penetration = forces.wall.penetration;
  // 2. Impedance filter: ë_k from f_k and (e_k, ė_k).
  edd_ = impedanceAccel(sc_.impedance, filter_, s.f);
  // 3. Modified reference Pr = Pd − e.
  const CartesianSample pd = trajectory_->sample(s.t);
  CartesianSample pr;
  pr.p = pd.p - filter_.e;
  pr.v = pd.v - filter_.ed;
  pr.a = pd.a - edd_;
  s.pd = pd.p;
  s.pr = pr.p;
  s.e = filter_.e;
  // 4. Inverse kinematics, with the reach clamp.
  const JointReference ref = inverseKinematics(sc_.arm, pr);
  s.q_ref = ref.q;
  s.out_of_reach = ref.out_of_reach;
  // 5. Computed torque.
  s.u = computedTorque(sc_.arm, sc_.control, s.joints, trig, ref);
  s.kinetic = kineticEnergy(sc_.arm, trig, s.joints.qd);
  s.potential = potentialEnergy(sc_.arm, trig);
}

bool Simulator::step() {
  if (status_ == SimStatus::kDiverged) return false;
  // 6. Plant over [t_k, t_k + h] with u_k held.
  plant_->advance(snap_.u, env_, sc_.sim.step);
  // 7. Filter update, semi-implicit Euler.
  if (sc_.impedance.enabled) filter_ = impedanceAdvance(filter_, edd_, sc_.sim.step);
  ++k_;
  evaluate();
  checkDivergence();
  return status_ == SimStatus::kRunning;
}

void Simulator::checkDivergence() {
  const Snapshot& s = snap_;
  std::string why;
  if (!s.joints.q.allFinite() || !s.joints.qd.allFinite()) {
    why = "the joint state is no longer finite (NaN or Inf)";
  } else if (s.joints.qd.cwiseAbs().maxCoeff() > kMaxJointSpeed) {
    std::ostringstream os;
    os << "a joint speed reached " << s.joints.qd.cwiseAbs().maxCoeff() << " rad/s (limit "
       << kMaxJointSpeed << " rad/s)";
    why = os.str();
  } else if (!filter_.e.allFinite() || filter_.e.cwiseAbs().maxCoeff() > kMaxFilterOffset) {
    why = "the impedance filter's offset e ran away (|e| > 1000 m or not finite)";
  } else if (!s.u.allFinite() || !s.f.allFinite()) {
    why = "the torque or the contact force is no longer finite";
  }
  if (why.empty()) return;
  status_ = SimStatus::kDiverged;
  message_ = "simulation diverged at " + when(s.t) + ": " + why +
             "; lower sim.step or stiffen less (check the stability figures)";
}

}  // namespace implab
