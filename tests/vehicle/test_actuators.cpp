// Actuator models: transfer functions at chosen frequencies against the closed forms, the load
// torque path, names for wiring, and the combined 24-actuator system.

#include <complex>

#include "test_support.hpp"
#include "example_vehicles.hpp"
#include "vehicle/actuators.hpp"

using namespace maxq;
using cd = std::complex<double>;

namespace {
cd freq(const StateSpace& g, int o, int i, cd s) {
  const int n = g.nstates();
  Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - g.A.cast<cd>();
  Eigen::VectorXcd x = M.partialPivLu().solve(g.B.col(i).cast<cd>());
  return (g.C.row(o).cast<cd>() * x)(0) + g.D(o, i);
}
}  // namespace

class TestActuators : public QObject {
  Q_OBJECT
 private slots:
  void secondOrderGimbal();
  void firstOrderAndThrottle();
  void combinedSystemMatchesVehicleNames();
};

void TestActuators::secondOrderGimbal() {
  GimbalActuatorOptions o;
  o.bandwidthHz = 3.5;
  o.damping = 0.6;
  o.nozzleInertia = 7600.0;
  StateSpace a = gimbalActuator(o, "p_1", "Actuator 2nd Order");
  MAXQ_VERIFY_EQ(a.ninputs(), 2);
  MAXQ_VERIFY_EQ(a.noutputs(), 2);
  MAXQ_VERIFY_EQ(a.inputs[0].name, "dpc_1");
  MAXQ_VERIFY_EQ(a.inputs[1].name, "TLp_1");
  MAXQ_VERIFY_EQ(a.outputs[0].name, "dp_1");
  MAXQ_VERIFY_EQ(a.outputs[1].name, "ddp_1");
  const double wn = 2 * M_PI * 3.5;
  for (double w : {0.3, 5.0, 22.0, 80.0}) {
    const cd s(0, w), den = s * s + 2.0 * 0.6 * wn * s + wn * wn;
    MAXQ_VERIFY_LT(std::abs(freq(a, 0, 0, s) - wn * wn / den), 1e-12);  // delta / delta_c
    MAXQ_VERIFY_LT(std::abs(freq(a, 1, 0, s) - s * s * wn * wn / den),
                   1e-9 * std::abs(s * s));                                    // ddelta / delta_c
    MAXQ_VERIFY_LT(std::abs(freq(a, 0, 1, s) - (1.0 / 7600.0) / den), 1e-15);  // delta / T_L
  }
  // Static: a load torque T_L deflects the nozzle by T_L / (I_e wn^2) (finite stiffness).
  MAXQ_VERIFY_NEAR(freq(a, 0, 1, 0.0).real(), 1.0 / (7600.0 * wn * wn), 1e-15);
  o.damping = 0.0;
  QVERIFY_THROWS_EXCEPTION(MaxqError, o.validate());
  QVERIFY_THROWS_EXCEPTION(MaxqError, gimbalActuator(o));
}

void TestActuators::firstOrderAndThrottle() {
  GimbalActuatorOptions o;
  o.order = GimbalActuatorOptions::Order::First;
  o.bandwidthHz = 2.0;
  StateSpace g = gimbalActuator(o, "y_3");
  MAXQ_VERIFY_EQ(g.inputs.size(), 1u);
  MAXQ_VERIFY_EQ(g.inputs[0].name, "dyc_3");
  MAXQ_VERIFY_EQ(g.outputs[0].name, "dy_3");
  const double w = 4 * M_PI;
  MAXQ_VERIFY_LT(std::abs(freq(g, 0, 0, {0, 3.0}) - w / cd(w, 3.0)), 1e-14);
  StateSpace t = throttleActuator({}, "4");
  MAXQ_VERIFY_EQ(t.inputs[0].name, "thrc_4");
  MAXQ_VERIFY_EQ(t.outputs[0].name, "thr_4");
  MAXQ_VERIFY_LT(std::abs(freq(t, 0, 0, {0, 8.0}) - 8.0 / cd(8.0, 8.0)),
                 1e-14);  // -3 dB at 8 rad/s
  ThrottleActuatorOptions bad;
  bad.bandwidth = -1;
  try {
    bad.validate();
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_EQ(e.message(),
                   std::string("ThrottleActuatorOptions.bandwidth = -1: must be > 0 (rad/s)"));
  }
}

void TestActuators::combinedSystemMatchesVehicleNames() {
  VehicleData v = maxq::test::exampleVehicle();
  StateSpace a = buildActuatorSystem(v, {});
  MAXQ_VERIFY_EQ(a.ninputs(), 24 + 18);
  MAXQ_VERIFY_EQ(a.noutputs(), 18 + 18 + 6);
  MAXQ_VERIFY_EQ(a.nstates(), 18 * 2 + 6);
  MAXQ_VERIFY_EQ(a.inputs[0].name, "dpc_1");
  MAXQ_VERIFY_EQ(a.inputs[9].name, "dyc_1");
  MAXQ_VERIFY_EQ(a.inputs[18].name, "thrc_4");
  MAXQ_VERIFY_EQ(a.inputs[24].name, "TLp_1");
  MAXQ_VERIFY_EQ(a.inputs[41].name, "TLy_9");
  MAXQ_VERIFY_EQ(a.outputs[0].name, "dp_1");
  MAXQ_VERIFY_EQ(a.outputs[18].name, "ddp_1");
  MAXQ_VERIFY_EQ(a.outputs[36].name, "thr_4");
  // The load torque of engine 4 enters through its own nozzle inertia (9500 slug-ft^2).
  MAXQ_VERIFY_NEAR(a.D(21, 27), 1.0 / 9500.0, 1e-18);  // ddp_4 <- TLp_4
  // First-order gimbals, no TWD: 24 inputs, 24 outputs.
  ActuatorSetOptions o;
  o.gimbal.order = GimbalActuatorOptions::Order::First;
  StateSpace a1 = buildActuatorSystem(v, o);
  MAXQ_VERIFY_EQ(a1.ninputs(), 24);
  MAXQ_VERIFY_EQ(a1.noutputs(), 24);
  MAXQ_VERIFY_EQ(a1.outputs[18].name, "thr_4");
  // Bank for a dataset: engines 1-3 only.
  GimbalActuatorOptions go;
  go.nozzleInertia = 7600;
  StateSpace bank = gimbalActuatorBank(go, {1, 2, 3}, "SSME actuators");
  MAXQ_VERIFY_EQ(bank.ninputs(), 12);
  MAXQ_VERIFY_EQ(bank.inputs[3].name, "dyc_1");
  MAXQ_VERIFY_EQ(bank.outputs[6].name, "ddp_1");
}

QTEST_GUILESS_MAIN(TestActuators)
#include "test_actuators.moc"
