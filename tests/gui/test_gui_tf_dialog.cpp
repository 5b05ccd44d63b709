// The Transfer Functions Interconnection dialog shows what the original program showed (issue 12,
// item 10): the signal names in the connection tables, and each TF's coefficients in an editable
// table. Run on the bundled example's "Ascent Pitch FCS, High Q_bar" (data/examples/
// multi-engine-rlb/Multi-Eng-RLB.Inp, a copy in a scratch folder). The expected names and numbers
// are read from the file's text by this test (not through the core's parser); the edited system's
// response is computed here by hand from the edited polynomials.
#include <QDir>
#include <QFile>
#include <QRegularExpression>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <complex>
#include <map>

#include "linear/transfer_function.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "tf_dialog.hpp"

using namespace maxq;
using namespace maxq::gui;
using cd = std::complex<double>;
using D = TfInterconnectionDialog;

namespace {
const QString kInp = "Multi-Eng-RLB.Inp";
const QString kKeyword = "SYSTEM OF TRANSFER FUNCTIONS";
const QString kPitchFcs = "Ascent Pitch FCS, High Q_bar";

QString readText(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

// The pitch FCS dataset's lines, as text, from the example file.
QStringList pitchFcsLines(const QString& fileText) {
  const QStringList all = fileText.split('\n');
  const int title = all.indexOf(kPitchFcs);
  QStringList out;
  for (int i = title + 1; i < all.size() && !all[i].startsWith("---"); ++i) out << all[i];
  return out;
}

double dot(const QString& s) { return s.trimmed().toDouble(); }

// Numbers of "label : a b c".
std::vector<double> valuesOf(const QString& line) {
  std::vector<double> v;
  for (const QString& t : line.mid(line.lastIndexOf(':') + 1).split(' ', Qt::SkipEmptyParts))
    v.push_back(dot(t));
  return v;
}

cd poly(const std::vector<double>& p, cd s) {
  cd v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}

// Input 3 (Nz) -> Output 1 of the pitch FCS: -1.8 MRO(s) (-0.001) MNZ_LAG(s) (the example's
// wiring: Input 3 -> TF 2, TF 2 -> TF 3 gain -0.001, TF 3 -> Output 1 gain -1.8).
cd nzChannel(const std::vector<double>& mnzNum, const std::vector<double>& mnzDen, cd s) {
  const cd mro = 196.0 / poly({1.0, 16.8, 196.0}, s);
  return -1.8 * mro * -0.001 * poly(mnzNum, s) / poly(mnzDen, s);
}

QStringList column(QTableWidget* t, int c) {
  QStringList out;
  for (int r = 0; r < t->rowCount(); ++r) out << t->item(r, c)->text();
  return out;
}
}  // namespace

class TestGuiTfDialog : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp;
  int m_projects = 0;

  // A fresh copy of the example project; returns its folder.
  QString copyExample() {
    const QString dir = m_tmp.filePath(QString("project%1").arg(++m_projects));
    if (!QDir().mkpath(dir)) return {};
    const QDir src(QString(MAXQ_EXAMPLES_DIR) + "/multi-engine-rlb");
    if (!QFile::copy(src.filePath(kInp), QDir(dir).filePath(kInp))) return {};
    return dir;
  }
  bool open(Session& s, const QString& dir) {
    return s.openProject(dir) && s.selectFiles(kInp, s.pairedQdrName(kInp));
  }

 private slots:
  void initTestCase() { QVERIFY(m_tmp.isValid()); }

  // Names from the dataset's "Input i Name :" / "Output j Name :" lines and TF titles in the From
  // and To cells; added and modified rows get them too; renaming an input renames its cells.
  void connectionTablesShowTheSignalNames() {
    const QString dir = copyExample();
    QVERIFY(!dir.isEmpty());
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(open(s, dir));
    const Dataset* ds = s.dataset(kKeyword, kPitchFcs);
    QVERIFY(ds);
    D dlg(&s, *ds);
    QVERIFY2(dlg.parseProblems().isEmpty(), qPrintable(dlg.parseProblems()));
    QCOMPARE(dlg.tabs()->currentIndex(), int(D::InputsToTf));  // the first tab with connections

    // The expected cells, from the file's text.
    const QStringList lines = pitchFcsLines(readText(QDir(dir).filePath(kInp)));
    QVERIFY(lines.size() > 20);
    std::map<QString, QString>
        names;  // "Input 2" -> "q", "TF 1" -> "MQHP", "Output 1" -> "qdot_cmd"
    static const QRegularExpression def(
        R"(^\s*(Input|Output)\s+(\d+)\s+Name\s*:\s*(.*?)\s*(\([^()]*\))?\s*$)");
    static const QRegularExpression tf(R"(^\s*TF\s+(\d+)\s*:\s*(\S+)\s*$)");
    for (const QString& l : lines) {
      if (auto m = def.match(l); m.hasMatch())
        names[m.captured(1) + " " + m.captured(2)] = m.captured(3);
      if (auto m = tf.match(l); m.hasMatch()) names["TF " + m.captured(1)] = m.captured(2);
    }
    QCOMPARE(names.size(), size_t(8));  // 3 inputs, 4 TFs, 1 output
    static const QRegularExpression conn(
        R"(^\s*(Input|TF)\s+(\d+)\s*(\{[^}]*\})?\s*->\s*(TF|Output)\s+(\d+)\s*(\{[^}]*\})?\s*,)");
    QStringList expected, shown;
    for (const QString& l : lines)
      if (auto m = conn.match(l); m.hasMatch()) {
        const QString from = m.captured(1) + " " + m.captured(2),
                      to = m.captured(4) + " " + m.captured(5);
        expected << from + " {" + names[from] + "} -> " + to + " {" + names[to] + "}";
      }
    QCOMPARE(expected.size(), 9);
    for (D::Tab t : {D::InputsToTf, D::TfToTf, D::TfToOutput, D::Direct})
      for (int r = 0; r < dlg.table(t)->rowCount(); ++r)
        shown << dlg.table(t)->item(r, 0)->text() + " -> " + dlg.table(t)->item(r, 1)->text();
    expected.sort();
    shown.sort();
    QCOMPARE(shown, expected);
    // As the original program showed them.
    QCOMPARE(dlg.table(D::InputsToTf)->item(0, 0)->text(), QString("Input 2 {q}"));
    QCOMPARE(dlg.table(D::InputsToTf)->item(0, 1)->text(), QString("TF 1 {MQHP}"));
    QCOMPARE(dlg.table(D::TfToOutput)->item(0, 0)->text(), QString("TF 3 {MRO}"));
    QCOMPARE(dlg.table(D::TfToOutput)->item(0, 1)->text(), QString("Output 1 {qdot_cmd}"));
    QCOMPARE(dlg.table(D::TfToTf)->rowCount(), 3);
    QCOMPARE(dlg.table(D::InputDefs)->rowCount(), 3);
    QCOMPARE(dlg.table(D::OutputDefs)->rowCount(), 1);
    QCOMPARE(dlg.table(D::Comments)->rowCount(), 5);
    // Unedited, the dialog writes the dataset back exactly as the file has it.
    QCOMPARE(QString::fromStdString(dlg.datasetText()).split('\n').mid(2, lines.size()), lines);

    // A row added with bare ends gets the names; so does a cell the user edits.
    dlg.addConnection(D::InputsToTf, "Input 3", "TF 3", 0.5);
    QTableWidget* in = dlg.table(D::InputsToTf);
    QCOMPARE(in->item(in->rowCount() - 1, 0)->text(), QString("Input 3 {Nz}"));
    QCOMPARE(in->item(in->rowCount() - 1, 1)->text(), QString("TF 3 {MRO}"));
    QVERIFY(dlg.modifyConnection(D::TfToTf, 0, "TF 2", "TF 3", -0.5));
    QCOMPARE(dlg.table(D::TfToTf)->item(0, 0)->text(), QString("TF 2 {MNZ_LAG}"));
    in->item(0, 0)->setText("input 1");  // as typed in the cell editor
    QCOMPARE(in->item(0, 0)->text(), QString("Input 1 {theta_err}"));
    // An undefined end is left as typed (the core reports it on Run); a wrong TF label is kept.
    in->item(1, 1)->setText("TF 9");
    QCOMPARE(in->item(1, 1)->text(), QString("TF 9"));
    in->item(1, 1)->setText("TF 3 {MQHP}");
    QCOMPARE(in->item(1, 1)->text(), QString("TF 3 {MQHP}"));
    in->item(1, 1)->setText("TF 3");
    const std::string text = dlg.datasetText();
    QVERIFY(text.find("Input 3 {Nz} -> TF 3 {MRO}, Gain : 0.5\n") != std::string::npos);
    QVERIFY(text.find("TF 2 {MNZ_LAG} -> TF 3 {MRO}, Gain : -0.5\n") != std::string::npos);
    QVERIFY(text.find("Input 1 {theta_err} -> TF 1 {MQHP}, Gain : 1.0\n") != std::string::npos);
    // Renaming input 2 in its definition renames its connection ends.
    dlg.table(D::InputDefs)->item(1, 0)->setText("Input 2 Name : pitch_rate (rad/sec)");
    QCOMPARE(in->item(1, 0)->text(), QString("Input 2 {pitch_rate}"));
    QVERIFY(p.failures().isEmpty());
  }

  // The coefficient table equals the file's Numerator / Denominator lines; an edit changes the
  // dataset text and the system Run builds.
  void coefficientEditChangesTheTextAndTheRun() {
    const QString dir = copyExample();
    QVERIFY(!dir.isEmpty());
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(open(s, dir));
    const Dataset* ds = s.dataset(kKeyword, kPitchFcs);
    QVERIFY(ds);
    D dlg(&s, *ds);
    QTableWidget* c = dlg.coefficientTable();
    const QStringList lines = pitchFcsLines(readText(QDir(dir).filePath(kInp)));
    QStringList titles;
    std::vector<std::vector<double>> nums, dens;
    for (const QString& l : lines) {
      if (l.trimmed().startsWith("TF ") && !l.contains("->")) titles << l.trimmed();
      if (l.trimmed().startsWith("Numerator")) nums.push_back(valuesOf(l));
      if (l.trimmed().startsWith("Denominator")) dens.push_back(valuesOf(l));
    }
    QCOMPARE(titles,
             (QStringList{"TF 1 : MQHP", "TF 2 : MNZ_LAG", "TF 3 : MRO", "TF 4 : Integrator"}));
    QCOMPARE(c->rowCount(), 4);
    QCOMPARE(column(c, D::TfColumn), titles);
    for (int r = 0; r < 4; ++r) {
      std::vector<double> n, d;
      for (const QString& t : c->item(r, D::NumeratorColumn)->text().split(' ', Qt::SkipEmptyParts))
        n.push_back(dot(t));
      for (const QString& t :
           c->item(r, D::DenominatorColumn)->text().split(' ', Qt::SkipEmptyParts))
        d.push_back(dot(t));
      QCOMPARE(n, nums[size_t(r)]);
      QCOMPARE(d, dens[size_t(r)]);
      QVERIFY(c->item(r, D::NumeratorColumn)->flags() & Qt::ItemIsEditable);
      QVERIFY(!(c->item(r, D::TfColumn)->flags() & Qt::ItemIsEditable));
    }
    QCOMPARE(c->item(2, D::DenominatorColumn)->text(), QString("1.0  16.8  196"));  // as written

    // Before the edit: the Nz channel of the example's coefficients.
    QVERIFY2(dlg.run(), s.diagnostics().toString().c_str());
    const cd w(0.0, 0.7);
    QCOMPARE(dlg.result()->nstates(), 5);
    const cd before = evaluate(*dlg.result(), w)(0, 2);
    QVERIFY(std::abs(before - nzChannel(nums[1], dens[1], w)) < 1e-12 * std::abs(before));

    // Edit MNZ_LAG in the table as a user does: 2.5 / (0.25 s + 1).
    const std::string original = dlg.datasetText();
    c->item(1, D::NumeratorColumn)->setText("2.5");
    c->item(1, D::DenominatorColumn)->setText("0.25, 1.0");
    QCOMPARE(c->item(1, D::DenominatorColumn)->text(), QString("0.25  1.0"));
    const QStringList was = QString::fromStdString(original).split('\n');
    const QStringList now = QString::fromStdString(dlg.datasetText()).split('\n');
    QCOMPARE(now.size(), was.size());
    QStringList changed;
    for (int i = 0; i < now.size(); ++i)
      if (now[i] != was[i]) changed << now[i];
    QCOMPARE(changed, (QStringList{"  Numerator   : 2.5", "  Denominator : 0.25  1.0"}));
    QVERIFY(p.messages().empty());  // accepted without a warning

    QVERIFY2(dlg.run(), s.diagnostics().toString().c_str());
    const cd after = evaluate(*dlg.result(), w)(0, 2);
    const cd expected = nzChannel({2.5}, {0.25, 1.0}, w);
    QVERIFY2(std::abs(after - expected) < 1e-12 * std::abs(expected),
             qPrintable(QString("G(0.7j) = %1%2j, expected %3%4j")
                            .arg(after.real())
                            .arg(after.imag(), 0, 'g', 6, '+')
                            .arg(expected.real())
                            .arg(expected.imag(), 0, 'g', 6, '+')));
    QVERIFY(std::abs(after - before) > 1e-4);
    // DC gain of the Nz channel: -1.8 * MRO(0) * -0.001 * 2.5 = 0.0045 (MRO(0) = 196/196), read
    // near s = 0 (the integrator of the theta_err path makes A singular at s = 0 itself).
    const double dc = -1.8 * (196.0 / 196.0) * -0.001 * (2.5 / 1.0);
    QVERIFY(std::abs(evaluate(*dlg.result(), cd(0.0, 1e-7))(0, 2).real() - dc) < 1e-8);
    QVERIFY(p.failures().isEmpty());
  }

  // Bad edits are refused with a message and leave the text (and the table) unchanged.
  void badCoefficientEditsAreRefused() {
    const QString dir = copyExample();
    QVERIFY(!dir.isEmpty());
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(open(s, dir));
    const Dataset* ds = s.dataset(kKeyword, kPitchFcs);
    QVERIFY(ds);
    D dlg(&s, *ds);
    QTableWidget* c = dlg.coefficientTable();
    const std::string original = dlg.datasetText();
    struct Case {
      QString num, den, why;
    };
    const Case cases[] = {
        {"0.3", "1.0 abc",
         "expected a number for value 2 of Denominator coefficients of TF 'MQHP'"},
        {"0.3", "nan 1", "found 'nan'"},
        {"", "1 0.3", "expected at least 1 values"},
        {"0.3", "0 1 0.3", "leading (highest power of s) denominator coefficient must be non-zero"},
        {"0.3", "0", "leading (highest power of s) denominator coefficient must be non-zero"},
        {"1 2 3", "1 0.3", "is improper: numerator degree 2 > denominator degree 1"},
        {"0.3", "1\n0.3", "one line"},
    };
    size_t messages = 0;
    for (const Case& k : cases) {
      QString why;
      QVERIFY2(!dlg.setCoefficients(0, k.num, k.den, &why), qPrintable(k.den));
      QVERIFY2(why.startsWith("TF 1 (MQHP): ") && why.contains(k.why), qPrintable(why));
      QCOMPARE(dlg.datasetText(), original);
      QCOMPARE(dlg.statusText(), why);
      QCOMPARE(p.messages().size(), ++messages);
      QCOMPARE(p.messages().back().kind, MessageKind::Warning);
      QCOMPARE(p.messages().back().text, why);
    }
    // Through the table: the cell returns to the accepted coefficients.
    c->item(0, D::DenominatorColumn)->setText("0 1.0 0.3");
    QCOMPARE(c->item(0, D::DenominatorColumn)->text(), QString("1.0  0.3"));
    QCOMPARE(p.messages().size(), ++messages);
    QVERIFY(p.messages().back().text.contains("must be non-zero"));
    c->item(3, D::NumeratorColumn)->setText("1 x");
    QCOMPARE(c->item(3, D::NumeratorColumn)->text(), QString("1.0"));
    QVERIFY(p.messages().back().text.startsWith("TF 4 (Integrator): "));
    QVERIFY(p.messages().back().text.contains("found 'x'"));
    QCOMPARE(dlg.datasetText(), original);
    // A refused edit does not block a good one.
    QVERIFY(dlg.setCoefficients(0, "0.6", "1 0.6"));
    QVERIFY(dlg.datasetText() != original);
    QVERIFY(p.failures().isEmpty());
  }

  // Update Input File writes the edited coefficients into the .Inp (a copy of the example in a
  // scratch folder), keeping every other line of the file, through the atomic save.
  void updateInputFileWritesTheEditedCoefficients() {
    const QString dir = copyExample();
    QVERIFY(!dir.isEmpty());
    const QString path = QDir(dir).filePath(kInp);
    {
      // Text between two datasets (kept verbatim by the file's reader) must survive the update.
      QString text = readText(path);
      const int header = text.indexOf("SYSTEM OF TRANSFER FUNCTIONS ......\n" + kPitchFcs);
      QVERIFY(header > 0);
      text.insert(header, "Notes between datasets: the pitch FCS follows.\n");
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
      f.write(text.toUtf8());
    }
    const QStringList before = readText(path).split('\n');
    QVERIFY(before.contains("Notes between datasets: the pitch FCS follows."));
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(open(s, dir));
    {
      const Dataset* ds = s.dataset(kKeyword, kPitchFcs);
      QVERIFY(ds);
      D dlg(&s, *ds);
      QVERIFY(dlg.setCoefficients(2, "98", "1.0 16.8 196"));
      QVERIFY(dlg.updateInputFile());
    }
    const QStringList after = readText(path).split('\n');
    QCOMPARE(after.size(), before.size());
    // Exactly one line differs: MRO's numerator (the first "Numerator : 196" after "TF 3 : MRO"
    // of the pitch FCS).
    const int title = before.indexOf(kPitchFcs);
    int mro = -1;
    for (int i = title; i < before.size() && mro < 0; ++i)
      if (before[i].trimmed() == "TF 3 : MRO") mro = i + 1;
    QVERIFY(mro > 0);
    QCOMPARE(before[mro], QString("  Numerator   : 196"));
    for (int i = 0; i < before.size(); ++i)
      if (i != mro) QCOMPARE(after[i], before[i]);
    QCOMPARE(after[mro], QString("  Numerator   : 98"));
    QCOMPARE(QDir(dir).entryList(QDir::Files), (QStringList{kInp}));  // no temporary left
    // The session reloaded the file: a new dialog shows the written coefficients, and runs.
    const Dataset* ds = s.dataset(kKeyword, kPitchFcs);
    QVERIFY(ds);
    D again(&s, *ds);
    QCOMPARE(again.coefficientTable()->item(2, D::NumeratorColumn)->text(), QString("98"));
    QVERIFY2(again.run(), s.diagnostics().toString().c_str());
    QVERIFY(p.failures().isEmpty());
  }
};

QTEST_MAIN(TestGuiTfDialog)
#include "test_gui_tf_dialog.moc"
