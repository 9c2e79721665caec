#pragma once
// The one HDF5 layer of granrheo's files (run files, checkpoints, network files, the sweep
// index, figure data): typed writers and readers, fixed-length UTF-8 strings only (a damaged
// variable-length string, stored on the global heap, made HDF5 itself crash), chunked datasets
// with Fletcher-32 checksums, groups that keep their members' creation order, and the atomic
// replacement of a whole file.
#include <H5Cpp.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granrheo::core::h5 {

/// Fixed-length UTF-8 string type for a value of `length` bytes (padded, no terminator).
H5::StrType text_type(std::size_t length);

void write_text(const H5::H5Object& object, const std::string& name, const std::string& value);
void write_number(const H5::H5Object& object, const std::string& name, double value);
void write_numbers(const H5::H5Object& object, const std::string& name, const std::vector<double>& values);
void write_vector3(const H5::H5Object& object, const std::string& name, const std::array<double, 3>& value);

/// A group whose links remember their creation order (so columns come back in order).
H5::Group create_ordered_group(const H5::H5Location& parent, const std::string& name);

template <class T>
struct Types;
template <>
struct Types<double> {
  static const H5::PredType& file() { return H5::PredType::IEEE_F64LE; }
  static const H5::PredType& memory() { return H5::PredType::NATIVE_DOUBLE; }
};
template <>
struct Types<std::uint32_t> {
  static const H5::PredType& file() { return H5::PredType::STD_U32LE; }
  static const H5::PredType& memory() { return H5::PredType::NATIVE_UINT32; }
};
template <>
struct Types<std::uint8_t> {
  static const H5::PredType& file() { return H5::PredType::STD_U8LE; }
  static const H5::PredType& memory() { return H5::PredType::NATIVE_UINT8; }
};

/// rows x cols dataset (cols == 0: 1-d of length rows) from contiguous data, in chunks of at
/// most ~1 MiB, each with a Fletcher-32 checksum that a damaged file fails.
template <class T>
H5::DataSet write_dataset(const H5::Group& group, const std::string& name, const T* data, std::size_t rows,
                          std::size_t cols = 0) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  const H5::DataSpace space(cols == 0 ? 1 : 2, dims);
  H5::DSetCreatPropList plist;
  if (rows > 0) {
    const hsize_t row_bytes = sizeof(T) * std::max<hsize_t>(dims[1], 1);
    const hsize_t chunk[2] = {std::min<hsize_t>(dims[0], std::max<hsize_t>(1, (hsize_t{1} << 20) / row_bytes)), dims[1]};
    plist.setChunk(cols == 0 ? 1 : 2, chunk);
    plist.setFletcher32();
  }
  H5::DataSet ds = group.createDataSet(name, Types<T>::file(), space, plist);
  if (rows > 0) ds.write(data, Types<T>::memory());
  return ds;
}

/// A 1-d dataset, with an optional unit attribute.
template <class T>
H5::DataSet write_column(const H5::Group& group, const std::string& name, const std::vector<T>& v,
                         const char* unit = nullptr) {
  H5::DataSet ds = write_dataset(group, name, v.data(), v.size());
  if (unit != nullptr) write_text(ds, "unit", unit);
  return ds;
}

/// A 1-d dataset of texts, each padded to the longest.
H5::DataSet write_texts(const H5::Group& group, const std::string& name, const std::vector<std::string>& texts);

/// The HDF5 file at `path`, written by `body` on a temporary and renamed onto it when whole;
/// an HDF5 failure is an InputError naming `what` and the path, and leaves nothing behind.
void write_file_atomically(const std::string& path, const std::function<void(H5::H5File&)>& body,
                           const std::string& what);

/// HDF5's own words for a failure (its detail message, else the function that failed).
std::string message(const H5::Exception& e);

}  // namespace granrheo::core::h5
