// Text and systems-file views:
//   CodeEditor   QPlainTextEdit with a line-number gutter; gotoLine() for diagnostics.
//   InpEditor    the input-file editor: edit/save the .Inp, process the dataset under the cursor
//                or the batch set (through the Session), with a log of the run.
//   QdrViewer    the systems file: entries list; a system's A B C D as tables, its variable
//                definitions and eigenvalues (core FrequencyEvaluator::poles); a matrix as a table.
#pragma once

#include <QPlainTextEdit>
#include <QWidget>

class QCheckBox;
class QListWidget;
class QTabWidget;
class QTableWidget;
class QLabel;
class QComboBox;

namespace maxq::gui {

class Session;

class CodeEditor : public QPlainTextEdit {
  Q_OBJECT
 public:
  explicit CodeEditor(QWidget* parent = nullptr);
  int gutterWidth() const;
  void paintGutter(class QPaintEvent* event);
  void gotoLine(int line);  // 1-based; selects the line
  int currentLine() const { return textCursor().blockNumber() + 1; }

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  QWidget* m_gutter;
};

class InpEditor : public QWidget {
  Q_OBJECT
 public:
  InpEditor(Session* session, QWidget* parent = nullptr);
  bool openFile(const QString& path);
  bool save();
  QString path() const { return m_path; }
  CodeEditor* editor() const { return m_edit; }
  QPlainTextEdit* log() const { return m_log; }
  // Title of the dataset containing the cursor line ("" outside any dataset).
  QString datasetAtCursor() const;
  // Runs the dataset at the cursor / the batch set from the file on disk: with unsaved edits it
  // first asks (through the Session's Prompter) whether to save them and run, and does nothing
  // when told no; then it reloads the Session's input file and runs.
  bool processDatasetAtCursor();
  bool processBatch();
  // Unsaved edits (the tab title shows "*").
  bool isModified() const;
  // Before the editor closes (its tab, or the window on Exit): with unsaved edits, asks to
  // "Save", "Discard" or "Cancel". True when it may close (saved, discarded, or unmodified).
  bool maybeClose();
  // The editor font: monospace, with the underscore inside the line box (it was clipped, so
  // `theta_err` read `theta err`).
  static QFont editorFont();

 signals:
  void modificationChanged(bool modified);

 private:
  bool confirmSaveBeforeRun(const QString& what);
  bool saveAndReload();
  Session* m_session;
  QString m_path;
  CodeEditor* m_edit;
  QPlainTextEdit* m_log;
  QComboBox* m_datasets;
};

class QdrViewer : public QWidget {
  Q_OBJECT
 public:
  QdrViewer(Session* session, QWidget* parent = nullptr);
  void refresh();
  bool showEntry(const QString& name);  // system title or matrix name
  QListWidget* entries() const { return m_entries; }
  QTableWidget* table(
      const QString& which) const;  // "A" "B" "C" "D" "Matrix" "Definitions" "Eigenvalues"
  // Numbers show 6 significant digits; with full precision on, the shortest text that reads back
  // as the stored double (the "Full precision" check box). Columns are sized to their contents
  // and headers. Eigenvalues: the core's poleTable (sorted by frequency, with wn and zeta).
  void setFullPrecision(bool on);
  bool fullPrecision() const { return m_fullPrecision; }
  QCheckBox* fullPrecisionBox() const { return m_precisionBox; }

 private:
  void showRow(int row);
  QString number(double v) const;
  Session* m_session;
  QListWidget* m_entries;
  QTabWidget* m_tabs;
  QLabel* m_summary;
  QTableWidget* m_tables[7];
  QCheckBox* m_precisionBox;
  bool m_fullPrecision = false;
};

}  // namespace maxq::gui
