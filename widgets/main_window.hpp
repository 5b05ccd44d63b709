// The MaxQ main window: the original program's menu bar on top of one session.
#pragma once

#include <QMainWindow>

namespace maxq::gui {

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
};

}  // namespace maxq::gui
