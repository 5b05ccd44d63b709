#include "main_window.hpp"

#include <QLabel>
#include <QMenuBar>

namespace maxq::gui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("MaxQ");
  for (const char* m : {"Utilities", "File Management", "Program Functions", "View Quad", "Help Files"})
    menuBar()->addMenu(tr(m));
  setCentralWidget(new QLabel(tr("MaxQ: launch-vehicle flight-control analysis")));
  resize(1100, 750);
}

}  // namespace maxq::gui
