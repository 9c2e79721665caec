#include "apps/figures/figure_data.hpp"

#include <unistd.h>

#include <H5Cpp.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "apps/common/output_file.hpp"
#include "apps/common/table_text.hpp"
#include "core/errors.hpp"
#include "core/h5_layer.hpp"

namespace granrheo::apps {
namespace {

namespace fs = std::filesystem;

void number(const H5::H5Object& o, const char* name, double v) { core::h5::write_number(o, name, v); }

void numbers(const H5::Group& g, const char* name, const std::vector<double>& v) {
  if (!v.empty()) core::h5::write_column(g, name, v);
}

/// Entry k of `v` for the CSV: empty where missing or not finite.
std::string csv_entry(const std::vector<double>& v, std::size_t k) {
  return k < v.size() && std::isfinite(v[k]) ? csv_number(v[k]) : "";
}

}  // namespace

void write_figure_data(const FigureData& f, const std::string& dir) {
  const std::string h5 = (fs::path(dir) / (f.name + ".h5")).string();
  core::h5::write_file_atomically(h5, [&](H5::H5File& file) {
    write_text_attribute(file, "format", "granrheo-figure");
    write_text_attribute(file, "name", f.name);
    write_text_attribute(file, "title", f.title);
    write_text_attribute(file, "question", f.question);
    number(file, "rows", f.rows);
    number(file, "cols", f.cols);
    number(file, "width", f.width);
    number(file, "height", f.height);
    std::string findings;
    for (const auto& line : f.findings) findings += line + "\n";
    write_text_attribute(file, "findings", findings);
    H5::Group panels = file.createGroup("panels");
    for (std::size_t k = 0; k < f.panels.size(); ++k) {
      const Panel& p = f.panels[k];
      H5::Group g = panels.createGroup(std::to_string(k));
      write_text_attribute(g, "label", p.label);
      number(g, "row", p.row);
      number(g, "col", p.col);
      write_text_attribute(g, "xlabel", p.xlabel);
      write_text_attribute(g, "ylabel", p.ylabel);
      write_text_attribute(g, "xscale", p.xscale);
      write_text_attribute(g, "yscale", p.yscale);
      write_text_attribute(g, "note", p.note);
      number(g, "inset", p.inset ? 1.0 : 0.0);
      number(g, "host", p.host);
      number(g, "equal_aspect", p.equal_aspect ? 1.0 : 0.0);
      numbers(g, "xlim", p.xlim);
      numbers(g, "ylim", p.ylim);
    }
    H5::Group series = file.createGroup("series");
    for (std::size_t k = 0; k < f.series.size(); ++k) {
      const Series& s = f.series[k];
      H5::Group g = series.createGroup(std::to_string(k));
      number(g, "panel", s.panel);
      write_text_attribute(g, "label", s.label);
      write_text_attribute(g, "kind", s.kind);
      write_text_attribute(g, "marker", s.marker);
      write_text_attribute(g, "linestyle", s.linestyle);
      write_text_attribute(g, "color", s.color);
      write_text_attribute(g, "colormap", s.colormap);
      write_text_attribute(g, "color_label", s.color_label);
      number(g, "log_color", s.log_color ? 1.0 : 0.0);
      number(g, "open", s.open ? 1.0 : 0.0);
      numbers(g, "x", s.x);
      numbers(g, "y", s.y);
      numbers(g, "xerr", s.xerr);
      numbers(g, "yerr", s.yerr);
      numbers(g, "c", s.c);
      numbers(g, "size", s.size);
    }
  }, "figure data");

  write_atomically((fs::path(dir) / (f.name + ".csv")).string(), [&](std::ostream& o) {
    o << "series,label,panel,kind,x,y,xerr,yerr,c\n";
    for (std::size_t k = 0; k < f.series.size(); ++k) {
      const Series& s = f.series[k];
      if (s.kind == "spheres") continue;  // snapshots are in the HDF5 file only
      for (std::size_t i = 0; i < s.x.size(); ++i)
        o << k << "," << csv_field(s.label) << "," << f.panels[static_cast<std::size_t>(s.panel)].label << ","
          << s.kind << "," << csv_entry(s.x, i) << "," << csv_entry(s.y, i) << "," << csv_entry(s.xerr, i)
          << "," << csv_entry(s.yerr, i) << "," << csv_entry(s.c, i) << "\n";
    }
  });

  write_atomically((fs::path(dir) / (f.name + ".md")).string(), [&](std::ostream& o) {
    o << "# " << f.title << "\n\n**Question.** " << f.question << "\n\n**Findings** (" << f.name
      << ".png; data in " << f.name << ".csv and " << f.name << ".h5):\n\n";
    for (const auto& line : f.findings) o << "- " << line << "\n";
  });
  for (const auto& file : f.files)
    write_atomically((fs::path(dir) / file.name).string(), [&](std::ostream& o) { o << file.text; });
}

}  // namespace granrheo::apps
