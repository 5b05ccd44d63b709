// The systems viewer (issue 12, item 10): readable numbers (6 significant digits; full precision
// on demand, reading back the stored doubles exactly), headers never clipped, eigenvalues sorted by
// frequency with frequency and damping columns from the core's poleTable.
#include <QCheckBox>
#include <QDir>
#include <QHeaderView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "editors.hpp"
#include "linear/state_space.hpp"
#include "main_window.hpp"
#include "prompter.hpp"
#include "session.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {
// s^2 + 2 zeta wn s + wn^2 (wn = 3, zeta = 0.2) beside a real pole at -0.5: poles sorted by wn are
// -0.5, then -0.6 +- 2.939j. A(1, 1) = -1.2 and B hold values that 6 digits cannot show exactly.
StateSpace viewed() {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3), B(3, 1), C = Eigen::MatrixXd::Zero(1, 3),
                  D = Eigen::MatrixXd::Zero(1, 1);
  A(0, 0) = 0;  // companion block in states 1, 2 (the real pole first in state order)
  A(0, 1) = 1;
  A(1, 0) = -9;
  A(1, 1) = -2 * 0.2 * 3;
  A(2, 2) = -0.5;
  B << std::acos(-1.0), 1.0 / 3.0, 2.0;
  C(0, 0) = 1;
  StateSpace s = makeStateSpace(A, B, C, D, "Viewed System");
  s.states = {{"theta_error_integral_long_name", "rad"}, {"q", "rad/s"}, {"x", ""}};
  s.inputs = {{"a_rather_long_input_name_for_the_header", "rad"}};
  s.outputs = {{"y", "rad"}};
  return s;
}
}  // namespace

class TestGuiSystemsViewer : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp;

 private slots:
  void readableNumbersSortedPolesHeadersVisible() {
    const QString project = m_tmp.filePath("project");
    QVERIFY(QDir().mkpath(project));
    QdrFile q;
    q.putSystem(viewed(), false);
    Diagnostics d;
    QVERIFY(q.save(QDir(project).filePath("V.Qdr").toStdString(), d));
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(project));
    QdrViewer* v = w.openQdrViewer();
    v->resize(900, 600);
    QVERIFY(v->showEntry("Viewed System"));
    QVERIFY(!v->fullPrecision());
    const StateSpace& s = *w.session()->qdr().findSystem("Viewed System");
    // 6 significant digits.
    QCOMPARE(v->table("B")->item(0, 0)->text(), QString("3.14159"));
    QCOMPARE(v->table("B")->item(1, 0)->text(), QString("0.333333"));
    QCOMPARE(v->table("A")->item(1, 1)->text(), QString("-1.2"));
    // Eigenvalues by frequency: -0.5 (wn 0.5, zeta 1), then the pair, +j first (wn 3, zeta 0.2).
    QTableWidget* eig = v->table("Eigenvalues");
    QCOMPARE(eig->rowCount(), 3);
    QCOMPARE(eig->horizontalHeaderItem(2)->text(), QString("Frequency (rad/s)"));
    QCOMPARE(eig->horizontalHeaderItem(3)->text(), QString("Damping"));
    QCOMPARE(eig->item(0, 0)->text(), QString("-0.5"));
    QCOMPARE(eig->item(0, 2)->text(), QString("0.5"));
    QCOMPARE(eig->item(0, 3)->text(), QString("1"));
    for (int r : {1, 2}) {
      QCOMPARE(eig->item(r, 0)->text(), QString("-0.6"));
      QCOMPARE(eig->item(r, 2)->text(), QString("3"));
      QCOMPARE(eig->item(r, 3)->text(), QString("0.2"));
    }
    QVERIFY(eig->item(1, 1)->text().toDouble() > 0);
    QVERIFY(eig->item(2, 1)->text().toDouble() < 0);
    QCOMPARE(eig->item(1, 1)->text(), QString::number(3 * std::sqrt(0.96), 'g', 6));
    // Headers are not clipped: every column at least as wide as its header text needs.
    for (const char* which : {"A", "B", "Eigenvalues", "Definitions"}) {
      QTableWidget* t = v->table(which);
      for (int j = 0; j < t->columnCount(); ++j)
        QVERIFY2(t->columnWidth(j) >= t->horizontalHeader()->sectionSizeHint(j),
                 qPrintable(QString("%1 column %2: %3 < %4")
                                .arg(which)
                                .arg(j)
                                .arg(t->columnWidth(j))
                                .arg(t->horizontalHeader()->sectionSizeHint(j))));
    }
    QVERIFY(v->table("B")->columnWidth(0) > v->table("B")->fontMetrics().horizontalAdvance(
                                                "a_rather_long_input_name_for_the_header"));
    // Full precision on demand: the cells read back as the stored doubles, bit for bit.
    v->fullPrecisionBox()->setChecked(true);
    QVERIFY(v->fullPrecision());
    for (int i = 0; i < 3; ++i) QCOMPARE(v->table("B")->item(i, 0)->text().toDouble(), s.B(i, 0));
    QCOMPARE(v->table("B")->item(0, 0)->text(), QString("3.141592653589793"));
    QCOMPARE(v->table("A")->item(1, 1)->text().toDouble(), s.A(1, 1));
    QCOMPARE(v->table("Eigenvalues")->rowCount(), 3);
    v->fullPrecisionBox()->setChecked(false);
    QCOMPARE(v->table("B")->item(0, 0)->text(), QString("3.14159"));
    QVERIFY(p.failures().isEmpty());
  }
};

QTEST_MAIN(TestGuiSystemsViewer)
#include "test_gui_systems_viewer.moc"
