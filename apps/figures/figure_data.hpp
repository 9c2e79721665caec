#pragma once
// The data of one figure, in a form that says how to draw it: panels (axes, scales, labels)
// and series (points with error bars, lines, spheres of a snapshot), plus the statement of
// what the figure shows and its closing numbers. Written as FIG.h5 (read by
// apps/scripts/plot_figure.py, the one renderer of every figure) and FIG.csv (long format).
#include <string>
#include <vector>

namespace granrheo::apps {

struct Panel {
  std::string label;            ///< "(a)"
  int row = 0, col = 0;
  std::string xlabel, ylabel;   ///< matplotlib mathtext allowed
  std::string xscale = "linear", yscale = "linear";
  std::vector<double> xlim, ylim;  ///< empty: automatic
  std::string note;             ///< text drawn in the panel (e.g. which phi)
  bool inset = false;           ///< drawn as an inset of panel `host`
  int host = -1;
  bool equal_aspect = false;
};

struct Series {
  int panel = 0;
  std::string label;            ///< legend entry ("" : none)
  std::string kind = "points";  ///< points | line | spheres
  std::string marker = "o";
  std::string linestyle = "-";
  std::string color;            ///< matplotlib colour; "" with `c` set: colour map
  std::string colormap = "viridis";
  std::string color_label;      ///< colour-bar label (with `c`)
  bool log_color = false;
  bool open = false;            ///< hollow markers
  std::vector<double> x, y, xerr, yerr, c, size;  ///< size: sphere diameters (kind spheres)
};

/// A file a figure writes beside its data (e.g. fig4's fitted rheology.toml).
struct CompanionFile {
  std::string name;  ///< file name within the figure's folder
  std::string text;
};

struct FigureData {
  std::string name;      ///< fig2
  std::string title;     ///< one line: what is plotted
  std::string question;  ///< the physics question it answers
  int rows = 1, cols = 1;
  double width = 10.0, height = 4.5;  ///< [inch]
  std::vector<Panel> panels;
  std::vector<Series> series;
  std::vector<std::string> findings;  ///< closing numbers: what it shows, distance from the paper
  std::vector<CompanionFile> files;   ///< written beside the data

  int add_panel(Panel p) {
    panels.push_back(std::move(p));
    return static_cast<int>(panels.size()) - 1;
  }
  Series& add(Series s) {
    series.push_back(std::move(s));
    return series.back();
  }
};

/// Writes DIR/NAME.h5, DIR/NAME.csv, the caption DIR/NAME.md (title, question, findings) and
/// the companion files, each atomically.
void write_figure_data(const FigureData& figure, const std::string& dir);

}  // namespace granrheo::apps
