// The dialogs of the original program's flow. Each dialog edits plain data (names, a copy of an
// options struct) and never calls the core: the MainWindow hands the result to the Session.
//
//   FileSelectDialog      "Select Input and System Filenames": .Inp list, .Qdr list, the
//                         modal-data file (field + Browse), Create New Input Set, Exit, Process Files
//   DatasetSelectDialog   "Select a Set of Data from Input File": titles of one dataset kind,
//                         Run Input Set, Create New, Exit
//   MixingLogicDialog     "Acceleration Control": matrix name, P-dot Q-dot R-dot Ax Ay Az
//   ExportMatlabDialog    "Export Systems to Matlab": single matrix or system, matrix files or
//                         function m-file, the item, the file name
#pragma once

#include <QDialog>
#include <QString>
#include <QStringList>
#include <string>
#include <vector>

class QCheckBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QRadioButton;

namespace maxq::gui {

class Prompter;

class FileSelectDialog : public QDialog {
  Q_OBJECT
 public:
  FileSelectDialog(const QString& projectDir, Prompter* prompter, QWidget* parent = nullptr);
  void setFiles(const QStringList& inps, const QStringList& qdrs, const QString& currentInp,
                const QString& currentQdr);
  QString inpName() const;
  QString qdrName() const;
  // Selects by name; false when the name is not listed.
  bool selectInp(const QString& name);
  bool selectQdr(const QString& name);
  // "Create New Input Set": asks a file name, creates an empty .Inp in the folder, lists it.
  bool createNewInputSet();
  // The project's modal-data file (.Mod or CSV; vehicle datasets with 'Modal Data File : *' read
  // it): a name relative to the project folder (or an absolute path), empty for none.
  QString modalName() const;
  void setModalName(const QString& name);
  // "Browse...": picks the file through the Prompter; a file inside the project folder is kept
  // relative to it. False when cancelled.
  bool browseModalFile();
  QListWidget* inpList() const { return m_inp; }
  QListWidget* qdrList() const { return m_qdr; }
  QLineEdit* modalEdit() const { return m_modal; }

 private:
  QString m_dir;
  Prompter* m_prompter;
  QListWidget* m_inp;
  QListWidget* m_qdr;
  QLineEdit* m_modal;
};

class DatasetSelectDialog : public QDialog {
  Q_OBJECT
 public:
  enum Result { Exit = 0, Run = 1, CreateNew = 2 };
  DatasetSelectDialog(const QString& kindLabel, const QString& inpName, const QStringList& titles,
                      QWidget* parent = nullptr);
  QString title() const;
  bool selectTitle(const QString& title);
  QListWidget* list() const { return m_list; }

 private:
  QListWidget* m_list;
};

// Options of the mixing-logic run, edited by the "Acceleration Control" dialog.
struct MixingDialogOptions {
  std::string matrixName = "ThVC";
  bool pdot = true, qdot = true, rdot = true;  // roll, pitch, yaw rotational accelerations
  bool ax = false, ay = false, az = false;     // translations along x, y, z
  // Names of the chosen directions in order, e.g. {"Roll", "Pitch", "Yaw"}.
  std::vector<std::string> directions() const;
  // Throws MaxqError, e.g. "MixingDialogOptions.matrixName = '': must be a name of letters, ...";
  // the dialog shows validationProblem(options) (common/option_check.hpp).
  void validate() const;
};

class MixingLogicDialog : public QDialog {
  Q_OBJECT
 public:
  explicit MixingLogicDialog(QWidget* parent = nullptr);
  void setOptions(const MixingDialogOptions& o);
  MixingDialogOptions options() const;
  QLineEdit* nameEdit() const { return m_name; }

 private:
  void updateOk();
  QLineEdit* m_name;
  QCheckBox* m_box[6];
  QLabel* m_error;
  class QPushButton* m_ok;
};

struct ExportMatlabOptions {
  enum class Item { Matrix, System } item = Item::System;
  enum class Format { MatrixFiles, FunctionMFile } format = Format::FunctionMFile;
  std::string name;      // matrix name or system title in the systems file
  std::string fileName;  // m-file function name or matrix file stem (no extension)
  // Throws MaxqError, e.g. "ExportMatlabOptions.fileName = '1abc': must be a Matlab name ...".
  void validate() const;
};

class ExportMatlabDialog : public QDialog {
  Q_OBJECT
 public:
  ExportMatlabDialog(const QString& qdrName, const QStringList& systems,
                     const QStringList& matrices, QWidget* parent = nullptr);
  void setOptions(const ExportMatlabOptions& o);
  ExportMatlabOptions options() const;
  QListWidget* itemList() const { return m_items; }
  // The default file name of a title: letters, digits and '_' (runs of others become one '_'),
  // starting with a letter; a title longer than Matlab's 63 characters keeps its first 40 and its
  // last 22 (so "..., Engine-9 Out" stays apart from the nominal title). Then "_2", "_3", ...
  // until it is not in `taken`.
  static QString defaultFileName(const QString& title, const QStringList& taken = {});

 private:
  void refill();
  QStringList m_systems, m_matrices;
  QRadioButton* m_matrix;
  QRadioButton* m_system;
  QRadioButton* m_matFiles;
  QRadioButton* m_mfile;
  QListWidget* m_items;
  QLineEdit* m_file;
  QLabel* m_error;
};

}  // namespace maxq::gui
