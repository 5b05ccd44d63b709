#include "prompter.hpp"

#include <QFileDialog>
#include <QInputDialog>
#include <QMessageBox>

namespace maxq::gui {

// ---- WidgetPrompter ----

bool WidgetPrompter::askYesNo(const QString& title, const QString& question) {
  return QMessageBox::question(m_parent, title, question, QMessageBox::Yes | QMessageBox::No,
                               QMessageBox::Yes) == QMessageBox::Yes;
}

int WidgetPrompter::choose(const QString& title, const QString& question,
                           const QStringList& options, int current) {
  bool ok = false;
  const int start = current >= 0 && current < options.size() ? current : 0;
  const QString item = QInputDialog::getItem(m_parent, title, question, options, start, false, &ok);
  return ok ? static_cast<int>(options.indexOf(item)) : -1;
}

std::optional<QString> WidgetPrompter::getText(const QString& title, const QString& label,
                                               const QString& initial) {
  bool ok = false;
  const QString text =
      QInputDialog::getText(m_parent, title, label, QLineEdit::Normal, initial, &ok);
  if (!ok) return std::nullopt;
  return text;
}

std::optional<QString> WidgetPrompter::pickFile(const QString& title, FileMode mode,
                                                const QString& dir, const QString& filter) {
  QString path;
  switch (mode) {
    case FileMode::Open: path = QFileDialog::getOpenFileName(m_parent, title, dir, filter); break;
    case FileMode::Save: path = QFileDialog::getSaveFileName(m_parent, title, dir, filter); break;
    case FileMode::Directory: path = QFileDialog::getExistingDirectory(m_parent, title, dir); break;
  }
  if (path.isEmpty()) return std::nullopt;
  return path;
}

void WidgetPrompter::showMessage(MessageKind kind, const QString& title, const QString& text,
                                 const QString& details) {
  QMessageBox box(kind == MessageKind::Error     ? QMessageBox::Critical
                  : kind == MessageKind::Warning ? QMessageBox::Warning
                                                 : QMessageBox::Information,
                  title, text, QMessageBox::Ok, m_parent);
  if (!details.isEmpty()) box.setDetailedText(details);
  box.exec();
}

// ---- ScriptedPrompter ----

static const char* kindName(ScriptedPrompter::Kind k) {
  switch (k) {
    case ScriptedPrompter::Kind::YesNo: return "yes/no";
    case ScriptedPrompter::Kind::Choose: return "choice";
    case ScriptedPrompter::Kind::Text: return "text";
    case ScriptedPrompter::Kind::File: return "file";
  }
  return "?";
}

std::optional<ScriptedPrompter::Answer> ScriptedPrompter::take(Kind kind, const QString& title,
                                                               const QString& question) {
  m_questions << QString("%1: %2").arg(title, question);
  if (m_script.empty()) {
    m_failures << QString("unexpected %1 question (script is empty): %2: %3")
                      .arg(kindName(kind), title, question);
    return std::nullopt;
  }
  Answer a = m_script.front();
  if (a.kind != kind) {
    m_failures << QString("expected a %1 question, got a %2 question: %3: %4")
                      .arg(kindName(a.kind), kindName(kind), title, question);
    return std::nullopt;
  }
  if (!a.match.isEmpty() && !question.contains(a.match, Qt::CaseInsensitive) &&
      !title.contains(a.match, Qt::CaseInsensitive)) {
    m_failures << QString("expected a %1 question containing '%2', got: %3: %4")
                      .arg(kindName(kind), a.match, title, question);
    return std::nullopt;
  }
  m_script.pop_front();
  return a;
}

bool ScriptedPrompter::askYesNo(const QString& title, const QString& question) {
  auto a = take(Kind::YesNo, title, question);
  return a && a->yes;
}

int ScriptedPrompter::choose(const QString& title, const QString& question,
                             const QStringList& options, int current) {
  m_choiceDefaults << (current >= 0 && current < options.size() ? options[current] : QString());
  auto a = take(Kind::Choose, title, question);
  if (!a || a->cancel) return -1;
  const int i = static_cast<int>(options.indexOf(a->text));
  if (i < 0)
    m_failures << QString("option '%1' not offered; options: %2").arg(a->text, options.join(" | "));
  return i;
}

std::optional<QString> ScriptedPrompter::getText(const QString& title, const QString& label,
                                                 const QString&) {
  auto a = take(Kind::Text, title, label);
  if (!a || a->cancel) return std::nullopt;
  return a->text;
}

std::optional<QString> ScriptedPrompter::pickFile(const QString& title, FileMode, const QString&,
                                                  const QString&) {
  auto a = take(Kind::File, title, title);
  if (!a || a->cancel) return std::nullopt;
  return a->text;
}

void ScriptedPrompter::showMessage(MessageKind kind, const QString& title, const QString& text,
                                   const QString& details) {
  m_messages.push_back({kind, title, text, details});
}

QStringList ScriptedPrompter::errors() const {
  QStringList out;
  for (const Message& m : m_messages)
    if (m.kind == MessageKind::Error) out << m.title + ": " + m.text;
  return out;
}

}  // namespace maxq::gui
