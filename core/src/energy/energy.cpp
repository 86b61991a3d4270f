#include "implab/energy.h"

#include <algorithm>

#include "implab/simulator.h"

namespace implab {

namespace {
double halfWeighted(const Eigen::Vector2d& w, const Eigen::Vector2d& v) {
  return 0.5 * (w.array() * v.array().square()).sum();
}

// P_Be at a step's end (for plants without stage values).
double wallPowerOf(bool contact, double penetration, const Eigen::Vector2d& xd,
                   const Eigen::Vector2d& f_wall, const WallParams& wall) {
  if (!contact) return 0.0;
  WallContact c;
  c.in_contact = true;
  c.penetration = penetration;
  c.penetration_rate = -wallNormal(wall.normal_deg).dot(xd);
  c.force = f_wall;
  return wallDissipationPower(wall, c);
}
double wallPowerOf(const Snapshot& s, const Scenario& sc) {
  return wallPowerOf(s.contact, s.penetration, s.xd, s.f_wall, sc.wall);
}

// Port power fᵀ(ṗd − Ẋ) into the closed loop and its target storage S (energy.h) [W, J].
double portPower(const Snapshot& s) { return s.f.dot(s.vd - s.xd); }
double portStorage(const Snapshot& s, const ImpedanceParams& p) {
  return halfWeighted(p.mt, s.vd - s.xd) + halfWeighted(p.kt, s.pd - s.x);
}
}  // namespace

double wallDissipationPower(const WallParams& w, const WallContact& c) {
  if (!c.in_contact) return 0.0;
  const double push = c.force.norm();  // f = −n p with |n| = 1
  return (push - w.ke * c.penetration) * c.penetration_rate;
}

void EnergyAccount::start(const Snapshot& s, const Scenario& sc) {
  *this = EnergyAccount{};
  initial_ = s.kinetic + s.potential;
  windowPush({s.t, 0.0, portStorage(s, sc.impedance)});
}

void EnergyAccount::windowPush(const PortSample& p) {
  if (window_size_ == kWindowCapacity) windowPopFront();  // not reached (energy.h)
  window_[(window_first_ + window_size_) & (kWindowCapacity - 1)] = p;
  ++window_size_;
}

void EnergyAccount::before(const Snapshot& s, const Eigen::Vector2d& ed, const Scenario& sc) {
  q0_ = s.joints.q;
  wall0_ = {s.contact, s.penetration, s.xd, s.f_wall, sc.wall};
  u0_ = s.u;
  ed0_ = ed;
  dt0_ = sc.impedance.dt;
  contact_power0_ = s.energy.contact_power;
  port_power0_ = portPower(s);
}

void EnergyAccount::after(const Snapshot& s, const Eigen::Vector2d& ed, const StepWork& work,
                          const Scenario& sc, double h) {
  // The arm: W_u exactly as RK4 integrates it with u held; W_f from the plant's stages.
  work_u_ += u0_.dot(s.joints.q - q0_);
  if (work.valid) {
    work_contact_ += work.contact;
    dissipated_be_ += work.wall_dissipated;
  } else {
    work_contact_ += 0.5 * h * (contact_power0_ + s.f.dot(s.xd));
    const double be_power0 =
        wallPowerOf(wall0_.contact, wall0_.penetration, wall0_.xd, wall0_.f_wall, wall0_.wall);
    dissipated_be_ += 0.5 * h * (be_power0 + wallPowerOf(s, sc));
  }
  // The filter's damper.
  if (sc.impedance.enabled) {
    const Eigen::Vector2d mid = 0.5 * (ed0_ + ed);
    dissipated_dt_ += h * (dt0_.array() * mid.array().square()).sum();
  }
  // The passivity observer over the window.
  absorbed_ += 0.5 * h * (port_power0_ + portPower(s));
  // The window's samples are kept kPassivityWindowSpacing apart (about 100 in the window, so a
  // timeline keyframe that copies the account stays small); its start is then resolved to that.
  if (s.t >= windowAt(window_size_ - 1).t + kPassivityWindowSpacing - 1e-9)
    windowPush({s.t, absorbed_, portStorage(s, sc.impedance)});
  // Keep the newest sample at or before t − W at the front: the window's start.
  while (window_size_ > 1 && windowAt(1).t <= s.t - kPassivityWindow + 1e-9) windowPopFront();
  const PortSample& w0 = windowAt(0);
  released_ = -(absorbed_ - w0.absorbed) - w0.storage;
  nonpassive_ = released_ > kPassivityTolerance;
  if (nonpassive_ && nonpassive_t_ < 0.0) nonpassive_t_ = s.t;
}

void EnergyAccount::fill(Snapshot* s, const Eigen::Vector2d& ed, const Scenario& sc) const {
  EnergyFigures& e = s->energy;
  e.target_spring = halfWeighted(sc.impedance.kt, s->e);
  e.target_kinetic = halfWeighted(sc.impedance.mt, ed);
  e.wall_spring = s->contact ? 0.5 * sc.wall.ke * s->penetration * s->penetration : 0.0;
  e.dissipated_dt = dissipated_dt_;
  e.dissipated_be = dissipated_be_;
  e.work_u = work_u_;
  e.work_contact = work_contact_;
  e.contact_power = s->f.dot(s->xd);
  e.balance = s->kinetic + s->potential - initial_ - work_u_ + work_contact_;
  e.port_released = released_;
  e.nonpassive = nonpassive_;
  e.nonpassive_t = nonpassive_t_;
}

}  // namespace implab
