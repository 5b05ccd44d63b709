// The one-dialog forms of two closed-loop responses of a system of the systems file (they replace
// the chains of one-line prompts that aborted on one typo):
//
//   SigmaDialog         "Closed-Loop Singular Values": the system, the inputs and outputs to keep
//                       (lists), the frequency grid wmin, wmax (rad/s), points (logarithmic).
//   StepResponseDialog  "Closed-Loop Time Response": the system, the inputs to step (one run per
//                       input), the outputs to record, the amplitude, the final time and the
//                       output step (s).
//
// Each dialog edits a copy of its options struct (setOptions / options) and never calls the core:
// the MainWindow hands the options to the Session, whose job calls the core (sigma(), simulate()).
// While the input is invalid the OK button is disabled and a message quotes the field, the value
// and the rule: validationProblem(options) (common/option_check.hpp: validate() throws
// "<Type>.<field> = <value>: <rule>", shown without the type), or the text of a field that is not
// a number ("wmin = '1e-3x': must be a number").
#pragma once

#include <QDialog>
#include <QString>
#include <QStringList>
#include <string>
#include <vector>

#include "analysis/frequency_grid.hpp"
#include "sim/step_response.hpp"

class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;

namespace maxq::gui {

// Names and labels ("name (unit)") of the signals of one system, plain data for the dialogs.
struct SystemSignals {
  QString title;
  QStringList inputs, outputs;            // names
  QStringList inputLabels, outputLabels;  // shown in the lists
};

struct SigmaOptions {
  std::string system;                        // title in the systems file
  std::vector<std::string> inputs, outputs;  // signal names, at least one each
  FrequencyGrid grid;  // default: the Flixan example's logspace(-4, 2.5, 25000)
  // Throws MaxqError, e.g. "FrequencyGrid.wmax = 0.001: must be > wmin = 0.01 rad/s and finite".
  void validate() const;
};

// The system (a title in the systems file) and the core's step-response spec (inputs stepped one
// at a time, outputs recorded (at most six panels drawn), amplitude, tEnd, dt: sim/step_response).
struct StepResponseOptions : StepResponseSpec {
  std::string system;
  // Throws MaxqError, e.g. "StepResponseSpec.tEnd = 0: must be > 0 s and finite".
  void validate() const;
};

// The shared part: the system (combo box) and the input and output lists (multi-selection).
class ResponseDialogBase : public QDialog {
  Q_OBJECT
 public:
  QComboBox* systemBox() const { return m_system; }
  QListWidget* inputList() const { return m_inputs; }
  QListWidget* outputList() const { return m_outputs; }
  QPushButton* okButton() const { return m_ok; }
  QLabel* errorLabel() const { return m_error; }
  // The text of the message shown (empty when the input is valid).
  QString errorText() const;

 protected:
  ResponseDialogBase(const QString& title, const QString& objectName,
                     std::vector<SystemSignals> systems, QWidget* parent);
  // Adds a labelled number field below the lists.
  QLineEdit* addField(const QString& label, const QString& objectName);
  // Selects the system and the named signals (all inputs / outputs when a list is empty unless
  // firstInputOnly).
  void selectChannels(const std::string& system, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, bool firstInputOnly);
  std::string systemTitle() const;
  std::vector<std::string> chosen(QListWidget* list) const;
  // Parses a number field; false with the message "<field> = '<text>': must be a number".
  static bool number(QLineEdit* e, const char* field, double& v, std::string& err);
  void setError(const std::string& err);
  virtual void updateOk() = 0;
  void finishLayout();

 private:
  void refillLists(bool firstInputOnly);
  std::vector<SystemSignals> m_systems;
  QComboBox* m_system;
  QListWidget* m_inputs;
  QListWidget* m_outputs;
  QFormLayout* m_form;
  QLabel* m_error;
  QPushButton* m_ok;
};

class SigmaDialog : public ResponseDialogBase {
  Q_OBJECT
 public:
  explicit SigmaDialog(std::vector<SystemSignals> systems, QWidget* parent = nullptr);
  void setOptions(const SigmaOptions& o);
  // The options as edited; `err` (optional) gets the message of an invalid input.
  SigmaOptions options(std::string* err = nullptr) const;
  QLineEdit* wminEdit() const { return m_wmin; }
  QLineEdit* wmaxEdit() const { return m_wmax; }
  QLineEdit* pointsEdit() const { return m_points; }

 protected:
  void updateOk() override;

 private:
  QLineEdit* m_wmin;
  QLineEdit* m_wmax;
  QLineEdit* m_points;
};

class StepResponseDialog : public ResponseDialogBase {
  Q_OBJECT
 public:
  explicit StepResponseDialog(std::vector<SystemSignals> systems, QWidget* parent = nullptr);
  void setOptions(const StepResponseOptions& o);
  StepResponseOptions options(std::string* err = nullptr) const;
  QLineEdit* amplitudeEdit() const { return m_amp; }
  QLineEdit* tEndEdit() const { return m_tEnd; }
  QLineEdit* dtEdit() const { return m_dt; }

 protected:
  void updateOk() override;

 private:
  QLineEdit* m_amp;
  QLineEdit* m_tEnd;
  QLineEdit* m_dt;
};

}  // namespace maxq::gui
