#include "apps/network/network_file.hpp"

#include <H5Cpp.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "apps/common/output_file.hpp"
#include "core/errors.hpp"
#include "core/h5_layer.hpp"

namespace granrheo::apps {

std::vector<NamedNetworkValue> named_values(const network::NetworkSummary& s) {
  return {{"mean_force", s.mean_normal_force, "N"},
          {"mean_force_pd2", s.mean_normal_force_ratio, "-"},
          {"f0", s.tail_decay_force, "N"},
          {"f0_pd2", s.tail_decay_force_ratio, "-"},
          {"fraction_above_critical", s.fraction_above_critical, "-"},
          {"fraction_high_friction", s.fraction_high_friction, "-"},
          {"fraction_sliding", s.fraction_sliding, "-"},
          {"effective_friction", s.effective_friction, "-"},
          {"coordination", s.coordination, "-"},
          {"coordination_without_rattlers", s.coordination_without_rattlers, "-"},
          {"rattler_fraction", s.rattler_fraction, "-"},
          {"strong_contact_fraction", s.strong_contact_fraction, "-"},
          {"strong_components", s.strong_components, "-"},
          {"largest_strong_component", s.largest_strong_component, "grains"},
          {"percolating_fraction", s.percolating_fraction, "-"},
          {"fabric_anisotropy", s.fabric_anisotropy, "-"},
          {"fabric_angle_xz", s.fabric_angle_xz, "rad"}};
}

namespace {

namespace h5 = core::h5;

void write_vector(H5::Group& g, const std::string& name, const std::vector<double>& v) { h5::write_column(g, name, v); }

void write_attribute(H5::H5Object& o, const std::string& name, double v) { h5::write_number(o, name, v); }

void write_attribute(H5::H5Object& o, const std::string& name, const std::string& v) { h5::write_text(o, name, v); }

void write_histogram(H5::Group& parent, const std::string& name, const network::ForceHistogram& h) {
  H5::Group g = parent.createGroup(name);
  write_vector(g, "edges", h.edges);
  write_vector(g, "center", h.centres);
  write_vector(g, "density", h.density);
  write_vector(g, "error", h.density_error);
}

}  // namespace

void write_network_h5(const std::string& path, const std::vector<NetworkRunResult>& results) {
  h5::write_file_atomically(path, [&](H5::H5File& file) {
      write_attribute(file, "format", "granrheo-network");
      write_attribute(file, "format_version", 1.0);
      H5::Group runs = file.createGroup("runs");
      for (std::size_t k = 0; k < results.size(); ++k) {
        const auto& r = results[k];
        std::ostringstream name;
        name << std::setw(6) << std::setfill('0') << k;
        H5::Group g = runs.createGroup(name.str());
        write_attribute(g, "file", r.run.path);
        write_attribute(g, "inertial_number", r.run.inertial_number);
        write_attribute(g, "inertial_number_error", r.run.inertial_number_error);
        write_attribute(g, "pressure", r.run.pressure);
        write_attribute(g, "diameter", r.run.diameter);
        write_attribute(g, "snapshots", static_cast<double>(r.summary.snapshots));
        write_attribute(g, "contacts", static_cast<double>(r.summary.contacts));
        H5::Group values = g.createGroup("values");
        for (const auto& v : named_values(r.summary)) {
          const double mv[2] = {v.value.mean, v.value.error};
          H5::DataSet ds = h5::write_dataset(values, v.name, mv, 2);
          write_attribute(ds, "unit", v.unit);
        }
        write_histogram(g, "force_linear", r.summary.linear_histogram);
        write_histogram(g, "force_log", r.summary.logarithmic_histogram);
        H5::Group fr = g.createGroup("friction");
        write_attribute(fr, "law", r.friction.law);
        for (auto [n, v] : {std::pair{"force_ratio", r.friction.force_ratio},
                            {"empirical", r.friction.empirical},
                            {"measured_forces", r.friction.measured_forces},
                            {"exponential", r.friction.exponential},
                            {"measured_shape", r.friction.measured_shape},
                            {"mu_exponential", r.friction.mu_exponential},
                            {"phi_exponential", r.friction.phi_exponential},
                            {"mu_measured_shape", r.friction.mu_measured_shape},
                            {"phi_measured_shape", r.friction.phi_measured_shape},
                            {"mu_run", r.friction.mu_run},
                            {"phi_run", r.friction.phi_run}})
          write_attribute(fr, n, v);
      }
  }, "network output");
}

void write_network_csv(const std::string& path, const std::vector<NetworkRunResult>& results) {
  write_atomically(path, [&](std::ostream& out) {
    out << std::setprecision(8) << "file,inertial_number,inertial_number_error,pressure,snapshots,contacts";
    if (results.empty()) return;
    for (const auto& v : named_values(results.front().summary)) out << ',' << v.name << ',' << v.name << "_error";
    out << ",effective_friction_exponential,effective_friction_measured_shape\n";
    for (const auto& r : results) {
      out << r.run.path << ',' << r.run.inertial_number << ',' << r.run.inertial_number_error << ','
          << r.run.pressure << ',' << r.summary.snapshots << ',' << r.summary.contacts;
      for (const auto& v : named_values(r.summary)) out << ',' << v.value.mean << ',' << v.value.error;
      out << ',' << r.friction.exponential << ',' << r.friction.measured_shape << "\n";
    }
  });
}

}  // namespace granrheo::apps
