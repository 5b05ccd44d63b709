#include "first_start.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>

#include "project/project_folder.hpp"
#include "prompter.hpp"

namespace maxq::gui {

QString bundledExampleDir() {
  const std::filesystem::path exeDir = QCoreApplication::applicationDirPath().toStdString();
  const std::filesystem::path dir =
      bundledExamplesDir(exeDir, MAXQ_EXAMPLES_DIR) / kBundledExampleName;
  return QString::fromStdString(dir.string());
}

QString userExampleDir() {
  const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  return QDir(docs).filePath(QStringLiteral("MaxQ/") + QString::fromUtf8(kBundledExampleName));
}

QString firstStartProject(QString* error) {
  const QString target = userExampleDir();
  if (QFileInfo(target).isDir()) return target;
  Diagnostics diag;
  if (!copyProjectFolder(bundledExampleDir().toStdString(), target.toStdString(), diag,
                         /*onlyExampleFiles=*/true)) {
    if (error) *error = QString::fromStdString(diag.toString()).trimmed();
    return {};
  }
  return target;
}

QString writableProjectFolder(const QString& dir, Prompter* prompter) {
  const std::string why =
      projectWriteRefusal(dir.toStdString(), QCoreApplication::applicationDirPath().toStdString());
  if (why.empty()) return dir;
  const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  const QString copy = QDir(docs).filePath(QStringLiteral("MaxQ/") + QFileInfo(dir).fileName());
  const bool exists = QFileInfo(copy).isDir();
  const QString question =
      QObject::tr(
          "%1 is read-only (the installed example, or a folder without write permission): runs could "
          "not save their files there.")
          .arg(dir) +
      "\n\n" +
      (exists ? QObject::tr("Open your copy %1 instead?").arg(copy)
              : QObject::tr("Copy it to %1 and open the copy?").arg(copy));
  if (!prompter || !prompter->askYesNo(QObject::tr("Read-only Project Folder"), question))
    return {};
  if (exists) return copy;
  Diagnostics diag;
  if (!copyProjectFolder(dir.toStdString(), copy.toStdString(), diag)) {
    prompter->showMessage(MessageKind::Error, QObject::tr("Read-only Project Folder"),
                          QObject::tr("Could not copy the project folder"),
                          QString::fromStdString(diag.toString()));
    return {};
  }
  return copy;
}

}  // namespace maxq::gui
