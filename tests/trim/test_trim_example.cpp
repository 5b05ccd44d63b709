// The bundled example's trims (TRIM / STATIC PERFORMANCE ANALYSIS datasets of both input files),
// the engine-out yaw balance, the dataset's bad input at its line, `maxq-cli trim --json`, and the
// vehicle-model notes/warnings said once. Independent truth: the untrimmed moments written out by
// hand from the engine geometry (docs/example-multi-engine.md, "Trim").
#include <QtTest/QtTest>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "io/inp_file.hpp"
#include "project/batch.hpp"
#include "project/trim_processor.hpp"
#include "project/vehicle_processors.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

constexpr double kD2r = M_PI / 180.0;
const std::string kNominal = "Trim at Max-Q, 9 Engines", kEngineOut = "Trim at Max-Q, Engine-9 Out";

std::string exampleFile(const char* name) {
  return test::sourceDir() + "/data/examples/multi-engine-rlb/" + name;
}

TrimRun runExample(const char* file, const std::string& title) {
  Diagnostics d;
  InpFile inp = readInpFile(exampleFile(file), d);
  const Dataset* ds = inp.find(kTrimKeyword, title);
  TrimRun run;
  if (!ds || !runTrimDataset(*ds, inp, run, d))
    qFatal("example trim failed: %s", d.toString().c_str());
  return run;
}

// Replaces the value text of the first line starting with `label` after line `after`.
std::string withLine(std::string text, const std::string& label, const std::string& values,
                     size_t after = 0) {
  const size_t at = text.find(label, after);
  if (at == std::string::npos) qFatal("no line %s", label.c_str());
  const size_t colon = text.find(':', at), eol = text.find('\n', at);
  return text.substr(0, colon + 1) + " " + values + text.substr(eol);
}

int runCliText(const std::vector<std::string>& args, std::string& out, std::string& err) {
  std::ostringstream o, e;
  const int rc = maxq::cli::runCli(args, o, e);
  out = o.str();
  err = e.str();
  return rc;
}

}  // namespace

class TestTrimExample : public QObject {
  Q_OBJECT
 private slots:
  // The nominal vehicle trims within its limits with a wide margin, and the untrimmed pitch
  // moment is the one written out from the geometry: per engine T (l_z cos E + l_x sin E), plus
  // the aero moment qbar S c Cm_alpha alpha0 + (l_mrc x F_aero)_y with F_x = m Ax - sum T cos E.
  void nominalTrim() {
    const TrimRun run = runExample("Multi-Eng-RLB.Inp", kNominal);
    const TrimResult& r = run.point;
    QVERIFY(r.feasible);
    QVERIFY(r.binding.empty());
    double worst = 0.0;
    for (const auto& e : r.effectors) worst = std::max(worst, std::abs(e.fraction));
    QVERIFY2(worst < 0.1, "the nominal trim uses less than 10 % of any limit");
    // Hand-written untrimmed moment.
    const VehicleData& v = run.vehicle;
    double My = 0.0, Tx = 0.0;
    for (const Engine& e : v.engines) {
      const double E = e.elevationDeg * kD2r;
      const Eigen::Vector3d l = e.gimbal - v.mass.cg;
      My += e.thrustNominal * (l.z() * std::cos(E) + l.x() * std::sin(E));
      Tx += e.thrustNominal * std::cos(E);
    }
    const double qS = 684.0 * 2690.0, alpha = -1.0;
    const double Fx = v.mass.mass * v.flight.Ax - Tx, Fz = qS * (-0.045) * alpha;  // per deg x deg
    const Eigen::Vector3d lm = v.aero.mrc - v.mass.cg;                             // (5, 0, -2)
    const double Maero = qS * 27.6 * 0.0035 * alpha + (lm.z() * Fx - lm.x() * Fz);
    MAXQ_VERIFY_REL_NEAR(r.aeroMoment.y(), Maero, 1e-12);
    MAXQ_VERIFY_REL_NEAR(r.thrustMoment.y() + r.aeroMoment.y(), My + Maero, 1e-12);
    // The symmetric vehicle has no roll or yaw moment; the trim is a collective pitch gimbal.
    MAXQ_VERIFY_NEAR(r.thrustMoment.z(), 0.0, 1e-6);
    MAXQ_VERIFY_NEAR(r.residualMoment.norm(), 0.0, 1e-3);
    for (int k = 0; k < 3; ++k)
      QVERIFY2(r.authority[k].ratio > 10.0, "authority ratio > 10 on every axis");
    // The trajectory table: 7 rows, all feasible, the Max-Q row (t = 72) equal to the point trim.
    QCOMPARE(run.trajectory.size(), size_t(7));
    for (const auto& p : run.trajectory) QVERIFY(p.result.feasible);
    const TrimResult& r72 = run.trajectory[3].result;
    QCOMPARE(run.trajectory[3].time, 72.0);
    for (size_t j = 0; j < r.effectors.size(); ++j)
      MAXQ_VERIFY_NEAR(r72.effectors[j].value, r.effectors[j].value,
                       1e-4 * kD2r);  // Ax rounded in the file
  }

  // Engine 9 (right, middle position y = 16 ft) out, the write-up's thrusts: 0.8e6 lb on engines
  // 4-6 (y = -24, -16, -8), 1.2e6 lb on engines 7-8 (y = 8, 24): sum T l_y = 0.8e6 (-48) +
  // 1.2e6 (32) = 0, so the booster yaw moment -sum T l_y cos E and roll moment -sum T l_y sin E
  // vanish. What is left is engine 9's 1-lb placeholder thrust at y = 16: yaw -16 cos 21.5 deg,
  // roll -16 sin 21.5 deg ft-lb.
  void engineOutYawBalance() {
    const TrimRun run = runExample("Eng-Out-RLB.Inp", kEngineOut);
    const TrimResult& r = run.point;
    const double E = 21.5 * kD2r;
    MAXQ_VERIFY_NEAR(r.thrustMoment.z(), -16.0 * std::cos(E), 1e-6);
    MAXQ_VERIFY_NEAR(r.thrustMoment.x(), -16.0 * std::sin(E), 1e-6);
    QVERIFY(r.feasible);
    QVERIFY(r.binding.empty());
    for (const auto& e : r.effectors) {
      if (e.engine == 9) QCOMPARE(e.value, 0.0);  // failed: held
      QVERIFY(std::abs(e.fraction) < 0.1);
    }
    // With the placeholder at exactly 0 lb the rebalance is exact: no yaw or roll moment at all
    // (rounding of 3.8e7 ft-lb per side).
    VehicleData v = run.vehicle;
    v.engines[8].thrustNominal = 0.0;
    const TrimResult r0 = computeTrim(v, run.request.options);
    MAXQ_VERIFY_NEAR(r0.thrustMoment.z(), 0.0, 1e-6);
    MAXQ_VERIFY_NEAR(r0.thrustMoment.x(), 0.0, 1e-6);
    double side = 0.0;
    for (int i = 3; i < 6; ++i)
      side += v.engines[i].thrustNominal * (v.engines[i].gimbal.y() - v.mass.cg.y());
    MAXQ_VERIFY_REL_NEAR(side, -38.4e6, 1e-12);
    // The yaw trim therefore needs (almost) no yaw gimbal and no differential throttle.
    for (const auto& e : r.effectors)
      if (e.kind != EffectorKind::PitchGimbal) QVERIFY(std::abs(e.fraction) < 0.01);
    for (int k = 0; k < 3; ++k) QVERIFY(r.authority[k].ratio > 10.0);
  }

  void cliJson() {
    std::string out, err;
    QCOMPARE(runCliText({"trim", exampleFile("Eng-Out-RLB.Inp"), "--dataset", kEngineOut, "--json"},
                        out, err),
             0);
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(out));
    QVERIFY2(doc.isObject(), out.c_str());
    const QJsonObject o = doc.object();
    QCOMPARE(o["feasible"].toBool(), true);
    const QJsonArray eff = o["effectors"].toArray();
    QCOMPARE(eff.size(), 24);
    const QJsonObject e0 = eff[0].toObject();
    for (const char* k : {"name", "kind", "value", "limit", "fraction"})
      QVERIFY2(e0.contains(k), k);
    QCOMPARE(e0["name"].toString(), QString("dp_1"));
    QCOMPARE(e0["kind"].toString(), QString("pitch gimbal"));
    QCOMPARE(e0["limit"].toDouble(), 10.0);  // deg
    QCOMPARE(o["residual_moment"].toArray().size(), 3);
    QVERIFY(o["binding"].isArray());
    for (const char* ax : {"roll", "pitch", "yaw"}) {
      QVERIFY(o["authority"].toObject()[ax].toObject()["pos"].toDouble() > 0.0);
      QVERIFY(o["authority"].toObject()[ax].toObject()["neg"].toDouble() > 0.0);
      QVERIFY(o["authority_ratio"].toObject()[ax].toDouble() > 1.0);
    }
  }

  // Bad input: each at its line, nothing written.
  void badInput_data() {
    QTest::addColumn<QString>("label");
    QTest::addColumn<QString>("values");
    QTest::addColumn<QString>("message");
    QTest::addColumn<int>("lineOffset");  // the error's line relative to the edited one
    QTest::newRow("unknown vehicle")
        << "Vehicle Title"
        << "No Such Vehicle"
        << "error: no FLIGHT VEHICLE INPUT DATA dataset titled 'No Such Vehicle'" << 0;
    QTest::newRow("unknown failed engine") << "Failed Engines"
                                           << "12"
                                           << "error: failed engine 12 is out of range" << 0;
    QTest::newRow("unknown engine column") << "Trajectory Columns"
                                           << "time  mass  V  qbar  T12"
                                           << "error: trajectory column 'T12' names engine 12" << 0;
    QTest::newRow("unknown column") << "Trajectory Columns"
                                    << "time  mass  V  qbar  mach"
                                    << "error: unknown trajectory column 'mach'" << 0;
    QTest::newRow("wrong column count")
        << "Trajectory Row"
        << "60.0  142578  1100"
        << "error: expected 5 values (one per trajectory column), found 3" << 0;
    QTest::newRow("time not increasing")
        << "Trajectory Row"
        << "99.0  142578  1100  600  -1.0"
        << "error: trajectory time must increase: t = 64 follows t = 99" << 1;
    QTest::newRow("output outside the project")
        << "Output File"
        << "../trim.csv"
        << "error: output file '../trim.csv' must be a relative path" << 0;
  }
  void badInput() {
    QFETCH(QString, label);
    QFETCH(QString, values);
    QFETCH(QString, message);
    QFETCH(int, lineOffset);
    static int serial = 0;
    std::string text = test::readFile(exampleFile("Multi-Eng-RLB.Inp"));
    const size_t trimAt = text.find("TRIM / STATIC PERFORMANCE ANALYSIS ......");
    QVERIFY(trimAt != std::string::npos);
    text = withLine(text, label.toStdString(), values.toStdString(), trimAt);
    const std::string dir = test::freshTempDir("trim_bad_" + std::to_string(++serial));
    const std::string inp = dir + "/Multi-Eng-RLB.Inp";
    test::writeFile(inp, text);
    // The line number of the edited line, counted in the text.
    const size_t at = text.find(label.toStdString(), trimAt);
    const int line =
        1 + lineOffset +
        static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    std::string out, err;
    const std::string csv = dir + "/t.csv";
    QCOMPARE(runCliText({"trim", inp, "--dataset", kNominal, "--csv", csv}, out, err), 1);
    const std::string want = inp + ":" + std::to_string(line) + ": " + message.toStdString();
    QVERIFY2(err.find(want) != std::string::npos, ("want '" + want + "' in:\n" + err).c_str());
    QVERIFY(!fs::exists(csv));
    // Batch: the trim dataset alone fails at the same line and writes neither its CSV nor a .Qdr.
    BatchOptions bo;
    bo.datasets = {kNominal};
    const BatchResult br = runBatch(inp, bo);
    QVERIFY(!br.ok);
    QVERIFY2(br.diagnostics.toString().find(want) != std::string::npos,
             br.diagnostics.toString().c_str());
    QVERIFY(!fs::exists(dir + "/trim_nominal.csv"));
    QVERIFY(!br.saved);
  }

  // Zero yaw limits on every engine: the dataset runs and reports "no authority in yaw". (The
  // example's canted engines also yaw by differential throttle and differential pitch gimbal, and
  // Ixz turns roll moments into yaw acceleration, so this variant mounts the engines along x,
  // takes the throttles away and sets Ixz = 0.)
  void noAuthorityInYawFromDataset() {
    std::string text = test::readFile(exampleFile("Multi-Eng-RLB.Inp"));
    size_t pos = 0;
    for (int k = 0; k < 9; ++k) {
      pos = text.find("Max Deflection Pitch Yaw (deg)", pos);
      const size_t colon = text.find(':', pos), eol = text.find('\n', pos);
      text = text.substr(0, colon + 1) + (k < 3 ? " 10.0  0.0" : " 5.0  0.0") + text.substr(eol);
      pos = eol;
    }
    for (pos = text.find("Mounting Angles Elevation Azimuth"); pos != std::string::npos;
         pos = text.find("Mounting Angles Elevation Azimuth", pos + 1))
      text = withLine(text, "Mounting Angles Elevation Azimuth", "0.0  0.0", pos);
    text = withLine(text, "Moments and Products of Inertia",
                    "6.5E7  3.3E8  3.5E8  0.0  0.0  0.0");  // no Ixz coupling
    for (pos = text.find("Gimbaling Throttling"); pos != std::string::npos;
         pos = text.find("Gimbaling Throttling"))
      text.replace(pos, std::string("Gimbaling Throttling").size(), "Gimbaling");
    const std::string dir = test::freshTempDir("trim_no_yaw");
    test::writeFile(dir + "/v.Inp", text);
    std::string out, err;
    QCOMPARE(runCliText({"trim", dir + "/v.Inp", "--dataset", kNominal, "--json"}, out, err), 0);
    const QJsonObject o = QJsonDocument::fromJson(QByteArray::fromStdString(out)).object();
    QCOMPARE(o["authority"].toObject()["yaw"].toObject()["has_authority"].toBool(), false);
    QCOMPARE(o["authority_ratio"].toObject()["yaw"].toDouble(), 0.0);
    bool noted = false;
    for (const auto& n : o["notes"].toArray())
      noted |= n.toString().startsWith("no authority in yaw");
    QVERIFY2(noted, out.c_str());
  }

  // Vehicle-model notes and warnings at their line, each said once although the vehicle is read
  // by several datasets of the batch (vehicle, mixing logic, actuators, trim); a failed batch says
  // "not changed" once.
  void vehicleWarningsOnce() {
    std::string text = test::readFile(exampleFile("Multi-Eng-RLB.Inp"));
    text = withLine(text, "Sensed Body Axes Accelerations", "0.0  0.0  -10.8");
    text = withLine(text, "Euler Angles Phi Theta Psi", "0.0  58.0  30.0   0.0  0.5  0.0");
    text = withLine(text, "Normal Force Cz_alfa", "-2.6  0.0   0.0  0.0");
    const std::string dir = test::freshTempDir("trim_warnings");
    test::writeFile(dir + "/Multi-Eng-RLB.Inp", text);
    std::string out, err;
    // Ax = 0 with tanks is an error for the model: the batch fails at the vehicle's first use.
    runCliText({"batch", dir + "/Multi-Eng-RLB.Inp", "--dataset",
                "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec", "--dataset",
                "ThVC Mixing Logic, Max-Q", "--dataset", kNominal},
               out, err);
    auto count = [&](const std::string& s) {
      size_t n = 0;
      for (size_t p = err.find(s); p != std::string::npos; p = err.find(s, p + 1)) ++n;
      return n;
    };
    QVERIFY2(count(":30: warning: sensed axial acceleration Ax = 0") == 1, err.c_str());
    QVERIFY2(count("Ax = 0 is probably a value left out") == 1, err.c_str());
    QVERIFY2(count(":32: note: psi0 = 30 deg is informational") == 1, err.c_str());
    QVERIFY2(count(":32: warning: nominal rates q0 = 0.5") == 1, err.c_str());
    QVERIFY2(count(":37: warning: Cz_alfa = -2.6 per deg is implausible") == 1, err.c_str());
    QVERIFY2(count("was not changed") + count("Not saved") == 1, (out + err).c_str());
  }
};

QTEST_GUILESS_MAIN(TestTrimExample)
#include "test_trim_example.moc"
