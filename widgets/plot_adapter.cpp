#include "plot_adapter.hpp"

#include <QApplication>
#include <QFile>
#include <QFileInfo>
#include <QSvgGenerator>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <qcustomplot.h>

#include "plot/render_plot.hpp"

namespace maxq::plot {

namespace {

QPen penFor(const PlotCurve& c, int& paletteIndex) {
  QColor color = c.color.empty() ? QColor(kPalette[paletteIndex++ % 10])
                                 : QColor(QString::fromStdString(c.color));
  QPen pen(color);
  pen.setWidthF(c.width);
  switch (c.line) {
    case LineStyle::Solid: pen.setStyle(Qt::SolidLine); break;
    case LineStyle::Dashed: pen.setStyle(Qt::DashLine); break;
    case LineStyle::Dotted: pen.setStyle(Qt::DotLine); break;
    case LineStyle::None: pen.setStyle(Qt::SolidLine); break;
  }
  return pen;
}

void setupAxis(QCPAxis* axis, const PlotAxis& spec) {
  axis->setLabel(QString::fromStdString(spec.label));
  if (spec.log) {
    axis->setScaleType(QCPAxis::stLogarithmic);
    QSharedPointer<QCPAxisTickerLog> ticker(new QCPAxisTickerLog);
    axis->setTicker(ticker);
    axis->setNumberFormat("eb");
    axis->setNumberPrecision(0);
  } else {
    axis->setScaleType(QCPAxis::stLinear);
    axis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
    axis->setNumberFormat("g");
    axis->setNumberPrecision(6);
  }
}

void fitAxis(QCPAxis* axis, const PlotAxis& spec, const PlotPanel& panel, bool isX) {
  if (spec.fixedRange) {
    axis->setRange(spec.lo, spec.hi);
    return;
  }
  double lo = 0, hi = 1;
  if (!dataRange(panel, isX, lo, hi)) {
    axis->setRange(spec.log ? 1 : 0, spec.log ? 10 : 1);
    return;
  }
  if (spec.log) {
    if (hi <= lo) hi = lo * 10.0;
    if (!isX) {
      lo /= 1.2;
      hi *= 1.2;
    }
  } else {
    if (hi <= lo) {
      const double d = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
      lo -= d;
      hi += d;
    } else if (!isX) {
      const double m = 0.05 * (hi - lo);
      lo -= m;
      hi += m;
    }
  }
  axis->setRange(lo, hi);
}

std::vector<QCPAxisRect*> panelRects(QCustomPlot* plot) {
  std::vector<QCPAxisRect*> rects;
  for (QCPAxisRect* r : plot->axisRects()) rects.push_back(r);
  return rects;
}

}  // namespace

void drawPlot(const PlotSpec& spec, QCustomPlot* plot) {
  plot->clearPlottables();
  plot->clearItems();
  plot->plotLayout()->clear();  // deletes axis rects, legends and titles
  plot->setAutoAddPlottableToLegend(false);
  plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot->setNoAntialiasingOnDrag(true);

  int row = 0;
  if (!spec.title.empty()) {
    auto* title = new QCPTextElement(plot, QString::fromStdString(spec.title),
                                     QFont("DejaVu Sans", 11, QFont::Bold));
    plot->plotLayout()->addElement(row++, 0, title);
  }
  int paletteIndex = 0;
  for (const PlotPanel& panel : spec.panels) {
    if (!panel.title.empty()) {
      auto* t = new QCPTextElement(plot, QString::fromStdString(panel.title),
                                   QFont("DejaVu Sans", 9, QFont::Bold));
      plot->plotLayout()->addElement(row++, 0, t);
    }
    auto* rect = new QCPAxisRect(plot);
    plot->plotLayout()->addElement(row++, 0, rect);
    rect->setRangeDrag(Qt::Horizontal | Qt::Vertical);
    rect->setRangeZoom(Qt::Horizontal | Qt::Vertical);
    for (QCPAxis* a : rect->axes()) a->grid()->setVisible(true);
    QCPAxis* xAxis = rect->axis(QCPAxis::atBottom);
    QCPAxis* yAxis = rect->axis(QCPAxis::atLeft);
    setupAxis(xAxis, panel.x);
    setupAxis(yAxis, panel.y);
    xAxis->grid()->setSubGridVisible(panel.x.log);
    yAxis->grid()->setSubGridVisible(panel.y.log);

    QCPLegend* legend = nullptr;
    if (panel.legend && panel.dataCurveCount() + 1 > 1) {
      legend = new QCPLegend;
      if (spec.legendsBeside) {
        // Beside the plot area (column 1 of the panel's row): it never covers the axes or the
        // ends of the curves.
        plot->plotLayout()->addElement(row - 1, 1, legend);
        legend->setMaximumSize(220, QWIDGETSIZE_MAX);
        legend->setProperty("maxqPanel", QVariant::fromValue(reinterpret_cast<quintptr>(rect)));
      } else {
        rect->insetLayout()->addElement(legend, Qt::AlignTop | Qt::AlignRight);
      }
      legend->setLayer("legend");
      legend->setFont(QFont("DejaVu Sans", 8));
      legend->setBrush(QBrush(QColor(255, 255, 255, 220)));
    }
    paletteIndex = 0;  // each panel starts the palette again: nominal is the same colour everywhere
    for (const PlotCurve& c : panel.curves) {
      const int n = static_cast<int>(std::min(c.x.size(), c.y.size()));
      QPen pen = penFor(c, paletteIndex);
      QCPAbstractPlottable* plottable = nullptr;
      if (c.parametric) {
        auto* curve = new QCPCurve(xAxis, yAxis);
        QVector<double> t(n), x(n), y(n);
        for (int i = 0; i < n; ++i) {
          t[i] = i;
          x[i] = c.x[i];
          y[i] = c.y[i];
        }
        curve->setData(t, x, y, true);
        curve->setPen(pen);
        if (c.line == LineStyle::None) curve->setLineStyle(QCPCurve::lsNone);
        if (c.markers)
          curve->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssPlus, pen.color(), 10));
        plottable = curve;
      } else {
        auto* graph = new QCPGraph(xAxis, yAxis);
        QVector<double> x(n), y(n);
        for (int i = 0; i < n; ++i) {
          x[i] = c.x[i];
          y[i] = c.y[i];
        }
        graph->setData(x, y, true);
        graph->setAdaptiveSampling(true);
        graph->setPen(pen);
        if (c.line == LineStyle::None) graph->setLineStyle(QCPGraph::lsNone);
        if (c.markers)
          graph->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, pen.color(), 6));
        plottable = graph;
      }
      plottable->setName(QString::fromStdString(c.name));
      if (c.role == CurveRole::Grid) plottable->setSelectable(QCP::stNone);
      if (legend && c.role != CurveRole::Grid) plottable->addToLegend(legend);
    }
    for (const PlotLabel& l : panel.labels) {
      auto* text = new QCPItemText(plot);
      text->setClipAxisRect(rect);
      text->setClipToAxisRect(true);
      text->position->setAxes(xAxis, yAxis);
      text->position->setType(QCPItemPosition::ptPlotCoords);
      text->position->setCoords(l.x, l.y);
      text->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
      text->setText(QString::fromStdString(l.text));
      text->setFont(QFont("DejaVu Sans", 7));
      text->setColor(QColor("#606060"));
    }
    fitAxis(xAxis, panel.x, panel, true);
    fitAxis(yAxis, panel.y, panel, false);
    for (const PlotMark& m : spec.marks) {
      const QColor color(m.x1 > m.x0 ? "#d62728" : "#404040");
      if (m.x1 > m.x0) {
        auto* band = new QCPItemRect(plot);
        band->setClipAxisRect(rect);
        band->setClipToAxisRect(true);
        band->topLeft->setAxes(xAxis, yAxis);
        band->bottomRight->setAxes(xAxis, yAxis);
        band->topLeft->setTypeX(QCPItemPosition::ptPlotCoords);
        band->topLeft->setTypeY(QCPItemPosition::ptAxisRectRatio);
        band->bottomRight->setTypeX(QCPItemPosition::ptPlotCoords);
        band->bottomRight->setTypeY(QCPItemPosition::ptAxisRectRatio);
        band->topLeft->setAxisRect(rect);
        band->bottomRight->setAxisRect(rect);
        band->topLeft->setCoords(m.x0, 0.0);
        band->bottomRight->setCoords(m.x1, 1.0);
        band->setPen(Qt::NoPen);
        band->setBrush(QColor(color.red(), color.green(), color.blue(), 40));
        band->setObjectName(QString::fromStdString(m.text));
      } else {
        auto* line = new QCPItemStraightLine(plot);
        line->setClipAxisRect(rect);
        line->setClipToAxisRect(true);
        line->point1->setAxes(xAxis, yAxis);
        line->point2->setAxes(xAxis, yAxis);
        line->point1->setCoords(m.x0, 0.0);
        line->point2->setCoords(m.x0, 1.0);
        line->setPen(QPen(color, 1.0, Qt::DashLine));
        line->setObjectName(QString::fromStdString(m.text));
      }
    }
  }
  if (spec.legendsBeside && plot->plotLayout()->columnCount() > 1) {
    plot->plotLayout()->setColumnStretchFactor(0, 1.0);
    plot->plotLayout()->setColumnStretchFactor(1, 0.001);  // the legends take only their own width
  }
  // One time axis: zoom and pan on a panel move every panel of the figure.
  if (spec.linkX) {
    const auto linked = panelRects(plot);
    auto busy = std::make_shared<bool>(false);  // no echo back to the panel that moved
    for (QCPAxisRect* r : linked) {
      QCPAxis* source = r->axis(QCPAxis::atBottom);
      QObject::connect(source, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), plot,
                       [linked, source, busy](const QCPRange& range) {
                         if (*busy) return;
                         *busy = true;
                         for (QCPAxisRect* other : linked)
                           if (other->axis(QCPAxis::atBottom) != source)
                             other->axis(QCPAxis::atBottom)->setRange(range);
                         *busy = false;
                       });
    }
  }
  // Align the left edges of stacked panels so their x axes line up.
  auto rects = panelRects(plot);
  if (rects.size() > 1) {
    auto* group = new QCPMarginGroup(plot);
    for (QCPAxisRect* r : rects) r->setMarginGroup(QCP::msLeft | QCP::msRight, group);
  }
  plot->replot();
}

void resetRanges(const PlotSpec& spec, QCustomPlot* plot) {
  auto rects = panelRects(plot);
  for (size_t i = 0; i < rects.size() && i < spec.panels.size(); ++i) {
    fitAxis(rects[i]->axis(QCPAxis::atBottom), spec.panels[i].x, spec.panels[i], true);
    fitAxis(rects[i]->axis(QCPAxis::atLeft), spec.panels[i].y, spec.panels[i], false);
  }
  plot->replot();
}

bool exportPlot(const PlotSpec& spec, QCustomPlot* plot, const QString& path, int width, int height,
                QString* error) {
  const QString ext = QFileInfo(path).suffix().toLower();
  auto fail = [&](const QString& why) {
    if (error) *error = QString("cannot write '%1': %2").arg(path, why);
    return false;
  };
  bool ok = false;
  if (ext == "png") {
    ok = plot->savePng(path, width, height);
  } else if (ext == "pdf") {
    ok = plot->savePdf(path, width, height);
  } else if (ext == "svg") {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(QSize(width, height));
    gen.setViewBox(QRect(0, 0, width, height));
    gen.setTitle(QString::fromStdString(spec.title));
    QCPPainter painter;
    if (!painter.begin(&gen)) return fail("the SVG generator could not open the file");
    plot->toPainter(&painter, width, height);
    painter.end();
    ok = QFileInfo(path).exists() && QFileInfo(path).size() > 0;
  } else if (ext == "csv") {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
      return fail(f.errorString());
    const std::string text = toCsv(spec);
    ok = f.write(text.data(), static_cast<qint64>(text.size())) == static_cast<qint64>(text.size());
  } else {
    return fail("unknown extension '." + ext + "' (use .png, .pdf, .svg or .csv)");
  }
  if (!ok) return fail("the file could not be written");
  return true;
}

std::vector<DrawnPanel> describe(QCustomPlot* plot) {
  std::vector<DrawnPanel> out;
  for (QCPAxisRect* r : panelRects(plot)) {
    DrawnPanel d;
    QCPAxis* x = r->axis(QCPAxis::atBottom);
    QCPAxis* y = r->axis(QCPAxis::atLeft);
    d.xLo = x->range().lower;
    d.xHi = x->range().upper;
    d.yLo = y->range().lower;
    d.yHi = y->range().upper;
    d.xLog = x->scaleType() == QCPAxis::stLogarithmic;
    d.yLog = y->scaleType() == QCPAxis::stLogarithmic;
    for (QCPAbstractPlottable* p : r->plottables()) {
      ++d.plottables;
      if (auto* g = qobject_cast<QCPGraph*>(p))
        d.pointCounts.push_back(g->data()->size());
      else if (auto* c = qobject_cast<QCPCurve*>(p))
        d.pointCounts.push_back(c->data()->size());
      else
        d.pointCounts.push_back(0);
    }
    for (QCPLayoutElement* e : r->insetLayout()->elements(false))
      if (auto* leg = qobject_cast<QCPLegend*>(e)) d.legendItems += leg->itemCount();
    for (QCPLayoutElement* e : plot->plotLayout()->elements(false))  // legends beside the panel
      if (auto* leg = qobject_cast<QCPLegend*>(e);
          leg && leg->property("maxqPanel").value<quintptr>() == reinterpret_cast<quintptr>(r))
        d.legendItems += leg->itemCount();
    out.push_back(d);
  }
  return out;
}

bool coordinatesAt(QCustomPlot* plot, double px, double py, int& panel, double& x, double& y) {
  auto rects = panelRects(plot);
  for (size_t i = 0; i < rects.size(); ++i) {
    if (!rects[i]->rect().contains(QPoint(static_cast<int>(px), static_cast<int>(py)))) continue;
    panel = static_cast<int>(i);
    x = rects[i]->axis(QCPAxis::atBottom)->pixelToCoord(px);
    y = rects[i]->axis(QCPAxis::atLeft)->pixelToCoord(py);
    return true;
  }
  return false;
}

// ---- offscreen rendering without Qt in the caller ----

bool renderPlot(const PlotSpec& spec, const std::string& path, int width, int height,
                std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (spec.panels.empty()) return fail("cannot write '" + path + "': the plot has no panels");
  if (const std::string bad = spec.inconsistency(); !bad.empty())
    return fail("cannot write '" + path + "': " + bad);
  if (width < 16 || height < 16 || width > 20000 || height > 20000)
    return fail("cannot write '" + path + "': size " + std::to_string(width) + "x" +
                std::to_string(height) + " is outside 16..20000 pixels");
  // A QApplication is needed for fonts and widgets; make one (offscreen) when the caller has none.
  // It is deleted by an atexit handler registered right after it is made, so it goes before the
  // Qt globals it created (a function-static unique_ptr would destroy it after them: a crash at
  // process exit).
  static QApplication* ownApp = nullptr;
  if (!QApplication::instance()) {
    if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 0);
    // Qt's own start-up chatter ("QStandardPaths: XDG_RUNTIME_DIR not set, defaulting to ...")
    // is not a message of ours: the command line prints only its own diagnostics.
    static QtMessageHandler previous = qInstallMessageHandler(
        [](QtMsgType type, const QMessageLogContext& context, const QString& message) {
          if (message.startsWith(QLatin1String("QStandardPaths: "))) return;
          if (previous)
            previous(type, context, message);
          else
            fprintf(stderr, "%s\n", qPrintable(message));
        });
    static int argc = 1;
    static char name[] = "maxq-render";
    static char* argv[] = {name, nullptr};
    ownApp = new QApplication(argc, argv);
    std::atexit([] {
      delete ownApp;
      ownApp = nullptr;
    });
  } else if (!qobject_cast<QApplication*>(QCoreApplication::instance())) {
    return fail("cannot write '" + path +
                "': a QCoreApplication exists but widgets need a QApplication");
  }
  QCustomPlot plot;
  plot.resize(width, height);
  drawPlot(spec, &plot);
  QString qerr;
  if (!exportPlot(spec, &plot, QString::fromStdString(path), width, height, &qerr))
    return fail(qerr.toStdString());
  return true;
}

}  // namespace maxq::plot
