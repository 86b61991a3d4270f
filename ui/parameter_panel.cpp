#include "parameter_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

#include "implab/stability.h"
#include "labeled_slider.h"

namespace implab::ui {

namespace {
// A field accepts what the model accepts (the CLI's `list`), wider than its slider's span.
void acceptModelRange(LabeledSlider* row, const char* key) {
  const ParamKey* k = findParameterKey(key);
  row->setAcceptedRange(k->min, k->max);
}
}  // namespace

ParameterPanel::ParameterPanel(QWidget* parent) : QWidget(parent) { build(); }

void ParameterPanel::build() {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(6, 6, 6, 6);

  auto* filter = new QGroupBox(tr("Impedance filter  Mt ë + Dt ė + Kt e = f"), this);
  auto* fl = new QVBoxLayout(filter);
  impedance_on_ = new QCheckBox(tr("Impedance filter on"), filter);
  fl->addWidget(impedance_on_);
  mt_ = new LabeledSlider("Mt", "kg", 0.01, 100, true, 3, filter);
  dt_ = new LabeledSlider("Dt", "N·s/m", 0.01, 1e4, true, 3, filter);
  kt_ = new LabeledSlider("Kt", "N/m", 0.1, 1e5, true, 2, filter);
  for (auto* w : {mt_, dt_, kt_}) fl->addWidget(w);
  auto* critical_dt = new QPushButton(tr("critical"), filter);
  critical_dt->setToolTip(tr("Dt = 2 √(Mt Kt): critical damping in free space"));
  dt_->setExtraWidget(critical_dt);
  root->addWidget(filter);

  auto* wall = new QGroupBox(tr("Wall (one-sided spring-damper)"), this);
  auto* wl = new QVBoxLayout(wall);
  wall_on_ = new QCheckBox(tr("Wall present"), wall);
  wl->addWidget(wall_on_);
  ke_ = new LabeledSlider("Ke", "N/m", 1, 1e7, true, 1, wall);
  be_ = new LabeledSlider("Be", "N·s/m", 0.001, 1e4, true, 3, wall);
  wall_x_ = new LabeledSlider(tr("position X"), "m", -0.4, 0.4, false, 4, wall);
  wall_angle_ = new LabeledSlider(tr("normal"), "deg", -180, 180, false, 1, wall);
  wall_angle_->setToolTip(tr("Direction of the wall's outward normal from +X; 180 = facing −X"));
  for (auto* w : {ke_, be_, wall_x_, wall_angle_}) wl->addWidget(w);
  root->addWidget(wall);

  auto* inner = new QGroupBox(tr("Inner loop (computed torque)"), this);
  auto* il = new QVBoxLayout(inner);
  kp_ = new LabeledSlider("Kp", "1/s²", 1, 1e6, true, 1, inner);
  kv_ = new LabeledSlider("Kv", "1/s", 0.1, 1e4, true, 2, inner);
  auto* critical_kv = new QPushButton(tr("critical"), inner);
  critical_kv->setToolTip(tr("Kv = 2 √Kp: critically damped joint error"));
  kv_->setExtraWidget(critical_kv);
  il->addWidget(kp_);
  il->addWidget(kv_);
  ratio_mode_ = new QCheckBox(tr("Show damping as ratio ζ = D / (2 √(M K))"), inner);
  il->addWidget(ratio_mode_);
  root->addWidget(inner);

  auto* run = new QGroupBox(tr("Simulation"), this);
  auto* rl = new QVBoxLayout(run);
  // Rows close together: the panel, the stability figures and the passivity verdict below them
  // fit a 1000-pixel-high window without scrolling.
  for (QVBoxLayout* l : {fl, wl, il, rl}) l->setSpacing(2);
  auto* plant_row = new QHBoxLayout;
  plant_row->addWidget(new QLabel(tr("Plant"), run));
  plant_ = new QComboBox(run);
  plant_->addItem(tr("analytic (RK4, double)"));
  plant_->addItem(tr("Box2D (compliant wall)"));
  plant_->addItem(tr("Box2D (rigid wall)"));
  plant_row->addWidget(plant_, 1);
  rl->addLayout(plant_row);
  rl->addWidget(buildLivePolicy(run));
  speed_ = new LabeledSlider(tr("speed"), "× real", 0.1, 10, true, 2, run);
  rl->addWidget(speed_);
  ghost_ = new QCheckBox(tr("Ghost: the same run without the filter"), run);
  rl->addWidget(ghost_);
  auto* paper = new QPushButton(tr("Paper values"), run);
  paper->setToolTip(tr("Restore every parameter to the paper's values"));
  rl->addWidget(paper);
  root->addWidget(run);

  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #c0392b; font-weight: bold;");
  error_->hide();
  root->addWidget(error_);
  error_timer_ = new QTimer(this);
  error_timer_->setSingleShot(true);
  connect(error_timer_, &QTimer::timeout, this, [this] { showError({}); });
  root->addStretch(1);

  // Each control changes only its own field: the others keep the scenario's values even where a
  // slider's range cannot show them (a file may hold wall.x = 1 m, Kt = 0 or per-axis gains).
  auto edit = [this](LabeledSlider* row, void (*apply)(Scenario&, double, bool)) {
    connect(row, &LabeledSlider::valueChanged, this, [this, apply](double v) {
      Scenario sc = sc_;
      apply(sc, v, damping_as_ratio_);
      showError({});
      emit edited(sc);
    });
    connect(row, &LabeledSlider::refused, this, &ParameterPanel::showError);
    connect(row, &LabeledSlider::released, this, &ParameterPanel::sliderReleased);
  };
  // With damping shown as ζ (Dt / (2 √(Mt Kt)), and Kv / (2 √Kp) for the inner loop's unit
  // mass), ζ is what the user holds: Dt (and Kv) follow Mt, Kt (and Kp).
  edit(mt_, [](Scenario& sc, double v, bool ratio) {
    const double z = dampingRatio(sc.impedance.mt(0), sc.impedance.dt(0), sc.impedance.kt(0));
    sc.impedance.mt.setConstant(v);
    if (ratio) sc.impedance.dt.setConstant(dampingForRatio(z, v, sc.impedance.kt(0)));
  });
  edit(kt_, [](Scenario& sc, double v, bool ratio) {
    const double z = dampingRatio(sc.impedance.mt(0), sc.impedance.dt(0), sc.impedance.kt(0));
    sc.impedance.kt.setConstant(v);
    if (ratio) sc.impedance.dt.setConstant(dampingForRatio(z, sc.impedance.mt(0), v));
  });
  edit(dt_, [](Scenario& sc, double v, bool ratio) {
    sc.impedance.dt.setConstant(ratio ? dampingForRatio(v, sc.impedance.mt(0), sc.impedance.kt(0))
                                      : v);
  });
  edit(ke_, [](Scenario& sc, double v, bool) { sc.wall.ke = v; });
  edit(be_, [](Scenario& sc, double v, bool) { sc.wall.be = v; });
  edit(kp_, [](Scenario& sc, double v, bool ratio) {
    const double z = dampingRatio(1.0, sc.control.kv, sc.control.kp);
    sc.control.kp = v;
    if (ratio) sc.control.kv = dampingForRatio(z, 1.0, v);
  });
  edit(kv_, [](Scenario& sc, double v, bool ratio) {
    sc.control.kv = ratio ? dampingForRatio(v, 1.0, sc.control.kp) : v;
  });
  edit(wall_x_, [](Scenario& sc, double v, bool) { sc.wall.x = v; });
  edit(wall_angle_, [](Scenario& sc, double v, bool) { sc.wall.normal_deg = v; });
  connect(speed_, &LabeledSlider::refused, this, &ParameterPanel::showError);
  connect(speed_, &LabeledSlider::valueChanged, this, &ParameterPanel::speedChanged);
  connect(impedance_on_, &QCheckBox::toggled, this, [this](bool on) {
    Scenario sc = sc_;
    sc.impedance.enabled = on;
    emit edited(sc);
  });
  connect(wall_on_, &QCheckBox::toggled, this, [this](bool on) {
    Scenario sc = sc_;
    sc.wall.enabled = on;
    emit edited(sc);
  });
  connect(plant_, &QComboBox::currentIndexChanged, this, [this](int i) {
    Scenario sc = sc_;
    sc.sim.plant = i == 0 ? PlantKind::kAnalytic : PlantKind::kBox2D;
    sc.wall.rigid = i == 2;
    emit edited(sc);
  });
  connect(ghost_, &QCheckBox::toggled, this, &ParameterPanel::ghostToggled);
  connect(ratio_mode_, &QCheckBox::toggled, this, &ParameterPanel::showDampingAsRatio);
  connect(paper, &QPushButton::clicked, this, &ParameterPanel::paperValuesRequested);
  connect(critical_dt, &QPushButton::clicked, this, [this] {
    Scenario sc = sc_;
    for (int axis = 0; axis < 2; ++axis)
      sc.impedance.dt(axis) = dampingForRatio(1.0, sc.impedance.mt(axis), sc.impedance.kt(axis));
    emit edited(sc);
  });
  connect(critical_kv, &QPushButton::clicked, this, [this] {
    Scenario sc = sc_;
    sc.control.kv = dampingForRatio(1.0, 1.0, sc.control.kp);
    emit edited(sc);
  });
  for (auto [row, key] : {std::pair{mt_, "impedance.mt"},
                          {kt_, "impedance.kt"},
                          {ke_, "wall.ke"},
                          {be_, "wall.be"},
                          {wall_x_, "wall.x"},
                          {wall_angle_, "wall.normal_deg"},
                          {kp_, "control.kp"}})
    acceptModelRange(row, key);
  showDampingAsRatio(damping_as_ratio_);  // Dt and Kv: the model's range too, in their units
  setScenario(sc_);
}

void ParameterPanel::showDampingAsRatio(bool ratio) {
  damping_as_ratio_ = ratio;
  if (ratio) {
    dt_->reconfigure("ζ (Dt)", "", 1e-3, 10, true, 4);
    kv_->reconfigure("ζ (Kv)", "", 1e-3, 100, true, 4);
  } else {
    dt_->reconfigure("Dt", "N·s/m", 0.01, 1e4, true, 3);
    kv_->reconfigure("Kv", "1/s", 0.1, 1e4, true, 2);
    acceptModelRange(dt_, "impedance.dt");
    acceptModelRange(kv_, "control.kv");
  }
  refreshDamping();
}

namespace {
// The filter's rows show X's value: a scenario with another Y says so at the row, as a note with
// Y's value in the row's unit (a change in the row sets both axes).
void noteAxisY(LabeledSlider* row, double x, double y, const QString& unit) {
  if (x == y || (std::isnan(x) && std::isnan(y))) return row->setNote({});
  const QString u = unit.isEmpty() ? QString() : " " + unit;
  row->setNote(
      QObject::tr("y %1").arg(y, 0, 'g', 6),
      QObject::tr("Per axis: X %1%3, Y %2%3. The field shows X; a change here sets both axes.")
          .arg(x, 0, 'g', 6)
          .arg(y, 0, 'g', 6)
          .arg(u));
}
}  // namespace

void ParameterPanel::refreshDamping() {
  const double mt = sc_.impedance.mt(0), kt = sc_.impedance.kt(0), dt = sc_.impedance.dt(0);
  dt_->setValue(damping_as_ratio_ ? dampingRatio(mt, dt, kt) : dt);
  const Eigen::Vector2d& m = sc_.impedance.mt;
  const Eigen::Vector2d& k = sc_.impedance.kt;
  const Eigen::Vector2d& d = sc_.impedance.dt;
  if (damping_as_ratio_)
    noteAxisY(dt_, dampingRatio(m(0), d(0), k(0)), dampingRatio(m(1), d(1), k(1)), "");
  else
    noteAxisY(dt_, d(0), d(1), QString::fromUtf8("N·s/m"));
  kv_->setValue(damping_as_ratio_ ? dampingRatio(1.0, sc_.control.kv, sc_.control.kp)
                                  : sc_.control.kv);
}

void ParameterPanel::setScenario(const Scenario& sc) {
  sc_ = sc;
  mt_->setValue(sc.impedance.mt(0));
  kt_->setValue(sc.impedance.kt(0));
  noteAxisY(mt_, sc.impedance.mt(0), sc.impedance.mt(1), "kg");
  noteAxisY(kt_, sc.impedance.kt(0), sc.impedance.kt(1), "N/m");
  ke_->setValue(sc.wall.ke);
  be_->setValue(sc.wall.be);
  kp_->setValue(sc.control.kp);
  wall_x_->setValue(sc.wall.x);
  wall_angle_->setValue(std::remainder(sc.wall.normal_deg, 360.0));
  refreshDamping();
  const QSignalBlocker b1(impedance_on_), b2(wall_on_), b3(plant_);
  impedance_on_->setChecked(sc.impedance.enabled);
  wall_on_->setChecked(sc.wall.enabled);
  plant_->setCurrentIndex(sc.sim.plant == PlantKind::kAnalytic ? 0 : (sc.wall.rigid ? 2 : 1));
  refreshLivePolicy();
}

void ParameterPanel::setSpeed(double speed) { speed_->setValue(speed); }

void ParameterPanel::setGhost(bool on) {
  const QSignalBlocker b(ghost_);
  ghost_->setChecked(on);
}

void ParameterPanel::showError(const QString& message) {
  error_->setText(message);
  error_->setVisible(!message.isEmpty());
  // A refusal is news, not a state: it goes after kErrorSeconds (it used to stay through pauses
  // and scrubs until some valid change, holding the stability verdict below it out of view).
  if (!message.isEmpty()) error_timer_->start(int(kErrorSeconds * 1000));
}

// Live changes: the policy (instant, slew, filter) and its one number, the slew rate in each
// key's own unit per second or the filter's τ in seconds. Both are scenario keys, so a change is
// an event like any other (recorded, replayed).
QWidget* ParameterPanel::buildLivePolicy(QWidget* parent) {
  auto* row = new QWidget(parent);
  auto* l = new QHBoxLayout(row);
  l->setContentsMargins(0, 0, 0, 0);
  auto* label = new QLabel(tr("Live changes"), row);
  label->setToolTip(
      tr("How a gain or wall value changed during a run reaches its new value: at once "
         "(instant, the paper's way), at a rate (slew, units per second) or through a "
         "first-order low-pass (filter, time constant τ)"));
  l->addWidget(label);
  live_policy_ = new QComboBox(row);
  live_policy_->addItem(tr("instant"));
  live_policy_->addItem(tr("slew"));
  live_policy_->addItem(tr("filter"));
  l->addWidget(live_policy_);
  live_value_ = new QDoubleSpinBox(row);
  live_value_->setKeyboardTracking(false);  // one change when the number is complete
  live_value_->setMinimumWidth(110);
  l->addWidget(live_value_, 1);
  connect(live_policy_, &QComboBox::currentIndexChanged, this, [this](int i) {
    Scenario sc = sc_;
    sc.live.policy = i == 1   ? LivePolicy::kSlew
                     : i == 2 ? LivePolicy::kFilter
                              : LivePolicy::kInstant;
    emit edited(sc);
  });
  connect(live_value_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    Scenario sc = sc_;
    if (sc.live.policy == LivePolicy::kSlew) sc.live.rate = v;
    if (sc.live.policy == LivePolicy::kFilter) sc.live.tau = v;
    if (sc.live == sc_.live) return;
    emit edited(sc);
  });
  return row;
}

void ParameterPanel::refreshLivePolicy() {
  const QSignalBlocker b1(live_policy_), b2(live_value_);
  const LiveParams& p = sc_.live;
  live_policy_->setCurrentIndex(p.policy == LivePolicy::kSlew     ? 1
                                : p.policy == LivePolicy::kFilter ? 2
                                                                  : 0);
  live_value_->setEnabled(p.policy != LivePolicy::kInstant);
  if (p.policy == LivePolicy::kFilter) {
    live_value_->setPrefix(tr("τ = "));
    live_value_->setSuffix(tr(" s"));
    live_value_->setDecimals(4);
    live_value_->setRange(1e-4, 1e4);
    live_value_->setSingleStep(0.05);
    live_value_->setValue(p.tau);
  } else {
    live_value_->setPrefix(tr("rate "));
    live_value_->setSuffix(tr(" /s"));
    live_value_->setDecimals(3);
    live_value_->setRange(1e-3, 1e9);
    live_value_->setSingleStep(10);
    live_value_->setValue(p.rate);
  }
  live_value_->setToolTip(
      p.policy == LivePolicy::kFilter
          ? tr("Filter time constant τ [s]: 63% of a change after τ, 99% after 5 τ")
          : tr("Slew rate in each value's own unit per second (N·s/m per s for "
               "Dt, m/s for the wall's X): a change of Δ takes |Δ| / rate"));
}

}  // namespace implab::ui
