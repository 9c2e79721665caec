// Result file of one run: HDF5 layout, XDMF companion, atomic write, reader (docs/output.md).
#include "rheometer/run_file.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "core/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/h5_layer.hpp"

namespace granrheo::rheometer {

namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "granrheo-run";
// Version 2: fixed-length strings (no global heap: a damaged variable-length string made HDF5
// itself crash), Fletcher-32 checksums on every non-empty dataset, a digest of the scene.
// Version 1 files are still read.
constexpr int kFormatVersion = 2;
constexpr int kOldestFormatVersion = 1;
constexpr int kSnapshotDigits = 6;

static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double),
              "N x 3 datasets are written straight from std::array<double, 3>");

// Root attributes that the layout itself uses; text and numeric attributes may not take them.
const std::set<std::string, std::less<>> kReservedRootAttributes = {
    "format", "format_version", "code_version", "seed", "box_lo", "box_hi"};

/// A file that opens as HDF5 but does not have the layout; turned into InputError with the path.
struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- HDF5 helpers -------------------------------------------------------------------------

/// 64-bit FNV-1a of a text, as 16 hex digits: the scene's digest, checked when it is read.
std::string text_digest(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

namespace h5 = core::h5;
using core::h5::create_ordered_group;
using core::h5::write_column;
using core::h5::write_dataset;
template <class T>
using H5Types = core::h5::Types<T>;

H5::DataSet write_rows3(const H5::Group& group, const std::string& name,
                        const std::vector<std::array<double, 3>>& v, const char* unit) {
  H5::DataSet ds = write_dataset(group, name, v.empty() ? nullptr : v.front().data(), v.size(), 3);
  h5::write_text(ds, "unit", unit);
  return ds;
}

// ---- reading helpers ----------------------------------------------------------------------

std::string read_string(const H5::Attribute& a, const std::string& where) {
  if (a.getTypeClass() != H5T_STRING) throw Malformed(where + " is not a string");
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

std::string read_string_attribute(const H5::H5Object& object, const std::string& name,
                                  const std::string& where) {
  if (!object.attrExists(name)) throw Malformed("missing attribute " + where + "@" + name);
  return read_string(object.openAttribute(name), where + "@" + name);
}

std::string read_optional_string_attribute(const H5::H5Object& object, const std::string& name,
                                           const std::string& where) {
  if (!object.attrExists(name)) return {};
  return read_string(object.openAttribute(name), where + "@" + name);
}

/// A scalar (or one-element) numeric attribute read as T.
template <class T>
T read_number_attribute(const H5::H5Object& object, const std::string& name,
                        const std::string& where, const H5::PredType& memory_type) {
  if (!object.attrExists(name)) throw Malformed("missing attribute " + where + "@" + name);
  H5::Attribute a = object.openAttribute(name);
  const H5T_class_t c = a.getTypeClass();
  if (c != H5T_FLOAT && c != H5T_INTEGER) throw Malformed(where + "@" + name + " is not a number");
  if (a.getSpace().getSimpleExtentNpoints() != 1)
    throw Malformed(where + "@" + name + " is not a single number");
  T value{};
  a.read(memory_type, &value);
  return value;
}

std::array<double, 3> read_vector3_attribute(const H5::H5Object& object, const std::string& name,
                                             const std::string& where) {
  if (!object.attrExists(name)) throw Malformed("missing attribute " + where + "@" + name);
  H5::Attribute a = object.openAttribute(name);
  if (a.getTypeClass() != H5T_FLOAT || a.getSpace().getSimpleExtentNpoints() != 3)
    throw Malformed(where + "@" + name + " is not 3 floating-point numbers");
  std::array<double, 3> v{};
  a.read(H5::PredType::NATIVE_DOUBLE, v.data());
  return v;
}

/// Dataset `name` of `group`: 1-d (cols == 0) or rows x cols; returns the rows.
template <class T>
std::vector<T> read_dataset(const H5::Group& group, const std::string& name,
                            const std::string& where, std::size_t cols = 0) {
  const std::string full = where + "/" + name;
  if (!group.nameExists(name)) throw Malformed("missing dataset " + full);
  if (group.childObjType(name) != H5O_TYPE_DATASET) throw Malformed(full + " is not a dataset");
  H5::DataSet ds = group.openDataSet(name);
  const H5T_class_t c = ds.getTypeClass();
  if (c != H5T_FLOAT && c != H5T_INTEGER) throw Malformed(full + " is not numeric");
  const H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  hsize_t dims[2] = {0, 0};
  if (cols == 0) {
    if (rank != 1) throw Malformed(full + " is not 1-d");
    space.getSimpleExtentDims(dims);
  } else {
    if (rank != 2) throw Malformed(full + " is not 2-d");
    space.getSimpleExtentDims(dims);
    if (dims[1] != cols)
      throw Malformed(full + " has " + std::to_string(dims[1]) + " columns, expected " +
                      std::to_string(cols));
  }
  // A damaged header can claim any size: never allocate more than the dataset stores.
  const hsize_t values = dims[0] * std::max<hsize_t>(cols, 1);
  if (values > 0 && (values > (hsize_t{1} << 40) / sizeof(T) || values * sizeof(T) > ds.getStorageSize()))
    throw Malformed(full + " claims " + std::to_string(values) + " values but stores " +
                    std::to_string(ds.getStorageSize()) + " bytes (the file is damaged)");
  std::vector<T> v(static_cast<std::size_t>(values));
  try {
    if (!v.empty()) ds.read(v.data(), H5Types<T>::memory());
  } catch (const H5::Exception&) {
    throw Malformed(full + " cannot be read: its checksum does not match or its storage is damaged");
  }
  return v;
}

std::vector<std::array<double, 3>> read_rows3(const H5::Group& group, const std::string& name,
                                              const std::string& where) {
  const std::vector<double> flat = read_dataset<double>(group, name, where, 3);
  std::vector<std::array<double, 3>> v(flat.size() / 3);
  for (std::size_t r = 0; r < v.size(); ++r) v[r] = {flat[3 * r], flat[3 * r + 1], flat[3 * r + 2]};
  return v;
}

H5::Group open_group(const H5::Group& parent, const std::string& name, const std::string& where) {
  if (!parent.nameExists(name)) throw Malformed("missing group " + where + name);
  if (parent.childObjType(name) != H5O_TYPE_GROUP) throw Malformed(where + name + " is not a group");
  return parent.openGroup(name);
}

/// Member names in creation order where the group tracks it, else in name order.
std::vector<std::string> member_names(const H5::Group& group) {
  std::vector<std::string> names;
  H5_index_t index = H5_INDEX_NAME;
  const hid_t gcpl = H5Gget_create_plist(group.getId());
  if (gcpl >= 0) {
    unsigned flags = 0;
    if (H5Pget_link_creation_order(gcpl, &flags) >= 0 && (flags & H5P_CRT_ORDER_INDEXED) != 0)
      index = H5_INDEX_CRT_ORDER;
    H5Pclose(gcpl);
  }
  hsize_t position = 0;
  const auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  if (H5Literate(group.getId(), index, H5_ITER_INC, &position, collect, &names) < 0)
    throw H5::GroupIException("member_names", "H5Literate failed");
  return names;
}

/// Names of the attributes of an object (name order).
std::vector<std::string> attribute_names(const H5::H5Object& object) {
  std::vector<std::string> names;
  hsize_t position = 0;
  const auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  if (H5Aiterate2(object.getId(), H5_INDEX_NAME, H5_ITER_INC, &position, collect, &names) < 0)
    throw H5::AttributeIException("attribute_names", "H5Aiterate2 failed");
  return names;
}

// ---- layout -------------------------------------------------------------------------------

std::string snapshot_name(std::size_t k) {
  std::string digits = std::to_string(k);
  if (digits.size() < static_cast<std::size_t>(kSnapshotDigits))
    digits.insert(0, kSnapshotDigits - digits.size(), '0');
  return digits;
}

/// Rejects records that the layout cannot hold, before any file is created.
void validate(const std::string& path, const RunRecord& r) {
  const auto fail = [&](const std::string& what) {
    throw InputError("cannot write run file '" + path + "': " + what);
  };
  const auto check_link_name = [&](const std::string& kind, const std::string& name) {
    if (name.empty() || name == "." || name.find('/') != std::string::npos)
      fail(kind + " name '" + name + "' is not allowed (must be non-empty, without '/')");
  };
  const TimeSeries& s = r.series;
  if (s.units.size() != s.names.size() || s.columns.size() != s.names.size())
    fail("series has " + std::to_string(s.names.size()) + " names, " +
         std::to_string(s.units.size()) + " units and " + std::to_string(s.columns.size()) +
         " columns");
  std::set<std::string> seen;
  for (std::size_t c = 0; c < s.names.size(); ++c) {
    check_link_name("series column", s.names[c]);
    if (!seen.insert(s.names[c]).second) fail("series column '" + s.names[c] + "' appears twice");
    if (s.columns[c].size() != s.columns.front().size())
      fail("series column '" + s.names[c] + "' has " + std::to_string(s.columns[c].size()) +
           " rows, column '" + s.names.front() + "' has " +
           std::to_string(s.columns.front().size()));
  }
  const Profile& p = r.profile;
  for (const auto* v : {&p.velocity_x, &p.velocity_x_error, &p.volume_fraction,
                        &p.volume_fraction_error})
    if (v->size() != p.z.size())
      fail("profile arrays differ in length (z has " + std::to_string(p.z.size()) + " bins)");
  seen.clear();
  for (const SteadyValue& v : r.results) {
    check_link_name("result", v.name);
    if (!seen.insert(v.name).second) fail("result '" + v.name + "' appears twice");
  }
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& sn = r.snapshots[k];
    const std::size_t n = sn.position.size();
    if (sn.velocity.size() != n || sn.radius.size() != n || sn.id.size() != n ||
        sn.body.size() != n)
      fail("snapshot " + std::to_string(k) + " has arrays of different lengths (" +
           std::to_string(n) + " positions)");
    if (!sn.has_contacts && !sn.contacts.empty())
      fail("snapshot " + std::to_string(k) + " has contacts but has_contacts is false");
  }
  for (const auto& [name, value] : r.text_attributes) {
    (void)value;
    if (name.empty()) fail("an attribute name is empty");
    if (kReservedRootAttributes.count(name) != 0)
      fail("attribute name '" + name + "' is reserved by the file layout");
    if (r.numeric_attributes.count(name) != 0)
      fail("attribute '" + name + "' is both a text and a numeric attribute");
  }
  for (const auto& [name, value] : r.numeric_attributes) {
    (void)value;
    if (name.empty()) fail("an attribute name is empty");
    if (kReservedRootAttributes.count(name) != 0)
      fail("attribute name '" + name + "' is reserved by the file layout");
  }
}

void write_snapshot(const H5::Group& snapshots, const std::string& name, const Snapshot& s) {
  H5::Group g = snapshots.createGroup(name);
  h5::write_number(g, "time", s.time);
  h5::write_number(g, "strain", s.strain);
  write_rows3(g, "position", s.position, "m");
  write_rows3(g, "velocity", s.velocity, "m/s");
  if (!s.angular_velocity.empty()) write_rows3(g, "angular_velocity", s.angular_velocity, "rad/s");
  write_column(g, "radius", s.radius, "m");
  write_column(g, "id", s.id);
  write_column(g, "body", s.body);
  if (!s.has_contacts) return;
  H5::Group c = g.createGroup("contacts");
  const std::size_t m = s.contacts.size();
  std::vector<std::uint32_t> i(m), j(m);
  std::vector<double> fn(m), ft(m), mu(m);
  std::vector<std::uint8_t> sliding(m);
  std::vector<std::array<double, 3>> branch(m), force(m);
  for (std::size_t k = 0; k < m; ++k) {
    const ContactRow& row = s.contacts[k];
    i[k] = row.i;
    j[k] = row.j;
    fn[k] = row.normal_force;
    ft[k] = row.tangential_force;
    sliding[k] = row.sliding;
    mu[k] = row.friction_coefficient;
    branch[k] = row.branch;
    force[k] = row.force;
  }
  write_column(c, "i", i);
  write_column(c, "j", j);
  write_column(c, "normal_force", fn, "N");
  write_column(c, "tangential_force", ft, "N");
  write_column(c, "sliding", sliding);
  write_column(c, "friction_coefficient", mu, "-");
  write_rows3(c, "branch", branch, "m");
  write_rows3(c, "force", force, "N");
  // For the XDMF file: each contact as a segment from grain i's centre to i's centre minus
  // the branch (j's image touching i), so that chains across the periodic sides stay short.
  std::vector<std::pair<std::uint32_t, std::size_t>> index_of;  // (id, row), sorted by id
  for (std::size_t k = 0; k < s.id.size(); ++k) index_of.emplace_back(s.id[k], k);
  std::sort(index_of.begin(), index_of.end());
  std::vector<std::array<double, 3>> ends(2 * m);
  std::vector<std::uint32_t> nodes(2 * m);
  for (std::size_t k = 0; k < m; ++k) {
    const auto it = std::lower_bound(index_of.begin(), index_of.end(), std::pair{s.contacts[k].i, std::size_t{0}});
    if (it == index_of.end() || it->first != s.contacts[k].i)
      throw SimulationError("snapshot " + name + ": contact " + std::to_string(k) + " names grain " +
                            std::to_string(s.contacts[k].i) + ", which the snapshot does not hold");
    const auto& x = s.position[it->second];
    ends[2 * k] = x;
    ends[2 * k + 1] = {x[0] - branch[k][0], x[1] - branch[k][1], x[2] - branch[k][2]};
    nodes[2 * k] = static_cast<std::uint32_t>(2 * k), nodes[2 * k + 1] = static_cast<std::uint32_t>(2 * k + 1);
  }
  write_rows3(c, "segment_ends", ends, "m");
  write_dataset(c, "segment_nodes", nodes.empty() ? nullptr : nodes.data(), m, 2);
}

void write_hdf5(H5::H5File& file, const RunRecord& r) {
  {
    h5::write_text(file, "format", kFormat);
    {
      H5::Attribute a =
          file.createAttribute("format_version", H5::PredType::STD_I32LE, H5::DataSpace(H5S_SCALAR));
      const int version = kFormatVersion;
      a.write(H5::PredType::NATIVE_INT, &version);
    }
    h5::write_text(file, "code_version", r.code_version);
    {
      H5::Attribute a =
          file.createAttribute("seed", H5::PredType::STD_U64LE, H5::DataSpace(H5S_SCALAR));
      const std::uint64_t seed = r.seed;
      a.write(H5::PredType::NATIVE_UINT64, &seed);
    }
    h5::write_vector3(file, "box_lo", r.box_lo);
    h5::write_vector3(file, "box_hi", r.box_hi);
    for (const auto& [name, value] : r.text_attributes) h5::write_text(file, name, value);
    for (const auto& [name, value] : r.numeric_attributes) h5::write_number(file, name, value);

    {
      const H5::StrType type = h5::text_type(r.scene_toml.size());
      H5::DataSet scene = file.createDataSet("scene", type, H5::DataSpace(H5S_SCALAR));
      scene.write(r.scene_toml, type);
      h5::write_text(scene, "digest", text_digest(r.scene_toml));
    }
    {
      H5::Group series = create_ordered_group(file, "series");
      for (std::size_t c = 0; c < r.series.names.size(); ++c)
        write_column(series, r.series.names[c], r.series.columns[c], r.series.units[c].c_str());
    }
    {
      H5::Group profile = create_ordered_group(file, "profile");
      const Profile& p = r.profile;
      write_column(profile, "z", p.z, "m");
      write_column(profile, "velocity_x", p.velocity_x, "m/s");
      write_column(profile, "velocity_x_error", p.velocity_x_error, "m/s");
      write_column(profile, "volume_fraction", p.volume_fraction, "-");
      write_column(profile, "volume_fraction_error", p.volume_fraction_error, "-");
    }
    {
      H5::Group results = create_ordered_group(file, "results");
      for (const SteadyValue& v : r.results) {
        const std::vector<double> pair = {v.mean, v.error};
        H5::DataSet ds = write_column(results, v.name, pair, v.unit.c_str());
        h5::write_number(ds, "mean", v.mean);
        h5::write_number(ds, "error", v.error);
      }
    }
    {
      H5::Group snapshots = create_ordered_group(file, "snapshots");
      for (std::size_t k = 0; k < r.snapshots.size(); ++k)
        write_snapshot(snapshots, snapshot_name(k), r.snapshots[k]);
    }
    if (r.has_final_state) {
      write_snapshot(file, "final_state", r.final_state);
      h5::write_number(file.openGroup("final_state"), "top_plane", r.final_top_plane);
    }
  }
  file.close();
}

// ---- XDMF ---------------------------------------------------------------------------------

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string exact(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

void write_xdmf(std::ostream& out, const std::string& h5_basename, const RunRecord& r) {
  const std::string h5 = xml_escape(h5_basename);
  out << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& s = r.snapshots[k];
    const std::string n = std::to_string(s.position.size());
    const std::string where = h5 + ":/snapshots/" + snapshot_name(k) + "/";
    const auto item = [&](const std::string& dims, const char* type, int precision,
                          const char* dataset) {
      out << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type
          << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << where << dataset
          << "</DataItem>\n";
    };
    out << "      <Grid Name=\"snapshot_" << snapshot_name(k) << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << exact(s.time) << "\"/>\n"
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\"/>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
    item(n + " 3", "Float", 8, "position");
    out << "        </Geometry>\n"
        << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    item(n, "Float", 8, "radius");
    out << "        </Attribute>\n"
        << "        <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    item(n, "UInt", 4, "id");
    out << "        </Attribute>\n"
        << "        <Attribute Name=\"body\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    item(n, "UChar", 1, "body");
    out << "        </Attribute>\n"
        << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
    item(n + " 3", "Float", 8, "velocity");
    out << "        </Attribute>\n"
        << "      </Grid>\n";
  }
  out << "    </Grid>\n";
  // The contact network: one line cell per contact, Fn and |Ft| as cell data (snapshots
  // without contacts give an empty grid, so that both collections have the same times).
  bool any_contacts = false;
  for (const auto& s : r.snapshots) any_contacts = any_contacts || s.has_contacts;
  if (any_contacts) {
    out << "    <Grid Name=\"contacts\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
      const Snapshot& s = r.snapshots[k];
      const std::size_t m = s.has_contacts ? s.contacts.size() : 0;
      const std::string where = h5 + ":/snapshots/" + snapshot_name(k) + "/contacts/";
      const auto item = [&](const std::string& dims, const char* type, int precision, const char* dataset) {
        out << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"" << precision
            << "\" Format=\"HDF\">" << where << dataset << "</DataItem>\n";
      };
      out << "      <Grid Name=\"contacts_" << snapshot_name(k) << "\" GridType=\"Uniform\">\n"
          << "        <Time Value=\"" << exact(s.time) << "\"/>\n";
      if (m == 0) {
        out << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"0\" NodesPerElement=\"1\"/>\n"
            << "        <Geometry GeometryType=\"XYZ\">\n"
            << "          <DataItem Dimensions=\"0 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\"></DataItem>\n"
            << "        </Geometry>\n      </Grid>\n";
        continue;
      }
      const std::string ms = std::to_string(m), ends = std::to_string(2 * m);
      out << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << ms << "\" NodesPerElement=\"2\">\n";
      item(ms + " 2", "UInt", 4, "segment_nodes");
      out << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
      item(ends + " 3", "Float", 8, "segment_ends");
      out << "        </Geometry>\n";
      for (const char* name : {"normal_force", "tangential_force", "friction_coefficient"}) {
        out << "        <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
        item(ms, "Float", 8, name);
        out << "        </Attribute>\n";
      }
      out << "        <Attribute Name=\"sliding\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
      item(ms, "UChar", 1, "sliding");
      out << "        </Attribute>\n      </Grid>\n";
    }
    out << "    </Grid>\n";
  }
  out << "  </Domain>\n"
      << "</Xdmf>\n";
}

fs::path xdmf_path_for(const fs::path& h5_path) {
  fs::path x = h5_path;
  x.replace_extension(".xdmf");
  return x;
}

// ---- reading ------------------------------------------------------------------------------

Snapshot read_snapshot(const H5::Group& snapshots, const std::string& name,
                       const std::string& parent = "/snapshots/") {
  const std::string where = parent + name;
  const H5::Group g = open_group(snapshots, name, parent);
  Snapshot s;
  s.time = read_number_attribute<double>(g, "time", where, H5::PredType::NATIVE_DOUBLE);
  s.strain = read_number_attribute<double>(g, "strain", where, H5::PredType::NATIVE_DOUBLE);
  s.position = read_rows3(g, "position", where);
  s.velocity = read_rows3(g, "velocity", where);
  s.radius = read_dataset<double>(g, "radius", where);
  s.id = read_dataset<std::uint32_t>(g, "id", where);
  s.body = read_dataset<std::uint8_t>(g, "body", where);
  if (g.nameExists("angular_velocity")) s.angular_velocity = read_rows3(g, "angular_velocity", where);
  const std::size_t n = s.position.size();
  if (s.velocity.size() != n || s.radius.size() != n || s.id.size() != n || s.body.size() != n ||
      (!s.angular_velocity.empty() && s.angular_velocity.size() != n))
    throw Malformed(where + " has datasets of different lengths");
  s.has_contacts = g.nameExists("contacts");
  if (!s.has_contacts) return s;
  const std::string cw = where + "/contacts";
  const H5::Group c = open_group(g, "contacts", where + "/");
  const auto i = read_dataset<std::uint32_t>(c, "i", cw);
  const auto j = read_dataset<std::uint32_t>(c, "j", cw);
  const auto fn = read_dataset<double>(c, "normal_force", cw);
  const auto ft = read_dataset<double>(c, "tangential_force", cw);
  const auto sliding = read_dataset<std::uint8_t>(c, "sliding", cw);
  const auto mu = read_dataset<double>(c, "friction_coefficient", cw);
  const auto branch = read_rows3(c, "branch", cw);
  const auto force = read_rows3(c, "force", cw);
  const std::size_t m = i.size();
  if (j.size() != m || fn.size() != m || ft.size() != m || sliding.size() != m ||
      mu.size() != m || branch.size() != m || force.size() != m)
    throw Malformed(cw + " has datasets of different lengths");
  s.contacts.resize(m);
  for (std::size_t k = 0; k < m; ++k)
    s.contacts[k] = ContactRow{.i = i[k],
                               .j = j[k],
                               .normal_force = fn[k],
                               .tangential_force = ft[k],
                               .sliding = sliding[k],
                               .friction_coefficient = mu[k],
                               .branch = branch[k],
                               .force = force[k]};
  return s;
}

/// The snapshot groups' names in the order of their numbers.
std::vector<std::string> snapshot_order(const H5::Group& snapshots) {
  std::vector<std::pair<unsigned long long, std::string>> order;
  for (const std::string& name : member_names(snapshots)) {
    if (name.empty() || name.size() > 18 ||
        !std::all_of(name.begin(), name.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      throw Malformed("/snapshots/" + name + " is not a snapshot number");
    order.emplace_back(std::stoull(name), name);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::string> names;
  for (auto& [k, name] : order) names.push_back(std::move(name));
  return names;
}

RunRecord read_layout(const H5::H5File& file, bool with_snapshots) {
  RunRecord r;
  r.code_version = read_string_attribute(file, "code_version", "/");
  r.seed = read_number_attribute<std::uint64_t>(file, "seed", "/", H5::PredType::NATIVE_UINT64);
  r.box_lo = read_vector3_attribute(file, "box_lo", "/");
  r.box_hi = read_vector3_attribute(file, "box_hi", "/");
  for (const std::string& name : attribute_names(file)) {
    if (kReservedRootAttributes.count(name) != 0) continue;
    H5::Attribute a = file.openAttribute(name);
    const H5T_class_t c = a.getTypeClass();
    if (c == H5T_STRING) {
      r.text_attributes[name] = read_string(a, "/@" + name);
    } else if ((c == H5T_FLOAT || c == H5T_INTEGER) && a.getSpace().getSimpleExtentNpoints() == 1) {
      double v = 0.0;
      a.read(H5::PredType::NATIVE_DOUBLE, &v);
      r.numeric_attributes[name] = v;
    }
  }

  if (!file.nameExists("scene") || file.childObjType("scene") != H5O_TYPE_DATASET)
    throw Malformed("missing dataset /scene");
  {
    const H5::DataSet scene = file.openDataSet("scene");
    if (scene.getTypeClass() != H5T_STRING) throw Malformed("/scene is not a string");
    if (scene.getSpace().getSimpleExtentNpoints() != 1) throw Malformed("/scene is not scalar");
    scene.read(r.scene_toml, scene.getStrType());
    if (scene.attrExists("digest") &&
        read_string_attribute(scene, "digest", "/scene") != text_digest(r.scene_toml))
      throw Malformed("/scene does not match its digest (the file is damaged)");
  }

  {
    const H5::Group series = open_group(file, "series", "/");
    for (const std::string& name : member_names(series)) {
      r.series.columns.push_back(read_dataset<double>(series, name, "/series"));
      r.series.names.push_back(name);
      r.series.units.push_back(
          read_optional_string_attribute(series.openDataSet(name), "unit", "/series/" + name));
    }
  }
  {
    const H5::Group profile = open_group(file, "profile", "/");
    Profile& p = r.profile;
    p.z = read_dataset<double>(profile, "z", "/profile");
    p.velocity_x = read_dataset<double>(profile, "velocity_x", "/profile");
    p.velocity_x_error = read_dataset<double>(profile, "velocity_x_error", "/profile");
    p.volume_fraction = read_dataset<double>(profile, "volume_fraction", "/profile");
    p.volume_fraction_error = read_dataset<double>(profile, "volume_fraction_error", "/profile");
  }
  {
    const H5::Group results = open_group(file, "results", "/");
    for (const std::string& name : member_names(results)) {
      const std::string where = "/results/" + name;
      if (results.childObjType(name) != H5O_TYPE_DATASET) throw Malformed(where + " is not a dataset");
      const H5::DataSet ds = results.openDataSet(name);
      SteadyValue v;
      v.name = name;
      v.mean = read_number_attribute<double>(ds, "mean", where, H5::PredType::NATIVE_DOUBLE);
      v.error = read_number_attribute<double>(ds, "error", where, H5::PredType::NATIVE_DOUBLE);
      v.unit = read_optional_string_attribute(ds, "unit", where);
      r.results.push_back(std::move(v));
    }
  }
  {
    const H5::Group snapshots = open_group(file, "snapshots", "/");
    const std::vector<std::string> names = snapshot_order(snapshots);
    if (with_snapshots)
      for (const std::string& name : names) r.snapshots.push_back(read_snapshot(snapshots, name));
  }
  if (file.nameExists("final_state")) {
    r.final_state = read_snapshot(file, "final_state", "/");
    r.final_top_plane = read_number_attribute<double>(file.openGroup("final_state"), "top_plane",
                                                      "/final_state", H5::PredType::NATIVE_DOUBLE);
    r.has_final_state = true;
  }
  return r;
}

}  // namespace

void write_run_file(const std::string& path, const RunRecord& record) {
  H5::Exception::dontPrint();
  if (path.empty()) throw InputError("cannot write run file: the path is empty");
  validate(path, record);
  const fs::path h5_path(path);
  const fs::path xdmf_path = xdmf_path_for(h5_path);
  if (xdmf_path == h5_path)
    throw InputError("cannot write run file '" + path + "': the name must not end in .xdmf");
  const fs::path parent = h5_path.parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError("cannot write run file '" + path + "': directory '" + parent.string() +
                     "' does not exist");

  const bool with_xdmf = !record.snapshots.empty();
  const auto write_h5 = [&] { h5::write_file_atomically(path, [&](H5::H5File& file) { write_hdf5(file, record); }, "run file"); };
  if (with_xdmf) {
    // The XDMF temporary first, then the HDF5 file replaced, then the XDMF renamed: a failure
    // before the last step leaves the earlier pair as it was.
    core::replace_atomically(
        xdmf_path.string(),
        [&](const std::string& tmp) {
          std::ofstream out(tmp, std::ios::trunc);
          if (!out) throw InputError("run file " + xdmf_path.string() + " cannot be written: check the directory is writable");
          write_xdmf(out, h5_path.filename().string(), record);
          out.close();
          if (!out) throw InputError("run file " + xdmf_path.string() + ": write failed (disk full?)");
          write_h5();
        },
        "run file");
  } else {
    write_h5();
    // An XDMF file left by an earlier run would point at snapshots this file lacks.
    std::error_code ignored;
    fs::remove(xdmf_path, ignored);
  }
}

namespace {

/// Opens `path` as a run file and hands it to `read`, turning every failure into an
/// InputError naming the path.
template <class Read>
auto read_checked(const std::string& path, const Read& read) {
  H5::Exception::dontPrint();
  const std::string prefix = "cannot read run file '" + path + "': ";
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(prefix + "no such file");
  if (fs::is_directory(path, ec)) throw InputError(prefix + "it is a directory");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) throw InputError(prefix + "it cannot be opened (check its permissions)");
  if (is_hdf5 == 0) throw InputError(prefix + "not an HDF5 file, so not a granrheo run file");
  try {
    const H5::H5File file(path, H5F_ACC_RDONLY);
    std::string format;
    if (file.attrExists("format")) {
      const H5::Attribute a = file.openAttribute("format");
      if (a.getTypeClass() == H5T_STRING) a.read(a.getStrType(), format);
    }
    if (format != kFormat)
      throw InputError(prefix + "not a granrheo run file (root attribute format is " +
                       (file.attrExists("format") ? "'" + format + "'" : "missing") +
                       ", expected '" + kFormat + "')");
    const int version =
        read_number_attribute<int>(file, "format_version", "/", H5::PredType::NATIVE_INT);
    if (version < kOldestFormatVersion || version > kFormatVersion)
      throw InputError(prefix + "format_version " + std::to_string(version) +
                       " is not supported (this build reads versions " +
                       std::to_string(kOldestFormatVersion) + " to " + std::to_string(kFormatVersion) + ")");
    return read(file);
  } catch (const H5::Exception& e) {
    throw InputError(prefix + "the file is damaged or unreadable (HDF5: " + h5::message(e) + ")");
  } catch (const Malformed& e) {
    throw InputError(prefix + "malformed granrheo run file: " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(prefix + "malformed granrheo run file: it claims more data than memory holds (damaged)");
  } catch (const std::length_error&) {
    throw InputError(prefix + "malformed granrheo run file: it claims more data than memory holds (damaged)");
  }
}

}  // namespace

RunRecord read_run_file(const std::string& path, bool with_snapshots) {
  return read_checked(path, [&](const H5::H5File& file) { return read_layout(file, with_snapshots); });
}

std::size_t run_file_snapshot_count(const std::string& path) {
  return read_checked(path, [](const H5::H5File& file) {
    return file.nameExists("snapshots") ? snapshot_order(open_group(file, "snapshots", "/")).size() : std::size_t{0};
  });
}

Snapshot read_run_file_snapshot(const std::string& path, std::size_t k) {
  return read_checked(path, [&](const H5::H5File& file) {
    const H5::Group snapshots = open_group(file, "snapshots", "/");
    const std::vector<std::string> names = snapshot_order(snapshots);
    if (k >= names.size())
      throw InputError("cannot read snapshot " + std::to_string(k) + " of run file '" + path + "': it has " +
                       std::to_string(names.size()) + " snapshots");
    return read_snapshot(snapshots, names[k]);
  });
}

}  // namespace granrheo::rheometer
