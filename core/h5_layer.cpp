#include "core/h5_layer.hpp"

#include <algorithm>

#include "core/atomic_file.hpp"
#include "core/errors.hpp"

namespace granrheo::core::h5 {

H5::StrType text_type(std::size_t length) {
  H5::StrType t(H5::PredType::C_S1, std::max<std::size_t>(length, 1));
  t.setCset(H5T_CSET_UTF8);
  t.setStrpad(H5T_STR_NULLPAD);
  return t;
}

void write_text(const H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::StrType type = text_type(value.size());
  H5::Attribute a = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value);
}

void write_number(const H5::H5Object& object, const std::string& name, double value) {
  H5::Attribute a = object.createAttribute(name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void write_numbers(const H5::H5Object& object, const std::string& name, const std::vector<double>& values) {
  const hsize_t dims[1] = {values.size()};
  H5::Attribute a = object.createAttribute(name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, dims));
  if (!values.empty()) a.write(H5::PredType::NATIVE_DOUBLE, values.data());
}

void write_vector3(const H5::H5Object& object, const std::string& name, const std::array<double, 3>& value) {
  write_numbers(object, name, {value.begin(), value.end()});
}

H5::Group create_ordered_group(const H5::H5Location& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  if (gcpl < 0) throw H5::GroupIException("create_ordered_group", "H5Pcreate failed");
  const herr_t set = H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  const hid_t id = set < 0 ? -1 : H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("create_ordered_group", "H5Gcreate2 failed for " + name);
  H5::Group group(id);  // takes its own reference
  H5Gclose(id);
  return group;
}

H5::DataSet write_texts(const H5::Group& group, const std::string& name, const std::vector<std::string>& texts) {
  std::size_t width = 1;
  for (const auto& t : texts) width = std::max(width, t.size());
  std::string packed(width * texts.size(), '\0');
  for (std::size_t k = 0; k < texts.size(); ++k) std::copy(texts[k].begin(), texts[k].end(), packed.begin() + k * width);
  const hsize_t n = texts.size();
  const H5::StrType type = text_type(width);
  H5::DataSet ds = group.createDataSet(name, type, H5::DataSpace(1, &n));
  if (n > 0) ds.write(packed.data(), type);
  return ds;
}

std::string message(const H5::Exception& e) {
  std::string m = e.getFuncName();
  const std::string detail = e.getDetailMsg();
  if (!detail.empty()) m += (m.empty() ? "" : ": ") + detail;
  return m.empty() ? "HDF5 error" : m;
}

void write_file_atomically(const std::string& path, const std::function<void(H5::H5File&)>& body,
                           const std::string& what) {
  H5::Exception::dontPrint();
  replace_atomically(
      path,
      [&](const std::string& tmp) {
        try {
          // The newest object formats: every metadata block (superblock, object headers,
          // B-trees, heaps) carries a checksum, so a damaged structure is refused by HDF5.
          H5::FileAccPropList access;
          access.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
          H5::H5File file(tmp, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
          body(file);
          file.close();
        } catch (const H5::Exception& e) {
          throw InputError(what + " " + path + " cannot be written: " + message(e));
        }
      },
      what);
}

}  // namespace granrheo::core::h5
