#include "apps/figures/figure_data.hpp"

#include <unistd.h>

#include <H5Cpp.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "apps/common/output_file.hpp"
#include "core/errors.hpp"

namespace granrheo::apps {
namespace {

namespace fs = std::filesystem;

const H5::StrType& text_type() {
  static const H5::StrType t = [] {
    H5::StrType s(H5::PredType::C_S1, H5T_VARIABLE);
    s.setCset(H5T_CSET_UTF8);
    return s;
  }();
  return t;
}

void text(const H5::H5Object& o, const char* name, const std::string& v) {
  H5::Attribute a = o.createAttribute(name, text_type(), H5::DataSpace(H5S_SCALAR));
  const char* c = v.c_str();
  a.write(text_type(), &c);
}

void number(const H5::H5Object& o, const char* name, double v) {
  H5::Attribute a = o.createAttribute(name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &v);
}

void numbers(const H5::Group& g, const char* name, const std::vector<double>& v) {
  if (v.empty()) return;
  const hsize_t n = v.size();
  H5::DataSet ds = g.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n));
  ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

std::string csv_number(const std::vector<double>& v, std::size_t k) {
  if (k >= v.size() || !std::isfinite(v[k])) return "";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v[k]);
  return ec == std::errc{} ? std::string(buf, end) : "";
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void write_figure_data(const FigureData& f, const std::string& dir) {
  const std::string h5 = (fs::path(dir) / (f.name + ".h5")).string();
  const std::string tmp = h5 + ".tmp" + std::to_string(getpid());
  try {
    H5::Exception::dontPrint();
    H5::H5File file(tmp, H5F_ACC_TRUNC);
    text(file, "format", "granrheo-figure");
    text(file, "name", f.name);
    text(file, "title", f.title);
    text(file, "question", f.question);
    number(file, "rows", f.rows);
    number(file, "cols", f.cols);
    number(file, "width", f.width);
    number(file, "height", f.height);
    std::string findings;
    for (const auto& line : f.findings) findings += line + "\n";
    text(file, "findings", findings);
    H5::Group panels = file.createGroup("panels");
    for (std::size_t k = 0; k < f.panels.size(); ++k) {
      const Panel& p = f.panels[k];
      H5::Group g = panels.createGroup(std::to_string(k));
      text(g, "label", p.label);
      number(g, "row", p.row);
      number(g, "col", p.col);
      text(g, "xlabel", p.xlabel);
      text(g, "ylabel", p.ylabel);
      text(g, "xscale", p.xscale);
      text(g, "yscale", p.yscale);
      text(g, "note", p.note);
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
      text(g, "label", s.label);
      text(g, "kind", s.kind);
      text(g, "marker", s.marker);
      text(g, "linestyle", s.linestyle);
      text(g, "color", s.color);
      text(g, "colormap", s.colormap);
      text(g, "color_label", s.color_label);
      number(g, "log_color", s.log_color ? 1.0 : 0.0);
      number(g, "open", s.open ? 1.0 : 0.0);
      numbers(g, "x", s.x);
      numbers(g, "y", s.y);
      numbers(g, "xerr", s.xerr);
      numbers(g, "yerr", s.yerr);
      numbers(g, "c", s.c);
      numbers(g, "size", s.size);
    }
    file.close();
  } catch (const H5::Exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw InputError("figure data " + h5 + " cannot be written: " + e.getDetailMsg());
  }
  fs::rename(tmp, h5);

  write_atomically((fs::path(dir) / (f.name + ".csv")).string(), [&](std::ostream& o) {
    o << "series,label,panel,kind,x,y,xerr,yerr,c\n";
    for (std::size_t k = 0; k < f.series.size(); ++k) {
      const Series& s = f.series[k];
      if (s.kind == "spheres") continue;  // snapshots are in the HDF5 file only
      for (std::size_t i = 0; i < s.x.size(); ++i)
        o << k << "," << csv_text(s.label) << "," << f.panels[static_cast<std::size_t>(s.panel)].label << ","
          << s.kind << "," << csv_number(s.x, i) << "," << csv_number(s.y, i) << "," << csv_number(s.xerr, i)
          << "," << csv_number(s.yerr, i) << "," << csv_number(s.c, i) << "\n";
    }
  });
}

}  // namespace granrheo::apps
