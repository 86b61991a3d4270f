// Energy bookkeeping of a run and the passivity flag, updated at every step by the Simulator.
//
// Symbols: T = ½ θ̇ᵀM(θ)θ̇ and V the arm's kinetic and potential energy (arm_model.h); u the joint
// torques held over the step; f the force of the arm on its surroundings (wall + perturbation +
// probe), Ẋ the end-effector velocity; e, ė the impedance filter's state; δ, δ̇ the wall's
// penetration and its rate (wall.h).
//
// The arm's balance. The arm's equations give d/dt(T + V) = uᵀθ̇ − fᵀẊ, so with
//   W_u(t) = ∫₀ᵗ uᵀθ̇ dt      work done by the joint torques [J]
//   W_f(t) = ∫₀ᵗ fᵀẊ dt      work done by the arm on its surroundings through the contact [J]
// the running balance (a residual, ideally zero)
//   B(t) = T + V − (T₀ + V₀) − W_u + W_f
// closes to the plant integrator's accuracy. For the analytic plant both integrals are the RK4
// quadrature of the plant's own stages (the state augmented with W_u and W_f): with u held,
// W_u's increment is exactly uᵀ(θ_{k+1} − θ_k), and W_f's is h/6 (P₁ + 2P₂ + 2P₃ + P₄) of the
// stage powers P = fᵀẊ. B is then RK4's energy error, O(h⁴) on smooth stretches (tests: halving h
// divides it by about 16 in free space; the wall's kink at contact and release costs order).
// Plants without stage values (Box2D) use the trapezoid rule on the step's ends (O(h²) at best).
//
// Where the contact work goes. The wall stores E_wall = ½ Ke δ² (δ > 0) and dissipates
//   P_Be = (p − Ke δ) δ̇,  p = max(0, Ke δ + Be δ̇) the wall's push,
// which is Be δ̇² while the wall pushes and −Ke δ δ̇ ≥ 0 while it would pull (the wall's spring
// then relaxes on its own, away from the end effector: that energy is lost to the wall). Both are
// ≥ 0; the wall's own balance is d/dt E_wall = fᵀẊ − P_Be (without perturbation or probe).
// The filter: target spring ½ Σ Kt_i e_i², its kinetic-like term ½ Σ Mt_i ė_i², and the energy
// dissipated in Dt, ∫ ėᵀDt ė dt, summed per step as h ēᵀDt ē with ē = ½(ė_k + ė_{k+1}) (≥ 0).
//
// Passivity flag (a windowed passivity observer, after Hannaford and Ryu). The controlled arm is a
// one-port seen from its surroundings, whose target behaviour is the impedance Mt ë + Dt ė + Kt e
// = f about the desired Pd. Its port: the surroundings' force −f and the velocity Ẋ − ṗd relative
// to Pd, so the power flowing into the closed loop is P_port = fᵀ(ṗd − Ẋ). Its storage is the
// target's, at the achieved state: S = ½ Σ Mt_i (ṗd − Ẋ)_i² + ½ Σ Kt_i (Pd − X)_i². A passive loop
// cannot give back more than it holds: over any window [t − W, t],
//   −∫ P_port dt ≤ S(t − W).
// The flag is raised at t when the energy given out over the last W = 0.1 s exceeds the energy
// stored at the window's start by more than kPassivityTolerance:
//   −∫_{t−W}^{t} P_port dt − S(t − W) > 1e-4 J,
// the port integral summed per step by the trapezoid rule; the window's start is the newest of
// its samples, kept kPassivityWindowSpacing apart, at or before t − W. It fires for a sudden
// stiffening (Kt raised while e ≠ 0 releases energy the loop never took in); the paper's run never
// raises it. A stiff wall at a large step did not raise it in the cases tried (Ke = 1e5 and 1e6 N/m
// at h = 1e-4 and 5e-4 s: the loop stayed passive by this measure). With the filter off the storage
// is still the target's (the loop is then judged against the impedance it no longer renders):
// paper-no-impedance raises it at t = 8.74 s.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "implab/impedance_filter.h"
#include "implab/wall.h"

namespace implab {

struct Snapshot;
struct Scenario;

constexpr double kPassivityWindow = 0.1;          // W [s]
constexpr double kPassivityWindowSpacing = 1e-3;  // between the window's samples [s]
constexpr double kPassivityTolerance = 1e-4;      // [J]

// The energy figures of one snapshot [J, W].
struct EnergyFigures {
  double target_spring = 0.0;   // ½ Σ Kt_i e_i²
  double target_kinetic = 0.0;  // ½ Σ Mt_i ė_i²
  double wall_spring = 0.0;     // ½ Ke δ², δ > 0
  double dissipated_dt = 0.0;   // ∫ ėᵀDt ė dt so far
  double dissipated_be = 0.0;   // ∫ P_Be dt so far
  double work_u = 0.0;          // W_u = ∫ uᵀθ̇ dt so far
  double work_contact = 0.0;    // W_f = ∫ fᵀẊ dt so far
  double contact_power = 0.0;   // fᵀẊ now [W]
  double balance = 0.0;         // B = T + V − (T₀ + V₀) − W_u + W_f
  double port_released = 0.0;  // −∫ P_port over the window minus S(t − W); flag when > tolerance
  bool nonpassive = false;     // the passivity condition fails now
  double nonpassive_t = -1.0;  // first time it failed [s]; −1 when never
};

// The integrals one plant step adds, from the integrator's own stages [J].
struct StepWork {
  bool valid = false;            // false: the plant has no stage values (use the step's ends)
  double contact = 0.0;          // ∫ fᵀẊ dt over the step
  double wall_dissipated = 0.0;  // ∫ P_Be dt over the step
};

// P_Be of a wall contact [W] (zero out of contact).
double wallDissipationPower(const WallParams& w, const WallContact& c);

// The running integrals: part of the Simulator's state (copy it to save, assign it to restore).
class EnergyAccount {
 public:
  // At t = 0 (after a reset), from the first snapshot.
  void start(const Snapshot& s, const Scenario& sc);
  // Around a step: before() with the snapshot k and the filter velocity ė_k; after() with the
  // snapshot k + 1, ė_{k+1} and the plant's stage work.
  void before(const Snapshot& s, const Eigen::Vector2d& ed, const Scenario& sc);
  void after(const Snapshot& s, const Eigen::Vector2d& ed, const StepWork& work, const Scenario& sc,
             double h);
  // Writes the figures of snapshot s (instantaneous terms from s, the integrals from here).
  void fill(Snapshot* s, const Eigen::Vector2d& ed, const Scenario& sc) const;
  // Memory held, the passivity window included: the account holds no heap memory (the
  // timeline's keyframes hold a copy each).
  size_t bytes() const { return sizeof(*this); }

 private:
  struct PortSample {
    double t;         // [s]
    double absorbed;  // ∫₀ᵗ P_port dt [J]
    double storage;   // S(t) [J]
  };
  double initial_ = 0.0;  // T₀ + V₀
  double work_u_ = 0.0, work_contact_ = 0.0, dissipated_dt_ = 0.0, dissipated_be_ = 0.0;
  double absorbed_ = 0.0;  // ∫₀ᵗ P_port dt
  double released_ = 0.0;  // the window's figure at the last step
  double nonpassive_t_ = -1.0;
  bool nonpassive_ = false;
  // Before-step values.
  Eigen::Vector2d q0_ = Eigen::Vector2d::Zero(), u0_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d ed0_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d dt0_ = Eigen::Vector2d::Zero();  // Dt in force over the step (it may ramp)
  double contact_power0_ = 0.0, port_power0_ = 0.0;
  // The step's start as P_Be needs it, for plants without stage values (evaluated only then).
  struct WallSample {
    bool contact = false;
    double penetration = 0.0;
    Eigen::Vector2d xd = Eigen::Vector2d::Zero(), f_wall = Eigen::Vector2d::Zero();
    WallParams wall;  // the wall in force at the step's start (it may ramp)
  };
  WallSample wall0_;
  // The window's samples, oldest first, in a ring inside the account. Samples are at least
  // kPassivityWindowSpacing − 1e-9 apart and all but the first within the last W, so at most
  // W / spacing + 3 = 103 are held (for any step h); a full ring would drop its oldest.
  static constexpr std::uint32_t kWindowCapacity = 128;  // a power of two
  std::array<PortSample, kWindowCapacity> window_{};
  std::uint32_t window_first_ = 0, window_size_ = 0;
  const PortSample& windowAt(std::uint32_t i) const {
    return window_[(window_first_ + i) & (kWindowCapacity - 1)];
  }
  void windowPush(const PortSample& p);
  void windowPopFront() {
    window_first_ = (window_first_ + 1) & (kWindowCapacity - 1);
    --window_size_;
  }
};

}  // namespace implab
