// "Transfer Functions Interconnection": a SYSTEM OF TRANSFER FUNCTIONS dataset shown in tabs
// (direct connections, inputs to TF, TF to output, TF to TF, system input definitions, output
// definitions, comments). Connections can be added, modified (edit the row) and deleted; "Run"
// rebuilds the dataset text and runs it through the core's processor into a scratch copy of the
// systems file; "Save in File" saves the resulting system (replace, or another name) and
// "Update Input File" writes the edited dataset back into the .Inp.
//
// Lines are classified by their label (docs/file-formats/transfer-functions.md):
//   "Input 2 {Pitch Rate} -> TF 1 {MQHP}, Gain : 1.0" -> Inputs to TF    "TF 3 -> Output 1, Gain : 1" -> TF to Output
//   "TF 1 {MQHP} -> TF 3 {MRO}, Gain : -0.5"          -> TF to TF        "Input 1 -> Output 3, ..."   -> Direct
//   "Input 1 Name : Theta Error (rad)"                 -> Input Defs      "Output 1 Name : ..."        -> Output Defs
//   "! ..."                                             -> Comments        anything else ("TF 1 : MQHP", coefficients,
//                                                                          "Continuous") is kept as is, in order
// Unchanged rows keep their original text; added or modified rows are written as
// "<From> -> <To>, Gain : <gain>".
#pragma once

#include <QDialog>
#include <optional>

#include "io/inp_file.hpp"
#include "linear/state_space.hpp"

class QTabWidget;
class QTableWidget;
class QLabel;

namespace maxq::gui {

class Session;

class TfInterconnectionDialog : public QDialog {
  Q_OBJECT
 public:
  enum Tab { Direct, InputsToTf, TfToOutput, TfToTf, InputDefs, OutputDefs, Comments, TabCount };
  TfInterconnectionDialog(Session* session, const Dataset& dataset, QWidget* parent = nullptr);

  QTableWidget* table(Tab t) const { return m_tables[t]; }
  QTabWidget* tabs() const { return m_tabs; }
  QStringList blocks() const { return m_blockLines; }
  // Connection rows: add (from, to, gain) to a connection tab ("Input 1", "TF 2", "Output 1");
  // modify a row; delete a row.
  void addConnection(Tab t, const QString& from, const QString& to, double gain);
  bool modifyConnection(Tab t, int row, const QString& from, const QString& to, double gain);
  bool deleteConnection(Tab t, int row);
  // The dataset text as it would be written now.
  std::string datasetText() const;
  // Runs the dataset (worker thread; waits for it). True when the core produced a system.
  bool run();
  bool ranOk() const { return m_result.has_value(); }
  const std::optional<StateSpace>& result() const { return m_result; }
  bool saveInSystemsFile();
  bool updateInputFile();

 private:
  void addRow(Tab t, const QStringList& cells, const QString& raw);
  Session* m_session;
  std::string m_keyword, m_title;
  QStringList m_headLines;   // non-connection lines kept in order before the connections
  QStringList m_blockLines;  // "Block i NAME : num ... den ..."
  QTabWidget* m_tabs;
  QTableWidget* m_tables[TabCount];
  QLabel* m_status;
  std::optional<StateSpace> m_result;
};

}  // namespace maxq::gui
