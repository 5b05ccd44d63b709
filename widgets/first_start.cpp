#include "first_start.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>

#include "project/project_folder.hpp"

namespace maxq::gui {

QString bundledExampleDir() {
  const std::filesystem::path exeDir = QCoreApplication::applicationDirPath().toStdString();
  const std::filesystem::path dir = bundledExamplesDir(exeDir, MAXQ_EXAMPLES_DIR) / kBundledExampleName;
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
  if (!copyProjectFolder(bundledExampleDir().toStdString(), target.toStdString(), diag)) {
    if (error) *error = QString::fromStdString(diag.toString()).trimmed();
    return {};
  }
  return target;
}

}  // namespace maxq::gui
