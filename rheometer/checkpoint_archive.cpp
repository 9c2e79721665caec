// Checkpoint archives on HDF5: one checksummed byte dataset per value (checkpoint_archive.hpp).
#include "rheometer/checkpoint_archive.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <filesystem>

#include "core/errors.hpp"
#include "core/h5_layer.hpp"

namespace granrheo::rheometer {

namespace {

constexpr const char* kElementSize = "element_size";
std::string h5_text(const H5::Exception& e) { return core::h5::message(e); }

}  // namespace

std::string ArchiveScopes::full_name(const std::string& name) const {
  std::string full;
  for (const std::string& p : prefix_) full += p + ".";
  return full + name;
}

// ---- writer -------------------------------------------------------------------------------

struct CheckpointWriter::File {
  H5::H5File h5;
};

CheckpointWriter::CheckpointWriter(const std::string& path) : path_(path) {
  H5::Exception::dontPrint();
  try {
    // The newest object formats: all metadata checksummed too (as for result files).
    H5::FileAccPropList access;
    access.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    file_ = std::make_unique<File>(File{H5::H5File(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access)});
  } catch (const H5::Exception& e) {
    throw InputError("cannot write checkpoint '" + path + "': " + h5_text(e));
  }
}

CheckpointWriter::~CheckpointWriter() = default;

void CheckpointWriter::close() {
  try {
    file_->h5.flush(H5F_SCOPE_GLOBAL);
    file_->h5.close();
  } catch (const H5::Exception& e) {
    throw InputError("cannot write checkpoint '" + path_ + "': " + h5_text(e));
  }
}

void CheckpointWriter::bytes(const std::string& name, const void* data, std::size_t count,
                             std::size_t element_size) {
  const std::string full = scopes.full_name(name);
  try {
    H5::DataSet ds = core::h5::write_dataset(file_->h5, full, static_cast<const std::uint8_t*>(data), count * element_size);
    const std::uint64_t es = element_size;
    H5::Attribute a = ds.createAttribute(kElementSize, H5::PredType::STD_U64LE, H5::DataSpace(H5S_SCALAR));
    a.write(H5::PredType::NATIVE_UINT64, &es);
  } catch (const H5::Exception& e) {
    throw InputError("cannot write checkpoint '" + path_ + "' (value " + full + "): " + h5_text(e));
  }
}

void CheckpointWriter::operator()(const std::string& name, const std::vector<std::string>& v) {
  std::string joined;
  for (const std::string& s : v) joined += s + '\0';
  (*this)(name, joined);
}

void CheckpointWriter::operator()(const std::string& name, const std::vector<std::vector<double>>& v) {
  std::vector<std::uint64_t> lengths;
  std::vector<double> flat;
  for (const auto& row : v) {
    lengths.push_back(row.size());
    flat.insert(flat.end(), row.begin(), row.end());
  }
  (*this)(name + ".lengths", lengths);
  (*this)(name + ".values", flat);
}

// ---- reader -------------------------------------------------------------------------------

struct CheckpointReader::File {
  H5::H5File h5;
};

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  H5::Exception::dontPrint();
  const std::string prefix = "cannot read checkpoint '" + path + "': ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(prefix + "no such file");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) throw InputError(prefix + "not an HDF5 file (truncated or not a checkpoint)");
  try {
    file_ = std::make_unique<File>(File{H5::H5File(path, H5F_ACC_RDONLY)});
  } catch (const H5::Exception& e) {
    throw InputError(prefix + h5_text(e));
  }
}

CheckpointReader::~CheckpointReader() = default;

bool CheckpointReader::contains(const std::string& name) const {
  try {
    return file_->h5.nameExists(scopes.full_name(name));
  } catch (const H5::Exception&) {
    return false;
  }
}

std::vector<unsigned char> CheckpointReader::bytes(const std::string& name, std::size_t element_size,
                                                   long long expected) {
  const std::string full = scopes.full_name(name);
  const std::string prefix = "cannot read checkpoint '" + path_ + "': value " + full + " ";
  try {
    if (!file_->h5.nameExists(full)) throw InputError(prefix + "is missing (damaged file or another version)");
    if (file_->h5.childObjType(full) != H5O_TYPE_DATASET) throw InputError(prefix + "is not a dataset");
    const H5::DataSet ds = file_->h5.openDataSet(full);
    if (ds.getTypeClass() != H5T_INTEGER || ds.getDataType().getSize() != 1)
      throw InputError(prefix + "is not a byte array");
    const H5::DataSpace space = ds.getSpace();
    if (space.getSimpleExtentNdims() != 1) throw InputError(prefix + "is not 1-d");
    hsize_t size = 0;
    space.getSimpleExtentDims(&size);
    std::uint64_t stored_element = 0;
    if (!ds.attrExists(kElementSize)) throw InputError(prefix + "has no element size");
    {
      const H5::Attribute a = ds.openAttribute(kElementSize);
      if (a.getTypeClass() != H5T_INTEGER || a.getSpace().getSimpleExtentNpoints() != 1)
        throw InputError(prefix + "has a malformed element size");
      a.read(H5::PredType::NATIVE_UINT64, &stored_element);
    }
    if (stored_element != element_size || size % element_size != 0)
      throw InputError(prefix + "holds elements of " + std::to_string(stored_element) + " bytes, " +
                       "this build expects " + std::to_string(element_size));
    if (expected >= 0 && size / element_size != static_cast<hsize_t>(expected))
      throw InputError(prefix + "holds " + std::to_string(size / element_size) + " values, expected " +
                       std::to_string(expected));
    std::vector<unsigned char> out(static_cast<std::size_t>(size));
    if (size > 0) ds.read(out.data(), H5::PredType::NATIVE_UINT8);
    return out;
  } catch (const H5::Exception& e) {
    throw InputError(prefix + "cannot be read (checksum mismatch or damaged file): " + h5_text(e));
  }
}

void CheckpointReader::operator()(const std::string& name, std::string& s) {
  const std::vector<unsigned char> b = bytes(name, 1);
  s.assign(b.begin(), b.end());
}

void CheckpointReader::operator()(const std::string& name, std::vector<std::string>& v) {
  std::string joined;
  (*this)(name, joined);
  v.clear();
  std::size_t start = 0;
  for (std::size_t k = 0; k < joined.size(); ++k)
    if (joined[k] == '\0') v.push_back(joined.substr(start, k - start)), start = k + 1;
}

void CheckpointReader::operator()(const std::string& name, std::vector<std::vector<double>>& v) {
  std::vector<std::uint64_t> lengths;
  std::vector<double> flat;
  (*this)(name + ".lengths", lengths);
  (*this)(name + ".values", flat);
  std::uint64_t total = 0;
  for (std::uint64_t l : lengths) total += std::min<std::uint64_t>(l, flat.size() + 1);
  if (total != flat.size())
    throw InputError("cannot read checkpoint '" + path_ + "': value " + scopes.full_name(name) +
                     " has rows of " + std::to_string(total) + " values in all but holds " +
                     std::to_string(flat.size()));
  v.assign(lengths.size(), {});
  std::size_t at = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    v[r].assign(flat.begin() + static_cast<std::ptrdiff_t>(at), flat.begin() + static_cast<std::ptrdiff_t>(at + lengths[r]));
    at += lengths[r];
  }
}

}  // namespace granrheo::rheometer
