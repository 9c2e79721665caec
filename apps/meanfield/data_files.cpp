#include "apps/meanfield/data_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "apps/common/output_file.hpp"
#include "core/errors.hpp"

namespace granrheo::apps {

namespace {

/// Numeric rows of a text file with between min and max columns each.
std::vector<std::vector<double>> read_rows(const std::string& path, std::size_t min_columns,
                                           std::size_t max_columns, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(what + " file " + path + " cannot be read: check that it exists");
  std::vector<std::vector<double>> rows;
  std::string line;
  bool first = true;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    std::vector<double> row;
    bool numeric = true;
    for (const auto& t : tokens) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(t.c_str(), &end);
      if (end != t.c_str() + t.size() || errno == ERANGE) {
        numeric = false;
        break;
      }
      row.push_back(v);
    }
    const std::string where = what + " file " + path + ", line " + std::to_string(number);
    if (!numeric) {
      if (first && rows.empty()) {  // header
        first = false;
        continue;
      }
      throw InputError(where + ": \"" + line + "\" is not a row of numbers");
    }
    first = false;
    if (row.size() < min_columns || row.size() > max_columns)
      throw InputError(where + ": " + std::to_string(row.size()) + " columns, expected " +
                       (min_columns == max_columns ? std::to_string(min_columns)
                                                   : std::to_string(min_columns) + " to " + std::to_string(max_columns)));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(what + " file " + path + ": no data rows (the file is empty)");
  return rows;
}

}  // namespace

std::vector<meanfield::RheologyRun> read_rheology_runs(const std::string& path) {
  const auto rows = read_rows(path, 4, 6, "fit data");
  std::vector<meanfield::RheologyRun> runs;
  for (const auto& r : rows) {
    meanfield::RheologyPoint p{r[1], r[2], r[3]};
    if (r.size() > 4) p.friction_error = r[4];
    if (r.size() > 5) p.volume_fraction_error = r[5];
    auto run = std::find_if(runs.begin(), runs.end(), [&](const auto& x) { return x.mu_p == r[0]; });
    if (run == runs.end()) run = runs.insert(runs.end(), {r[0], {}});
    run->points.push_back(p);
  }
  return runs;
}

void write_rheology_runs(const std::string& path, const std::vector<meanfield::RheologyRun>& runs) {
  write_atomically(path, [&](std::ostream& out) {
    out << "mu_p,I,mu,phi,mu_err,phi_err\n" << std::setprecision(12);
    for (const auto& run : runs)
      for (const auto& p : run.points)
        out << run.mu_p << ',' << p.inertial_number << ',' << p.friction << ',' << p.volume_fraction
            << ',' << p.friction_error << ',' << p.volume_fraction_error << '\n';
  });
}

contact::TableFriction read_friction_table(const std::string& path) {
  const auto rows = read_rows(path, 2, 2, "friction table");
  std::vector<double> forces, mu;
  for (const auto& r : rows) {
    forces.push_back(r[0]);
    mu.push_back(r[1]);
  }
  return contact::TableFriction(forces, mu);
}

}  // namespace granrheo::apps
