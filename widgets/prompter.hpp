// Prompter: every question the GUI asks the user (yes/no, choose one, type text, pick a file,
// show a message) goes through this interface, so the same flow runs headless in tests.
//
// WidgetPrompter shows QMessageBox / QInputDialog / QFileDialog. ScriptedPrompter answers from
// a script given in advance, in order, and records every question and message; a question that
// does not match the next scripted answer is recorded as a failure (and answered "no"/cancel),
// so a test can assert `failures().isEmpty()` and `pending() == 0`.
#pragma once

#include <QString>
#include <QStringList>
#include <deque>
#include <optional>

class QWidget;

namespace maxq::gui {

enum class MessageKind { Info, Warning, Error };
enum class FileMode { Open, Save, Directory };

class Prompter {
 public:
  virtual ~Prompter() = default;
  virtual bool askYesNo(const QString& title, const QString& question) = 0;
  // Index into `options`, or -1 when cancelled; `current` is the option preselected (what Enter
  // picks).
  virtual int choose(const QString& title, const QString& question, const QStringList& options,
                     int current = 0) = 0;
  // The text typed, or nullopt when cancelled.
  virtual std::optional<QString> getText(const QString& title, const QString& label,
                                         const QString& initial = {}) = 0;
  virtual std::optional<QString> pickFile(const QString& title, FileMode mode, const QString& dir,
                                          const QString& filter = {}) = 0;
  virtual void showMessage(MessageKind kind, const QString& title, const QString& text,
                           const QString& details = {}) = 0;
};

class WidgetPrompter final : public Prompter {
 public:
  explicit WidgetPrompter(QWidget* parent) : m_parent(parent) {}
  bool askYesNo(const QString& title, const QString& question) override;
  int choose(const QString& title, const QString& question, const QStringList& options,
             int current = 0) override;
  std::optional<QString> getText(const QString& title, const QString& label,
                                 const QString& initial = {}) override;
  std::optional<QString> pickFile(const QString& title, FileMode mode, const QString& dir,
                                  const QString& filter = {}) override;
  void showMessage(MessageKind kind, const QString& title, const QString& text,
                   const QString& details = {}) override;

 private:
  QWidget* m_parent;
};

class ScriptedPrompter final : public Prompter {
 public:
  enum class Kind { YesNo, Choose, Text, File };
  struct Answer {
    Kind kind;
    QString match;     // the question (or title) must contain this; empty = any
    bool yes = false;  // YesNo
    QString text;      // Choose: the option text to pick; Text/File: the answer
    bool cancel = false;
  };
  struct Message {
    MessageKind kind;
    QString title, text, details;
  };

  void expectYesNo(bool yes, const QString& match = {}) {
    m_script.push_back({Kind::YesNo, match, yes, {}, false});
  }
  void expectChoice(const QString& option, const QString& match = {}) {
    m_script.push_back({Kind::Choose, match, false, option, false});
  }
  void expectText(const QString& text, const QString& match = {}) {
    m_script.push_back({Kind::Text, match, false, text, false});
  }
  void expectTextCancel(const QString& match = {}) {
    m_script.push_back({Kind::Text, match, false, {}, true});
  }
  void expectFile(const QString& path, const QString& match = {}) {
    m_script.push_back({Kind::File, match, false, path, false});
  }

  bool askYesNo(const QString& title, const QString& question) override;
  int choose(const QString& title, const QString& question, const QStringList& options,
             int current = 0) override;
  std::optional<QString> getText(const QString& title, const QString& label,
                                 const QString& initial = {}) override;
  std::optional<QString> pickFile(const QString& title, FileMode mode, const QString& dir,
                                  const QString& filter = {}) override;
  void showMessage(MessageKind kind, const QString& title, const QString& text,
                   const QString& details = {}) override;

  const QStringList& questions() const { return m_questions; }  // every question asked, in order
  // The preselected option of every choice asked, in order ("" when out of range).
  const QStringList& choiceDefaults() const { return m_choiceDefaults; }
  const std::vector<Message>& messages() const { return m_messages; }
  const QStringList& failures() const { return m_failures; }
  int pending() const { return static_cast<int>(m_script.size()); }
  // Messages of kind Error, formatted "title: text".
  QStringList errors() const;

 private:
  std::optional<Answer> take(Kind kind, const QString& title, const QString& question);
  std::deque<Answer> m_script;
  QStringList m_questions;
  std::vector<Message> m_messages;
  QStringList m_failures;
  QStringList m_choiceDefaults;
};

}  // namespace maxq::gui
