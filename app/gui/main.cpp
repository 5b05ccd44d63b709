#include <QApplication>

#include "main_window.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("MaxQ");
  QApplication::setOrganizationName("MaxQ");
  maxq::gui::MainWindow w;
  w.show();
  return QApplication::exec();
}
