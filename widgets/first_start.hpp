// First start of the workbench: the user's own copy of the bundled example project.
//
// The bundled example is installed read-only (<prefix>/share/maxq/examples/multi-engine-rlb) or,
// for a build-tree executable, is the source tree's data/examples/multi-engine-rlb. Neither is
// written into: on first start (no remembered project folder) the example is copied to
//   QStandardPaths::DocumentsLocation / MaxQ / multi-engine-rlb     (e.g. ~/Documents/MaxQ/...)
// with the core's copyProjectFolder (complete or absent, never half-copied) and that copy is
// opened. A copy that already exists there is opened as it is (the user's edits are kept).
// The same holds for any read-only project folder the user opens later (the installed example
// chosen with Select Project Folder, a folder without write permission): the workbench offers to
// copy it to Documents/MaxQ/<folder name> and opens the copy, or does not open it.
#pragma once

#include <QString>

namespace maxq::gui {

// The bundled example folder for this executable (installed, else the source tree's).
QString bundledExampleDir();
// Documents/MaxQ/multi-engine-rlb: where the first start puts the user's copy.
QString userExampleDir();
// The project folder for a first start: userExampleDir(), copied from bundledExampleDir() when
// it does not exist yet. Empty on failure, with the reason (naming the folder) in *error.
QString firstStartProject(QString* error);

class Prompter;
// The folder to open for `dir`: `dir` itself when runs may write there; for a read-only folder
// (core projectWriteRefusal) the user's copy Documents/MaxQ/<name>, made after the prompter's
// yes (an existing copy is opened as it is). Empty when the user says no or the copy fails (the
// reason is then shown through the prompter).
QString writableProjectFolder(const QString& dir, Prompter* prompter);

}  // namespace maxq::gui
