#include "implab/box2d_plant.h"

#include <box2d/box2d.h>

#include <Eigen/LU>
#include <cmath>

namespace implab {

namespace {
// Box2D's joint solver is iterative (Gauss-Seidel). At the default 8 velocity iterations one
// step's acceleration is off by up to 2e-3 of MODEL.md's for this chain of 1 kg bodies with
// 1e-6 kg·m² inertias; at 20 it has converged to float resolution (5e-7 at rest; more
// iterations change nothing, box2d_plant_test measures it).
constexpr int kVelocityIterations = 20;
constexpr int kPositionIterations = 3;

b2Vec2 toB2(const Eigen::Vector2d& v) {
  return {static_cast<float>(v(0)), static_cast<float>(v(1))};
}
Eigen::Vector2d fromB2(const b2Vec2& v) { return {double(v.x), double(v.y)}; }

// A rigid wall cannot have the end effector inside it. Built around an end effector that is (the
// rigid wall switched on while the arm pressed into the compliant one, or moved into the arm),
// Box2D pushed it out only to its 5 mm slop, and the contact's impulse then alternated between 0
// and twice the force from one step to the next. The arm is put on the face instead: the nearest
// point of the face, reached by Newton's method on the forward kinematics (a few iterations from
// the millimetres of a penetration), and the velocity's part into the wall is dropped, as a
// plastic impact would. Where Newton does not converge (an unreachable face point, a stretched
// arm), the state is left to Box2D.
JointState ontoRigidFace(const ArmParams& arm, const Environment& env, const JointState& s) {
  const Eigen::Vector2d n = env.wall_normal, face(env.wall.x, env.wall.y);
  const Eigen::Vector2d x = forwardKinematics(arm, ArmTrig::of(s.q));
  const double depth = -n.dot(x - face);
  if (!(depth > 0.0)) return s;
  const Eigen::Vector2d target = x + depth * n;
  JointState out = s;
  Eigen::Matrix2d j;  // at out.q
  for (int i = 0;; ++i) {
    const ArmTrig t = ArmTrig::of(out.q);
    const Eigen::Vector2d miss = target - forwardKinematics(arm, t);
    j = jacobian(arm, t);
    if (miss.norm() < 1e-12) break;
    if (i == 20 || std::abs(j.determinant()) < 1e-6 * arm.l1 * arm.l2) return s;
    out.q += j.inverse() * miss;
  }
  Eigen::Vector2d xd = j * s.qd;
  const double into = n.dot(xd);  // < 0: towards the inside
  if (into < 0.0) xd -= into * n;
  out.qd = j.inverse() * xd;
  return out;
}
}  // namespace

struct Box2DPlant::World {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* base = nullptr;
  b2Body* link1 = nullptr;
  b2Body* link2 = nullptr;
  b2RevoluteJoint* joint1 = nullptr;
  b2RevoluteJoint* joint2 = nullptr;
  b2Body* wall = nullptr;
};

Eigen::Matrix2d box2dMassMatrix(const ArmParams& arm, const Eigen::Vector2d& q) {
  Eigen::Matrix2d extra;
  extra << 2 * kBox2DBodyInertia, kBox2DBodyInertia, kBox2DBodyInertia, kBox2DBodyInertia;
  return massMatrix(arm, q) + extra;
}

Box2DPlant::Box2DPlant(const ArmParams& arm, bool rigid_wall) : arm_(arm), rigid_wall_(rigid_wall) {
  rebuild(JointState{});
}

Box2DPlant::~Box2DPlant() = default;

void Box2DPlant::setArm(const ArmParams& arm) {
  if (arm.l1 == arm_.l1 && arm.l2 == arm_.l2 && arm.m1 == arm_.m1 && arm.m2 == arm_.m2 &&
      arm.g == arm_.g)
    return;
  const JointState s = state();
  arm_ = arm;
  rebuild(s);
}

void Box2DPlant::setEnvironment(const Environment& env) {
  const bool wall_changed = env.wall.enabled != env_.wall.enabled || env.wall.x != env_.wall.x ||
                            env.wall.y != env_.wall.y ||
                            env.wall.normal_deg != env_.wall.normal_deg;
  env_ = env;
  if (rigid_wall_ && wall_changed) rebuild(state());
}

void Box2DPlant::reset(const JointState& s) { rebuild(s); }

// A fresh world for every reset: Box2D keeps warm-starting impulses and contacts, and a rebuilt
// world makes a reset run bit-identical to the first.
void Box2DPlant::rebuild(const JointState& given) {
  const JointState s = rigid_wall_ && env_.wall.enabled ? ontoRigidFace(arm_, env_, given) : given;
  world_ = std::make_unique<World>();
  b2World& w = world_->world;
  w.SetGravity(b2Vec2(0.0f, static_cast<float>(-arm_.g)));
  w.SetAllowSleeping(false);

  b2BodyDef base_def;
  base_def.type = b2_staticBody;
  world_->base = w.CreateBody(&base_def);

  const ArmTrig t = ArmTrig::of(s.q);
  const Eigen::Vector2d elbow = elbowPosition(arm_, t);
  const Eigen::Vector2d tip = forwardKinematics(arm_, t);
  const Eigen::Vector2d elbow_v(-arm_.l1 * t.s1 * s.qd(0), arm_.l1 * t.c1 * s.qd(0));
  const Eigen::Vector2d tip_v = jacobian(arm_, t) * s.qd;

  auto makeLink = [&](const Eigen::Vector2d& pos, double angle, const Eigen::Vector2d& vel,
                      double omega) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.allowSleep = false;  // a sleeping arm freezes
    def.position = toB2(pos);
    def.angle = static_cast<float>(angle);
    def.linearVelocity = toB2(vel);
    def.angularVelocity = static_cast<float>(omega);
    return w.CreateBody(&def);
  };
  world_->link1 = makeLink(elbow, s.q(0), elbow_v, s.qd(0));
  world_->link2 = makeLink(tip, s.q(0) + s.q(1), tip_v, s.qd(0) + s.qd(1));

  if (rigid_wall_) {
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(kBox2DEffectorRadius);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = 0.0f;
    fd.friction = 0.0f;  // MODEL.md's wall has no friction
    fd.restitution = 0.0f;
    world_->link2->CreateFixture(&fd);
    if (env_.wall.enabled) {
      // A 1 m × 2 m slab behind the face, shifted into the wall by the circle's radius and by the
      // skin Box2D puts around every polygon (b2_polygonRadius, 1 cm: sized for metre-scale
      // bodies), so that the end-effector point touches exactly at the wall's face.
      const Eigen::Vector2d n = wallNormal(env_.wall.normal_deg);
      const double inset = kBox2DEffectorRadius + b2_polygonRadius;
      const Eigen::Vector2d centre = Eigen::Vector2d(env_.wall.x, env_.wall.y) - n * (0.5 + inset);
      b2BodyDef wd;
      wd.type = b2_staticBody;
      wd.position = toB2(centre);
      wd.angle = static_cast<float>(std::atan2(n(1), n(0)));
      world_->wall = w.CreateBody(&wd);
      b2PolygonShape slab;
      slab.SetAsBox(0.5f, 1.0f);
      b2FixtureDef wf;
      wf.shape = &slab;
      wf.friction = 0.0f;
      wf.restitution = 0.0f;
      world_->wall->CreateFixture(&wf);
    }
  }
  // Mass data after the fixtures (creating one recomputes it).
  b2MassData m1{static_cast<float>(arm_.m1), b2Vec2(0, 0), static_cast<float>(kBox2DBodyInertia)};
  b2MassData m2{static_cast<float>(arm_.m2), b2Vec2(0, 0), static_cast<float>(kBox2DBodyInertia)};
  world_->link1->SetMassData(&m1);
  world_->link2->SetMassData(&m2);

  b2RevoluteJointDef j1;
  j1.bodyA = world_->base;
  j1.bodyB = world_->link1;
  j1.localAnchorA.Set(0.0f, 0.0f);
  j1.localAnchorB.Set(static_cast<float>(-arm_.l1), 0.0f);  // link 1 lies along its local +x
  j1.referenceAngle = 0.0f;
  world_->joint1 = static_cast<b2RevoluteJoint*>(w.CreateJoint(&j1));
  b2RevoluteJointDef j2;
  j2.bodyA = world_->link1;
  j2.bodyB = world_->link2;
  j2.localAnchorA.Set(0.0f, 0.0f);
  j2.localAnchorB.Set(static_cast<float>(-arm_.l2), 0.0f);
  j2.referenceAngle = 0.0f;
  world_->joint2 = static_cast<b2RevoluteJoint*>(w.CreateJoint(&j2));
  rigid_force_.setZero();
  rigid_touching_ = false;
}

JointState Box2DPlant::state() const {
  JointState s;
  s.q = Eigen::Vector2d(world_->joint1->GetJointAngle(), world_->joint2->GetJointAngle());
  s.qd = Eigen::Vector2d(world_->joint1->GetJointSpeed(), world_->joint2->GetJointSpeed());
  return s;
}

void Box2DPlant::advance(const Eigen::Vector2d& u, const Environment& env, double h) {
  // The environment's force at the state at the start of the step (Box2D's integrator has one
  // stage). In rigid mode Box2D's own contact replaces the spring-damper wall.
  const JointState s = state();
  const ArmTrig t = ArmTrig::of(s.q);
  const Eigen::Vector2d x = forwardKinematics(arm_, t), xd = jacobian(arm_, t) * s.qd;
  const EndEffectorForces forces = endEffectorForces(env, x, xd);
  const Eigen::Vector2d f =
      rigid_wall_ ? Eigen::Vector2d(forces.perturbation + forces.probe) : forces.total();
  // Box2D clears applied forces after every Step: apply them again each time.
  world_->link1->ApplyTorque(static_cast<float>(u(0) - u(1)), true);
  world_->link2->ApplyTorque(static_cast<float>(u(1)), true);
  world_->link2->ApplyForce(toB2(-f), world_->link2->GetWorldCenter(), true);
  world_->world.Step(static_cast<float>(h), kVelocityIterations, kPositionIterations);

  if (!rigid_wall_) return;
  rigid_force_.setZero();
  rigid_touching_ = false;
  for (b2Contact* c = world_->world.GetContactList(); c; c = c->GetNext()) {
    if (!c->IsTouching()) continue;
    b2WorldManifold wm;
    c->GetWorldManifold(&wm);
    float impulse = 0.0f;
    for (int i = 0; i < c->GetManifold()->pointCount; ++i)
      impulse += c->GetManifold()->points[i].normalImpulse;
    // The manifold normal points from fixture A to fixture B; the push on the end effector is
    // along it when the end effector is B. f is the arm's force on the wall: the opposite.
    const bool effector_is_b = c->GetFixtureB()->GetBody() == world_->link2;
    const Eigen::Vector2d push_on_effector =
        (effector_is_b ? 1.0 : -1.0) * fromB2(wm.normal) * (double(impulse) / h);
    rigid_force_ -= push_on_effector;
    rigid_touching_ = true;
  }
}

EndEffectorForces Box2DPlant::sense(const Environment& env, const Eigen::Vector2d& x,
                                    const Eigen::Vector2d& xd) const {
  EndEffectorForces f = endEffectorForces(env, x, xd);
  if (rigid_wall_) {
    f.wall.force = rigid_force_;
    f.wall.in_contact = rigid_touching_;
  }
  return f;
}

}  // namespace implab
