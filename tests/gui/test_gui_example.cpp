// GUI flow test (offscreen) on the bundled example project data/examples/multi-engine-rlb: the
// Flixan example's story through the real widgets, with scripted Prompter answers and a dialog hook.
//
//   open the project (a scratch copy of the two .Inp files)
//   -> Flight Vehicle State-Space on Multi-Eng-RLB.Inp / .Qdr ("... at Max-Q, T=72 sec")
//   -> Create Mixing Logic/TVC: Acceleration Control (P-dot, Q-dot, R-dot) -> ThVC, saved
//   -> Transfer Functions Interconnection of "Ascent Pitch FCS, High Q_bar": Run, Save in File
//   -> Edit / Process Batch Data Sets (Yes: replace) -> Export Systems to Matlab
//   -> the batch of Eng-Out-RLB.Inp (imports the nominal run's fcs.m and closedloop_sim.m)
//   -> Frequency Control Analysis of "Open-Loop System" with "Open-Loop System, Engine-9 Out"
//
// Assertions are on the data held by the Session's systems file, the dialogs, the viewer tables,
// the plot specs and the margins table (never on pixels).
#include <QDir>
#include <QFile>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "common/option_check.hpp"
#include "analysis_panes.hpp"
#include "dialogs.hpp"
#include "editors.hpp"
#include "main_window.hpp"
#include "plot_pane.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "tf_dialog.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {

const QString kNominalInp = "Multi-Eng-RLB.Inp";
const QString kNominalQdr = "Multi-Eng-RLB.Qdr";
const QString kEngineOutInp = "Eng-Out-RLB.Inp";
const QString kEngineOutQdr = "Eng-Out-RLB.Qdr";
const QString kVehicle = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";
const QString kPitchFcs = "Ascent Pitch FCS, High Q_bar";
constexpr int kLongRunMs = 300000;  // the batch sets include 40 s simulations

QString readText(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll());
}

// Answers the flow's dialogs in order (objectName, action returning the dialog result); an
// unexpected dialog is recorded and rejected.
struct DialogScript {
  std::vector<std::pair<QString, std::function<int(QDialog*)>>> steps;
  QStringList seen, failures;
  int operator()(QDialog* d) {
    seen << d->objectName();
    if (steps.empty()) {
      failures << "unexpected dialog " + d->objectName();
      return QDialog::Rejected;
    }
    auto [name, act] = steps.front();
    steps.erase(steps.begin());
    if (name != d->objectName()) {
      failures << "expected dialog " + name + ", got " + d->objectName();
      return QDialog::Rejected;
    }
    return act(d);
  }
};

std::function<int(QDialog*)> pickFiles(const QString& inp, const QString& qdr) {
  return [inp, qdr](QDialog* d) {
    auto* f = static_cast<FileSelectDialog*>(d);
    return f->selectInp(inp) && f->selectQdr(qdr) ? int(QDialog::Accepted) : int(QDialog::Rejected);
  };
}
std::function<int(QDialog*)> pickDataset(const QString& title) {
  return [title](QDialog* d) {
    auto* f = static_cast<DatasetSelectDialog*>(d);
    return f->selectTitle(title) ? int(DatasetSelectDialog::Run) : int(DatasetSelectDialog::Exit);
  };
}

// "12.34 dB" / "56.7 deg" -> the number.
double leadingNumber(const QString& s) { return s.split(' ').front().toDouble(); }

}  // namespace

class TestGuiExample : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp{QString(MAXQ_TEST_TMP) + "/gui-example-XXXXXX"};
  QString m_project;

  QString file(const QString& name) const { return QDir(m_project).filePath(name); }

  // Runs the current input file's batch set through "Edit / Process Batch Data Sets" (answering
  // Yes to "Execute ... replaced") and returns the run's success flag.
  bool runBatchFromMenu(MainWindow& w, ScriptedPrompter& p) {
    QSignalSpy finished(w.session(), &Session::runFinished);
    p.expectYesNo(true, "Execute the batch set");
    w.action("actBatch")->trigger();
    if (!w.session()->waitForIdle(kLongRunMs)) return false;
    return finished.count() == 1 && finished.at(0).at(0).toBool();
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("MaxQTestExample");
    QCoreApplication::setApplicationName("MaxQTestExample");
    QSettings().clear();
    QVERIFY(m_tmp.isValid());
    m_project = m_tmp.filePath("multi-engine-rlb");
    QVERIFY(QDir().mkpath(m_project));
    const QDir src(QString(MAXQ_EXAMPLES_DIR) + "/multi-engine-rlb");
    for (const QString& f : {kNominalInp, kEngineOutInp})
      QVERIFY2(QFile::copy(src.filePath(f), file(f)), qPrintable(f));
  }

  void flixanFlowOnTheExampleProject() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QCOMPARE(w.session()->inpFiles(), (QStringList{kEngineOutInp, kNominalInp}));
    DialogScript script;
    w.setDialogHook(std::ref(script));

    // ---- Flight Vehicle State-Space ----
    script.steps = {{"fileSelectDialog", pickFiles(kNominalInp, kNominalQdr)},
                    {"datasetSelectDialog", pickDataset(kVehicle)}};
    QVERIFY(w.runProgramFlow("FLIGHT VEHICLE INPUT DATA", "FLIGHT VEHICLE"));
    QVERIFY(w.session()->waitForIdle(kLongRunMs));
    QCOMPARE(QFileInfo(w.session()->inpPath()).fileName(), kNominalInp);
    {
      const StateSpace* v = w.session()->qdr().findSystem(kVehicle.toStdString());
      QVERIFY2(v, w.session()->diagnostics().toString().c_str());
      QCOMPARE(v->nstates(), 32);  // 8 rigid body + 6 tanks x 2 slosh directions x 2
      QCOMPARE(v->ninputs(), 43);  // 9 + 9 deflections, 6 throttles, 9 + 9 TWD, gust
      QCOMPARE(v->noutputs(), 28);
    }
    QVERIFY(QFileInfo(file(kNominalQdr)).size() > 0);

    // ---- Create Mixing Logic/TVC: Acceleration Control P-dot, Q-dot, R-dot -> ThVC ----
    script.steps = {{"fileSelectDialog", pickFiles(kNominalInp, kNominalQdr)},
                    {"datasetSelectDialog", pickDataset(kVehicle)},
                    {"mixingLogicDialog", [](QDialog* d) {
                       auto* m = static_cast<MixingLogicDialog*>(d);
                       MixingDialogOptions o;
                       o.matrixName = "ThVC";
                       o.pdot = o.qdot = o.rdot = true;
                       o.ax = o.ay = o.az = false;
                       m->setOptions(o);
                       return int(validationProblem(m->options()).empty() ? QDialog::Accepted
                                                                          : QDialog::Rejected);
                     }}};
    p.expectYesNo(true, "Save it in systems file");
    QVERIFY(w.mixingLogicFlow());
    QVERIFY(w.session()->waitForIdle(kLongRunMs));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    {
      const NamedMatrix* k = w.session()->qdr().findMatrix("ThVC");
      QVERIFY2(k, w.session()->diagnostics().toString().c_str());
      QCOMPARE(k->value.rows(), 24);  // dpc_1..9, dyc_1..9, thrc_4..9
      QCOMPARE(k->value.cols(), 3);   // roll, pitch, yaw acceleration demands
    }
    Diagnostics d;
    QVERIFY(QdrFile::load(file(kNominalQdr).toStdString(), d).findMatrix("ThVC"));  // saved on disk

    // ---- Transfer Functions Interconnection: Ascent Pitch FCS ----
    int fcsStates = -1, fcsInputs = -1, fcsOutputs = -1;
    script.steps = {{"fileSelectDialog", pickFiles(kNominalInp, kNominalQdr)},
                    {"datasetSelectDialog", pickDataset(kPitchFcs)},
                    {"tfDialog", [&](QDialog* dlg) {
                       auto* tf = static_cast<TfInterconnectionDialog*>(dlg);
                       if (tf->blocks().size() != 4) return int(QDialog::Rejected);
                       if (!tf->run() || !tf->result()) return int(QDialog::Rejected);
                       fcsStates = tf->result()->nstates();
                       fcsInputs = tf->result()->ninputs();
                       fcsOutputs = tf->result()->noutputs();
                       return int(tf->saveInSystemsFile() ? QDialog::Accepted : QDialog::Rejected);
                     }}};
    QVERIFY(w.transferFunctionsFlow());
    QVERIFY2(script.failures.isEmpty(), qPrintable(script.failures.join("\n")));
    QCOMPARE(fcsStates, 5);  // MQHP 1 + MNZ_LAG 1 + MRO 2 + integrator 1
    QCOMPARE(fcsInputs, 3);  // theta_err, q, Nz
    QCOMPARE(fcsOutputs, 1);
    QVERIFY(w.session()->qdr().findSystem(kPitchFcs.toStdString()));

    // ---- Edit / Process Batch Data Sets: the whole nominal batch, replacing ----
    QVERIFY2(runBatchFromMenu(w, p), w.session()->diagnostics().toString().c_str());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    for (const char* f : {"vehicle.m", "ThVC.mat", "fcs.m", "openloop.m", "closedloop.m",
                          "closedloop_sim.m", "sim_nominal.csv"})
      QVERIFY2(QFileInfo(file(f)).size() > 0, f);
    QVERIFY(w.session()->qdr().findSystem("Open-Loop System"));
    QVERIFY(w.session()->qdr().findSystem("Closed-Loop Simulation"));
    {
      const StateSpace* v =
          w.session()->qdr().findSystem(kVehicle.toStdString());  // replaced, same sizes
      QVERIFY(v);
      QCOMPARE(v->nstates(), 32);
      const NamedMatrix* k = w.session()->qdr().findMatrix("ThVC");
      QVERIFY(k);
      QCOMPARE(k->value.rows(), 24);
      QCOMPARE(k->value.cols(), 3);
    }

    // ---- Export Systems to Matlab: the pitch FCS as a function m-file ----
    script.steps = {{"exportMatlabDialog", [](QDialog* dlg) {
                       auto* e = static_cast<ExportMatlabDialog*>(dlg);
                       ExportMatlabOptions o;
                       o.item = ExportMatlabOptions::Item::System;
                       o.format = ExportMatlabOptions::Format::FunctionMFile;
                       o.name = kPitchFcs.toStdString();
                       o.fileName = "pitch_fcs";
                       e->setOptions(o);
                       return int(validationProblem(e->options()).empty() ? QDialog::Accepted
                                                                          : QDialog::Rejected);
                     }}};
    QVERIFY(w.exportMatlabFlow());
    QVERIFY(w.session()->waitForIdle(kLongRunMs));
    const QString m = readText(file("pitch_fcs.m"));
    QVERIFY2(m.contains("function [A,B,C,D] = pitch_fcs"), qPrintable(m.left(200)));

    // ---- the engine-out batch (imports fcs.m and closedloop_sim.m of the nominal run) ----
    script.steps = {{"fileSelectDialog", pickFiles(kEngineOutInp, kEngineOutQdr)}};
    QVERIFY(w.selectFilesFlow());
    QCOMPARE(QFileInfo(w.session()->inpPath()).fileName(), kEngineOutInp);
    QVERIFY2(runBatchFromMenu(w, p), w.session()->diagnostics().toString().c_str());
    QVERIFY(w.session()->qdr().findSystem("Open-Loop System, Engine-9 Out"));
    QVERIFY(w.session()->qdr().findMatrix("ThVC_eo"));
    QVERIFY(QFileInfo(file("sim_engine_out.csv")).size() > 0);

    // The closed loops are stable: every eigenvalue in the viewer has Re < 0.
    QdrViewer* viewer = w.openQdrViewer();
    QVERIFY(viewer->showEntry("Closed-Loop Simulation, Engine-9 Out"));
    QTableWidget* eig = viewer->table("Eigenvalues");
    QVERIFY(eig->rowCount() > 32);
    double maxRe = -1e300;
    for (int r = 0; r < eig->rowCount(); ++r)
      maxRe = std::max(maxRe, eig->item(r, 0)->text().toDouble());
    qInfo("engine-out closed loop: %d poles, max Re = %.4g", eig->rowCount(), maxRe);
    QVERIFY2(maxRe < 0, qPrintable(QString::number(maxRe)));

    // ---- Frequency Control Analysis: nominal with the engine-out system overlaid ----
    script.steps = {{"fileSelectDialog", pickFiles(kNominalInp, kNominalQdr)}};
    QVERIFY(w.selectFilesFlow());
    // The FREQUENCY CONTROL ANALYSIS datasets of the two input files are offered, preselected in
    // order (nominal, then the engine-out overlay); legends are their configuration names.
    const QString nominalCase =
        "Nominal (9 engines): dataset 'Stability Analysis' of Multi-Eng-RLB.Inp";
    const QString engineOutCase =
        "Engine 9 out (8 engines): dataset 'Stability Analysis, Engine-9 Out' of Eng-Out-RLB.Inp";
    p.expectChoice(nominalCase, "Configuration to analyse");
    p.expectYesNo(true, "Overlay");
    p.expectChoice(engineOutCase, "Configuration to overlay");
    const int defaultsBefore = static_cast<int>(p.choiceDefaults().size());
    QVERIFY(w.frequencyAnalysisFlow());
    QVERIFY(w.session()->waitForIdle(kLongRunMs));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
    QCOMPARE(p.choiceDefaults().mid(defaultsBefore), (QStringList{nominalCase, engineOutCase}));
    FrequencyAnalysisPane* pane = w.lastAnalysis();
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    QCOMPARE(pane->axisCount(), 3);
    const LoopAnalysisSpec defaults;
    const QStringList axes{"Roll", "Pitch", "Yaw"};
    for (int a = 0; a < 3; ++a) {
      QCOMPARE(pane->tabs()->tabText(a), axes[a]);
      const plot::PlotSpec& spec = pane->nicholsPane(a)->spec();
      QCOMPARE(spec.panels.size(), size_t(1));
      QCOMPARE(spec.panels[0].dataCurveCount(), 2);  // nominal + engine 9 out
      const auto drawn = pane->nicholsPane(a)->drawn();
      QCOMPARE(drawn.size(), size_t(1));
      int loci = 0;
      for (int n : drawn[0].pointCounts) loci += n == defaults.grid.points;
      QCOMPARE(loci, 2);
      // The chart's phase window holds every locus point inside its magnitude window (the loci
      // of this open-loop unstable vehicle live on the 0..360 deg branch in roll and pitch).
      const plot::PlotPanel& panel = spec.panels[0];
      int outside = 0;
      for (const plot::PlotCurve& c : panel.curves)
        if (c.role == plot::CurveRole::Data)
          for (size_t k = 0; k < c.x.size(); ++k)
            if (c.y[k] >= panel.y.lo && c.y[k] <= panel.y.hi &&
                (c.x[k] < panel.x.lo || c.x[k] > panel.x.hi))
              ++outside;
      QVERIFY2(outside == 0,
               qPrintable(QString("%1: %2 locus points outside the phase window [%3, %4]")
                              .arg(axes[a])
                              .arg(outside)
                              .arg(panel.x.lo)
                              .arg(panel.x.hi)));
      QTableWidget* t = pane->marginTable(a);
      for (const QString& cs :
           {QString("Nominal (9 engines)"), QString("Engine 9 out (8 engines)")}) {
        int gms = 0, pms = 0;
        bool stable = false;
        double minAbsGm = 1e300, minPm = 1e300;
        for (int r = 0; r < t->rowCount(); ++r) {
          if (t->item(r, 0)->text() != cs) continue;
          const QString kind = t->item(r, 1)->text(), value = t->item(r, 2)->text();
          const QString where = axes[a] + " " + cs + ": " + kind + " " + value;
          if (kind == "closed loop") stable = value == "stable";
          if (kind.startsWith("gain margin")) {
            ++gms;
            QVERIFY2(std::abs(leadingNumber(value)) >= 6.0, qPrintable(where));
            minAbsGm = std::min(minAbsGm, std::abs(leadingNumber(value)));
          }
          if (kind == "phase margin") {
            ++pms;
            QVERIFY2(leadingNumber(value) >= 30.0, qPrintable(where));
            minPm = std::min(minPm, leadingNumber(value));
          }
        }
        qInfo("%s %s: %d gain margins (min |GM| %.2f dB), %d phase margins (min %.2f deg), %s",
              qPrintable(axes[a]), qPrintable(cs), gms, minAbsGm, pms, minPm,
              stable ? "stable" : "UNSTABLE");
        QVERIFY2(stable, qPrintable(axes[a] + " " + cs + " closed loop not stable"));
        QVERIFY2(gms >= 2,
                 qPrintable(axes[a] + " " + cs + ": lower and upper gain margins expected"));
        QVERIFY2(pms >= 1, qPrintable(axes[a] + " " + cs + ": no phase margin"));
      }
    }

    // ---- Time Simulation of the engine-9 failure SIMULATION dataset: the Flixan example's figures ----
    const QString failure =
        "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg";
    QFile::remove(file("sim_engine_out.csv"));
    script.steps = {{"fileSelectDialog", pickFiles(kEngineOutInp, kEngineOutQdr)},
                    {"datasetSelectDialog", pickDataset(failure)}};
    p.expectYesNo(true, "Overlay a run");
    p.expectFile(file(kNominalInp));
    p.expectChoice("Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg",
                   "Overlay run");
    p.expectText("nominal", "Legend");
    const int before = w.tabs()->count();
    QVERIFY(w.timeSimulationFlow());
    QVERIFY(w.session()->waitForIdle(kLongRunMs));
    QVERIFY2(w.tabs()->count() == before + 2, w.session()->diagnostics().toString().c_str());
    auto* vehiclePane = qobject_cast<PlotPane*>(w.tabs()->widget(before));
    auto* controlsPane = qobject_cast<PlotPane*>(w.tabs()->widget(before + 1));
    QVERIFY(vehiclePane && controlsPane);
    const plot::PlotSpec& vs = vehiclePane->spec();
    QCOMPARE(vs.panels.size(), size_t(4));  // attitudes, rates, alpha/beta, accelerometers
    QCOMPARE(vs.panels[0].y.label, std::string("(deg)"));
    QCOMPARE(vs.panels[0].curves.size(), size_t(6));  // phi, theta, psi of both runs
    const plot::PlotCurve& theta = vs.panels[0].curves.at(1);
    const plot::PlotCurve& thetaNominal = vs.panels[0].curves.at(4);
    QCOMPARE(theta.name, std::string("theta (Eng-Out-RLB)"));
    QCOMPARE(thetaNominal.name, std::string("theta (nominal)"));
    QVERIFY(thetaNominal.line == plot::LineStyle::Dashed && theta.color == thetaNominal.color);
    QCOMPARE(theta.x.size(), size_t(8001));
    QVERIFY2(std::abs(theta.y.back() - 2.0) < 0.3,
             qPrintable(QString::number(theta.y.back())));  // +2 deg command
    double sameBefore8 = 0, differAfter8 = 0;  // one simulation until the failure at 8 s
    for (size_t k = 0; k < theta.x.size(); ++k) {
      const double e = std::abs(theta.y[k] - thetaNominal.y[k]);
      if (theta.x[k] < 7.999)
        sameBefore8 = std::max(sameBefore8, e);
      else
        differAfter8 = std::max(differAfter8, e);
    }
    QVERIFY2(sameBefore8 < 1e-9, qPrintable(QString::number(sameBefore8)));
    QVERIFY2(differAfter8 > 1e-4, qPrintable(QString::number(differAfter8)));
    const plot::PlotSpec& cs = controlsPane->spec();
    QCOMPARE(cs.panels.size(), size_t(3));  // engine 9 gimbals, engine 4 gimbals, throttles
    const plot::PlotCurve& thr9 = cs.panels[2].curves.at(1);
    QCOMPARE(thr9.name, std::string("thr_9 (Eng-Out-RLB)"));
    QVERIFY2(std::abs(thr9.y.back()) < 1e-4,
             qPrintable(QString::number(thr9.y.back())));  // engine 9 idles
    double before8 = 0;
    for (size_t k = 0; k < thr9.x.size() && thr9.x[k] < 8.0; ++k)
      before8 = std::max(before8, std::abs(thr9.y[k]));
    QVERIFY(before8 > 1e-3);  // it throttled before the failure
    QVERIFY(QFileInfo(file("sim_engine_out.csv")).size() >
            0);  // the dataset's Output File, as in batch
    QVERIFY2(script.failures.isEmpty(), qPrintable(script.failures.join("\n")));
    QVERIFY2(p.errors().isEmpty(), qPrintable(p.errors().join("\n")));
  }
};

QTEST_MAIN(TestGuiExample)
#include "test_gui_example.moc"
