// The one-dialog forms of Closed-Loop Singular Values and Closed-Loop Time Response (issue 12,
// item 11), offscreen, asserting on widget state and on the plotted data:
//  * a bad frequency grid, time span or step is rejected in place: OK disabled, a message naming
//    the field, the value and the rule; a rejected dialog runs nothing;
//  * a scripted sigma run plots exactly the core's sigma() of the chosen channels on the chosen
//    grid (x and 20 log10 of each singular value, bit for bit);
//  * a scripted step run plots exactly the core's simulate() of a step in each chosen input,
//    recording the chosen outputs (one run per input).
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "analysis/bode.hpp"
#include "linear/state_space.hpp"
#include "main_window.hpp"
#include "plot_pane.hpp"
#include "prompter.hpp"
#include "response_dialogs.hpp"
#include "session.hpp"
#include "sim/simulator.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {

// A coupled 3-input, 2-output system with distinct dynamics in every channel.
StateSpace coupled() {
  Eigen::MatrixXd A(3, 3), B(3, 3), C(2, 3), D = Eigen::MatrixXd::Zero(2, 3);
  A << -1, 2, 0, -2, -1, 0.5, 0, -0.3, -4;
  B << 1, 0, 0.5, 0, 2, 0, 0.2, 0, 1;
  C << 1, 0, 1, 0, 1, -0.5;
  StateSpace s = makeStateSpace(A, B, C, D, "Coupled Closed Loop");
  s.inputs = {{"u1", "rad"}, {"u2", "rad"}, {"u3", "rad"}};
  s.outputs = {{"y1", "rad"}, {"y2", "rad/s"}};
  return s;
}

void setField(QLineEdit* e, const QString& text) {
  e->selectAll();
  QTest::keyClicks(e, text);  // as a user types: textChanged after every key
}

}  // namespace

class TestGuiResponseDialogs : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp;
  QString m_project;

  void openProject(MainWindow& w) {
    QVERIFY(w.openProject(m_project));
    QCOMPARE(QFileInfo(w.session()->qdrPath()).fileName(), QString("Test.Qdr"));
    QVERIFY(w.session()->qdr().findSystem("Coupled Closed Loop"));
  }

 private slots:
  void initTestCase() {
    QVERIFY(m_tmp.isValid());
    m_project = m_tmp.filePath("project");
    QVERIFY(QDir().mkpath(m_project));
    QdrFile q;
    q.putSystem(coupled(), false);
    Diagnostics d;
    QVERIFY(q.save(QDir(m_project).filePath("Test.Qdr").toStdString(), d));
  }

  // Sigma: the grid is checked as it is typed; OK is disabled while it is invalid.
  void sigmaDialogRejectsBadGridInPlace() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    openProject(w);
    SigmaDialog dlg(w.systemSignals());
    QCOMPARE(dlg.systemBox()->currentText(), QString("Coupled Closed Loop"));
    QCOMPARE(dlg.inputList()->count(), 3);
    QCOMPARE(dlg.inputList()->item(0)->text(), QString("u1 (rad)"));
    QCOMPARE(dlg.outputList()->count(), 2);
    QVERIFY(dlg.okButton()->isEnabled());  // the defaults: every channel, logspace(-4, 2.5, 25000)
    QVERIFY(dlg.errorText().isEmpty());
    setField(dlg.wminEdit(), "1e-3x");
    QVERIFY(!dlg.okButton()->isEnabled());
    QCOMPARE(dlg.errorText(), QString("wmin = '1e-3x': must be a number"));
    setField(dlg.wminEdit(), "500");
    QVERIFY(!dlg.okButton()->isEnabled());
    QVERIFY2(dlg.errorText().startsWith("wmax = 316.2277660168") &&
                 dlg.errorText().contains(": must be > wmin = 500 rad/s and finite"),
             qPrintable(dlg.errorText()));
    setField(dlg.wminEdit(), "-1");
    QVERIFY2(dlg.errorText().startsWith("wmin = -1: must be > 0 rad/s"),
             qPrintable(dlg.errorText()));
    setField(dlg.wminEdit(), "0.01");
    QVERIFY(dlg.okButton()->isEnabled());
    setField(dlg.pointsEdit(), "1");
    QVERIFY(!dlg.okButton()->isEnabled());
    QCOMPARE(dlg.errorText(),
             QString("points = 1: must be between 2 and 10000000 (docs/limits.md)"));
    setField(dlg.pointsEdit(), "2.5");
    QCOMPARE(dlg.errorText(), QString("points = '2.5': must be a whole number"));
    setField(dlg.pointsEdit(), "200");
    QVERIFY(dlg.okButton()->isEnabled());
    dlg.outputList()->clearSelection();
    QVERIFY(!dlg.okButton()->isEnabled());
    QCOMPARE(dlg.errorText(), QString("outputs = [0 values]: must hold at least one output"));
    dlg.outputList()->item(1)->setSelected(true);
    QVERIFY(dlg.okButton()->isEnabled());
    QVERIFY(dlg.errorText().isEmpty());

    // Through the menu flow: a dialog left invalid cannot be accepted; nothing runs.
    const int tabs = w.tabs()->count();
    bool sawDisabled = false;
    w.setDialogHook([&](QDialog* d) {
      auto* s = qobject_cast<SigmaDialog*>(d);
      if (!s) return int(QDialog::Rejected);
      setField(s->wmaxEdit(), "0");
      sawDisabled =
          !s->okButton()->isEnabled() && s->errorText().startsWith("wmax = 0: must be > wmin");
      return int(s->okButton()->isEnabled() ? QDialog::Accepted : QDialog::Rejected);
    });
    QVERIFY(!w.sigmaFlow());
    QVERIFY(sawDisabled);
    QVERIFY(!w.session()->isBusy());
    QCOMPARE(w.tabs()->count(), tabs);
    QVERIFY(p.messages().empty());
  }

  // Sigma: a scripted run plots the core's sigma() of the chosen channels on the chosen grid.
  void sigmaRunEqualsCoreSigma() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    openProject(w);
    w.setDialogHook([](QDialog* d) {
      auto* s = qobject_cast<SigmaDialog*>(d);
      if (!s) return int(QDialog::Rejected);
      s->inputList()->item(1)->setSelected(false);  // u1 and u3
      setField(s->wminEdit(), "0.01");
      setField(s->wmaxEdit(), "100");
      setField(s->pointsEdit(), "301");
      return int(s->okButton()->isEnabled() ? QDialog::Accepted : QDialog::Rejected);
    });
    QVERIFY(w.sigmaFlow());
    QVERIFY(w.session()->waitForIdle());
    auto* pane = qobject_cast<PlotPane*>(w.tabs()->currentWidget());
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    const SigmaData truth = sigma(selectOutputs(selectInputs(coupled(), {0, 2}), {0, 1}),
                                  logspace(std::log10(0.01), std::log10(100.0), 301));
    const plot::PlotSpec& spec = pane->spec();
    QCOMPARE(spec.kind, plot::PlotKind::Sigma);
    QCOMPARE(spec.panels.size(), size_t(1));
    QCOMPARE(spec.panels[0].dataCurveCount(), 2);  // min(2 outputs, 2 inputs)
    QVERIFY(spec.title.find("u1 u3 -> y1 y2") != std::string::npos);
    for (int k = 0; k < 2; ++k) {
      const plot::PlotCurve& c = spec.panels[0].curves.at(static_cast<size_t>(k));
      QCOMPARE(c.x.size(), size_t(301));
      QVERIFY(c.x == truth.w);
      for (size_t i = 0; i < c.x.size(); ++i)
        QVERIFY2(c.y[i] == 20.0 * std::log10(truth.sv(k, static_cast<int>(i))),
                 qPrintable(QString("sv %1 at %2").arg(k).arg(i)));
    }
    QCOMPARE(truth.w.front(), 0.01);
    QVERIFY(std::abs(truth.w.back() - 100.0) < 1e-12);
    // The next dialog starts from these options.
    SigmaOptions seen;
    w.setDialogHook([&](QDialog* d) {
      if (auto* s = qobject_cast<SigmaDialog*>(d)) seen = s->options();
      return int(QDialog::Rejected);
    });
    QVERIFY(!w.sigmaFlow());
    QCOMPARE(seen.grid.points, 301);
    QCOMPARE(seen.grid.wmin, 0.01);
    QCOMPARE(seen.inputs, (std::vector<std::string>{"u1", "u3"}));
    QVERIFY2(p.failures().isEmpty() && p.messages().empty(), qPrintable(p.failures().join("\n")));
  }

  // Step response: bad span or step rejected in place; a scripted run plots the core's simulate()
  // of a step in each chosen input (the others at 0), recording the chosen outputs.
  void stepDialogRejectsInPlaceAndRunEqualsCoreSimulate() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    openProject(w);
    {
      StepResponseDialog dlg(w.systemSignals());
      QCOMPARE(dlg.inputList()->selectedItems().size(), 1);  // the first input by default
      QVERIFY(dlg.okButton()->isEnabled());
      setField(dlg.tEndEdit(), "0");
      QVERIFY(!dlg.okButton()->isEnabled());
      QVERIFY2(dlg.errorText().startsWith("tEnd = 0: must be > 0 s"), qPrintable(dlg.errorText()));
      setField(dlg.tEndEdit(), "2");
      setField(dlg.dtEdit(), "3");
      QVERIFY(!dlg.okButton()->isEnabled());
      QCOMPARE(dlg.errorText(), QString("dt = 3: must be > 0 and <= tEnd = 2 s"));
      setField(dlg.dtEdit(), "1e-7");
      QVERIFY2(dlg.errorText().startsWith("dt = 1e-07: must give at most 1000000 output rows"),
               qPrintable(dlg.errorText()));
      setField(dlg.dtEdit(), "0.01");
      setField(dlg.amplitudeEdit(), "0");
      QVERIFY(!dlg.okButton()->isEnabled());
      QVERIFY2(dlg.errorText().startsWith("amplitude = 0: must be a finite, nonzero number"),
               qPrintable(dlg.errorText()));
      setField(dlg.amplitudeEdit(), "0.5");
      QVERIFY(dlg.okButton()->isEnabled());
    }
    w.setDialogHook([](QDialog* d) {
      auto* s = qobject_cast<StepResponseDialog*>(d);
      if (!s) return int(QDialog::Rejected);
      s->inputList()->item(2)->setSelected(true);    // u1 and u3
      s->outputList()->item(0)->setSelected(false);  // y2 only
      setField(s->amplitudeEdit(), "0.5");
      setField(s->tEndEdit(), "3");
      setField(s->dtEdit(), "0.005");
      return int(s->okButton()->isEnabled() ? QDialog::Accepted : QDialog::Rejected);
    });
    QVERIFY(w.simulationFlow());
    QVERIFY(w.session()->waitForIdle());
    auto* pane = qobject_cast<PlotPane*>(w.tabs()->currentWidget());
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    const plot::PlotSpec& spec = pane->spec();
    QCOMPARE(spec.kind, plot::PlotKind::TimeHistory);
    QCOMPARE(spec.panels.size(), size_t(1));       // y2
    QCOMPARE(spec.panels[0].dataCurveCount(), 2);  // one run per stepped input
    const char* stepped[2] = {"u1", "u3"};
    for (int k = 0; k < 2; ++k) {
      SimScenario sc;
      SimPhase ph;
      ph.plant = coupled();
      sc.phases.push_back(ph);
      sc.inputs[stepped[k]] = InputSignal::step(0.5, 0.0);
      sc.tEnd = 3.0;
      sc.record = {"y2"};
      SimOptions so;
      so.outputInterval = 0.005;
      const SimResult truth = simulate(sc, so);
      const plot::PlotCurve& c = spec.panels[0].curves.at(static_cast<size_t>(k));
      QCOMPARE(c.name, "y2 (step in " + std::string(stepped[k]) + ")");
      QCOMPARE(c.x.size(), size_t(truth.t.size()));
      QCOMPARE(c.x.size(), size_t(601));
      for (size_t i = 0; i < c.x.size(); ++i) {
        QVERIFY(c.x[i] == truth.t(static_cast<int>(i)));
        QVERIFY2(c.y[i] == truth.y(static_cast<int>(i), 0),
                 qPrintable(QString("run %1 row %2").arg(k).arg(i)));
      }
    }
    // Not trivially equal: the two runs differ, and y2 moves.
    const auto& a = spec.panels[0].curves[0].y;
    const auto& b = spec.panels[0].curves[1].y;
    QVERIFY(std::abs(a.back() - b.back()) > 1e-3);
    QVERIFY(std::abs(a.back()) > 1e-3);
    QVERIFY2(p.failures().isEmpty() && p.messages().empty(), qPrintable(p.failures().join("\n")));
  }
};

QTEST_MAIN(TestGuiResponseDialogs)
#include "test_gui_response_dialogs.moc"
