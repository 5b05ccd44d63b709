// "Transfer Functions Interconnection": a SYSTEM OF TRANSFER FUNCTIONS dataset shown as the
// original program showed it:
//   - the transfer functions to be combined, one row each ("TF 1 : MQHP", numerator and
//     denominator coefficients, highest power of s first, as the dataset gives them), editable;
//   - tabs: direct connections, inputs to TF, TF to output, TF to TF, system input definitions,
//     output definitions, comments. Connection ends carry their names: "Input 2 {q}",
//     "TF 1 {MQHP}", "Output 1 {qdot_cmd}" (the dataset's "Input i Name :" / "Output j Name :"
//     definitions and the TF titles).
// Connections can be added, modified (edit the row) and deleted; "Run" rebuilds the dataset text
// and runs it through the core's processor into a scratch copy of the systems file; "Save in File"
// saves the resulting system (replace, or another name) and "Update Input File" writes the edited
// dataset back into the .Inp (saveInpFile: temporary file + rename; the file's other text kept).
//
// The lines are read by the core (parseTransferFunctionSystem, core/project/linear_processors.hpp;
// layout in docs/file-formats/transfer-functions.md), never re-parsed here: its links go to the
// connection tabs by the kinds of their ends, its input/output definitions to the definition tabs,
// its TF blocks (title, numerator and denominator lines) to the coefficient table, '!' lines to
// Comments. Any other line ("Continuous", or a line the core reports as malformed) is kept as
// written, in order. Unchanged rows keep their original text; added or modified connection rows
// are written as "<From> -> <To>, Gain : <gain>", edited coefficients as "<label> : c0 c1 ...".
//
// A coefficient edit is checked before it is taken: the new dataset text must parse (finite
// numbers, at most limits::kMaxTransferFunctionOrder), the leading (highest power) denominator
// coefficient must be non-zero, and the core must realise the TF (proper, realize()). A refused
// edit leaves the text unchanged and says why (status line and a Prompter warning).
#pragma once

#include <QDialog>
#include <optional>
#include <vector>

#include "io/inp_file.hpp"
#include "linear/state_space.hpp"
#include "project/linear_processors.hpp"

class QTabWidget;
class QTableWidget;
class QTableWidgetItem;
class QLabel;

namespace maxq::gui {

class Session;

class TfInterconnectionDialog : public QDialog {
  Q_OBJECT
 public:
  enum Tab { Direct, InputsToTf, TfToOutput, TfToTf, InputDefs, OutputDefs, Comments, TabCount };
  // Columns of the coefficient table (one row per TF, in TF order).
  enum CoefficientColumn { TfColumn, NumeratorColumn, DenominatorColumn, CoefficientColumnCount };
  TfInterconnectionDialog(Session* session, const Dataset& dataset, QWidget* parent = nullptr);

  QTableWidget* table(Tab t) const { return m_tables[t]; }
  QTableWidget* coefficientTable() const { return m_coeffs; }
  QTabWidget* tabs() const { return m_tabs; }
  QStringList blocks() const { return m_blockLines; }
  // What the core reported when reading the dataset as opened ("" when it read cleanly).
  QString parseProblems() const { return m_parseProblems; }
  QString statusText() const;
  // Connection rows: add (from, to, gain) to a connection tab ("Input 1", "TF 2", "Output 1";
  // the names are added: "Input 1 {theta_err}"); modify a row; delete a row.
  void addConnection(Tab t, const QString& from, const QString& to, double gain);
  bool modifyConnection(Tab t, int row, const QString& from, const QString& to, double gain);
  bool deleteConnection(Tab t, int row);
  // "Input 2" -> "Input 2 {q}" with the current definitions; text that is not a connection end,
  // or names an undefined one, is returned as given. A TF label that differs from the TF's title
  // is kept (the core reports the mismatch on Run).
  QString namedEnd(const QString& end) const;
  // Sets TF `block`'s (0-based) coefficients, blank- or comma-separated, highest power of s
  // first. Refused (false, *why set, the table and the text unchanged) unless the checks at the
  // top of this file pass; a refusal is also shown through the Session's Prompter.
  bool setCoefficients(int block, const QString& numerator, const QString& denominator,
                       QString* why = nullptr);
  // The dataset text as it would be written now.
  std::string datasetText() const;
  // Runs the dataset (worker thread; waits for it). True when the core produced a system.
  bool run();
  bool ranOk() const { return m_result.has_value(); }
  const std::optional<StateSpace>& result() const { return m_result; }
  bool saveInSystemsFile();
  bool updateInputFile();

 private:
  // A line kept in order before the connections: "Continuous", a TF block's lines, or a line the
  // core could not read. block >= 0 for a TF's title, numerator or denominator line.
  struct HeadLine {
    QString raw;
    int block = -1;
    enum Role { Other, Title, Numerator, Denominator } role = Other;
  };
  struct Coefficients {
    QString numerator, denominator;  // as shown and written (tokens joined by 2 blanks)
    QString originalNumerator, originalDenominator;
  };
  void addRow(Tab t, const QStringList& cells, const QString& raw);
  void connectionEdited(Tab t, QTableWidgetItem* item);
  void coefficientEdited(QTableWidgetItem* item);
  void refreshNames();
  std::string textWith(int block, const QString& numerator, const QString& denominator) const;
  void refuse(const QString& why);

  Session* m_session;
  std::string m_keyword, m_title, m_headerLine, m_separatorLine;
  std::vector<HeadLine> m_headLines;
  std::vector<Coefficients> m_blockCoeffs;  // per TF block of the dataset as opened
  QStringList m_blockLines;                 // "TF i : NAME"
  QStringList m_blockNames, m_inputNames, m_outputNames;
  QString m_parseProblems;
  QTabWidget* m_tabs;
  QTableWidget* m_tables[TabCount];
  QTableWidget* m_coeffs;
  QLabel* m_status;
  std::optional<StateSpace> m_result;
  bool m_updating = false;
};

}  // namespace maxq::gui
