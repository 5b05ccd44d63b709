// Independent check with Octave (one run): eigenvalues, a DC gain and a frequency point of the
// exported example vehicle model, and the transmission zeros of q/dpc through the 2nd-order
// actuator with load-torque feedback (U1: +-j17.2223741).

#include <cmath>
#include <complex>

#include "example_vehicles.hpp"
#include "test_support.hpp"
#include "vehicle/actuators.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;
using cd = std::complex<double>;

class TestVehicleOctave : public QObject {
  Q_OBJECT
 private slots:
  void eigDcGainFrequencyPointAndTwdZero();
};

void TestVehicleOctave::eigDcGainFrequencyPointAndTwdZero() {
  const std::string dir = maxq::test::freshTempDir("vehicle_octave");
  // Full example (32 states, 43 inputs, 31 outputs).
  StateSpace g = buildVehicleModel(maxq::test::exampleVehicle());
  maxq::test::writeAsciiMatrix(dir + "/A.txt", g.A);
  maxq::test::writeAsciiMatrix(dir + "/B.txt", g.B);
  maxq::test::writeAsciiMatrix(dir + "/C.txt", g.C);
  maxq::test::writeAsciiMatrix(dir + "/D.txt", g.D);
  // Pitch case through the actuator with load torque: q / dpc_1 (aero, slosh off).
  VehicleData p = maxq::test::pitchCase(false, true);
  maxq::test::aeroOff(p);
  StateSpace veh = buildVehicleModel(p), act = buildActuatorSystem(p, {});
  StateSpace both = append(act, veh);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(both.ninputs(), both.noutputs());
  for (int i = 0; i < both.ninputs(); ++i)
    for (int o = 0; o < both.noutputs(); ++o)
      if (both.inputs[i].name == both.outputs[o].name &&
          (i < act.ninputs()) != (o < act.noutputs()))
        K(i, o) = 1.0;
  StateSpace loop = feedback(both, K, +1.0);
  const int iq = findSignal(loop.outputs, "q"), ic = findSignal(loop.inputs, "dpc_1");
  MAXQ_VERIFY_GE(iq, 0);
  MAXQ_VERIFY_GE(ic, 0);
  StateSpace siso = selectOutputs(selectInputs(loop, {ic}), {iq});
  maxq::test::writeAsciiMatrix(dir + "/Az.txt", siso.A);
  maxq::test::writeAsciiMatrix(dir + "/Bz.txt", siso.B);
  maxq::test::writeAsciiMatrix(dir + "/Cz.txt", siso.C);
  maxq::test::writeAsciiMatrix(dir + "/Dz.txt", siso.D);

  // The vehicle has rigid-body integrators (psi), so the DC-gain check uses the combined
  // actuator set of the example (all poles stable).
  StateSpace acts = buildActuatorSystem(maxq::test::exampleVehicle(), {});
  maxq::test::writeAsciiMatrix(dir + "/Aa.txt", acts.A);
  maxq::test::writeAsciiMatrix(dir + "/Ba.txt", acts.B);
  maxq::test::writeAsciiMatrix(dir + "/Ca.txt", acts.C);
  maxq::test::writeAsciiMatrix(dir + "/Da.txt", acts.D);

  const std::string script = R"(
A = load('A.txt'); B = load('B.txt'); C = load('C.txt'); D = load('D.txt');
e = eig(A);
[~, k] = sort(abs(e)); e = e(k);
fid = fopen('eig.txt', 'w'); fprintf(fid, '%.17g %.17g\n', [real(e) imag(e)]'); fclose(fid);
H = C / (1i*0.7*eye(size(A)) - A) * B + D;
fid = fopen('h07.txt', 'w'); fprintf(fid, '%.17g %.17g\n', [real(H(:)) imag(H(:))]'); fclose(fid);
z = zero(ss(load('Az.txt'), load('Bz.txt'), load('Cz.txt'), load('Dz.txt')));
fid = fopen('zeros.txt', 'w'); fprintf(fid, '%.17g %.17g\n', [real(z) imag(z)]'); fclose(fid);
G0 = dcgain(ss(load('Aa.txt'), load('Ba.txt'), load('Ca.txt'), load('Da.txt')));
save('-ascii', '-double', 'dc.txt', 'G0');
)";
  MAXQ_RUN_OCTAVE(octaveRun, script, dir);

  // Eigenvalues: every Octave eigenvalue has a match in ours (Eigen's solver).
  Eigen::MatrixXd eo = maxq::test::readAsciiMatrix(dir + "/eig.txt");
  MAXQ_VERIFY_EQ(eo.rows(), g.nstates());
  Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(g.A).eigenvalues();
  const double scale = ev.cwiseAbs().maxCoeff();
  for (int i = 0; i < eo.rows(); ++i) {
    cd oct(eo(i, 0), eo(i, 1));
    double best = 1e300;
    for (int k = 0; k < ev.size(); ++k) best = std::min(best, std::abs(ev(k) - oct));
    MAXQ_VERIFY_LT(best, 1e-9 * scale, "Octave eigenvalue " << oct);
  }
  // Frequency point 0.7 rad/s, all 31 x 43 entries.
  Eigen::MatrixXd ho = maxq::test::readAsciiMatrix(dir + "/h07.txt");
  MAXQ_VERIFY_EQ(ho.rows(), g.noutputs() * g.ninputs());
  Eigen::MatrixXcd M =
      cd(0, 0.7) * Eigen::MatrixXcd::Identity(g.nstates(), g.nstates()) - g.A.cast<cd>();
  Eigen::MatrixXcd H = g.C.cast<cd>() * M.partialPivLu().solve(g.B.cast<cd>()) + g.D.cast<cd>();
  double maxH = H.cwiseAbs().maxCoeff(), worst = 0.0;
  for (int j = 0; j < g.ninputs(); ++j)
    for (int i = 0; i < g.noutputs(); ++i)
      worst = std::max(
          worst, std::abs(H(i, j) - cd(ho(j * g.noutputs() + i, 0), ho(j * g.noutputs() + i, 1))));
  MAXQ_VERIFY_LT(worst, 1e-10 * maxH);
  // Transmission zeros of q/dpc_1: +-j17.2223741 (U1).
  Eigen::MatrixXd zo = maxq::test::readAsciiMatrix(dir + "/zeros.txt");
  int found = 0;
  for (int i = 0; i < zo.rows(); ++i)
    if (std::abs(cd(zo(i, 0), zo(i, 1)) - cd(0, 17.2223741)) < 1e-6 ||
        std::abs(cd(zo(i, 0), zo(i, 1)) - cd(0, -17.2223741)) < 1e-6)
      ++found;
  MAXQ_VERIFY_EQ(found, 2, zo);
  // DC gain of the actuators: deflections and throttles follow their commands 1:1, gimbal
  // accelerations have zero DC gain; a steady load torque deflects by T_L / (I_e wn^2).
  Eigen::MatrixXd G0 = maxq::test::readAsciiMatrix(dir + "/dc.txt");
  MAXQ_VERIFY_EQ(G0.rows(), acts.noutputs());
  MAXQ_VERIFY_EQ(G0.cols(), acts.ninputs());
  Eigen::MatrixXd ours = acts.D - acts.C * acts.A.partialPivLu().solve(acts.B);
  MAXQ_VERIFY_MATRIX_NEAR(G0, ours, 1e-12);
  MAXQ_VERIFY_NEAR(G0(0, 0), 1.0, 1e-12);
  MAXQ_VERIFY_NEAR(G0(36, 18), 1.0, 1e-12);
  const double wn = 2 * M_PI * 3.5;
  MAXQ_VERIFY_NEAR(G0(0, 24), 1.0 / (7600.0 * wn * wn), 1e-15);
}

QTEST_GUILESS_MAIN(TestVehicleOctave)
#include "test_vehicle_octave.moc"
