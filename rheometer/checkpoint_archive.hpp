#pragma once
// Checkpoint archives: named values of a run's complete state in an HDF5 file, written and read
// by the same `serialize(Archive&)` function of each class (the archive says which way), so
// that saving and loading cannot drift apart. Every value is stored bit for bit as a byte
// dataset with its element size, chunked with a Fletcher-32 checksum: a corrupted file is
// refused with the name of the damaged value instead of being read.
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace granrheo::rheometer {

/// Names are "scope.name" with the scopes of the open Scope objects.
class ArchiveScopes {
 public:
  void push(const std::string& scope) { prefix_.push_back(scope); }
  void pop() { prefix_.pop_back(); }
  std::string full_name(const std::string& name) const;

 private:
  std::vector<std::string> prefix_;
};

class CheckpointWriter {
 public:
  static constexpr bool loading = false;
  /// Creates (truncates) the HDF5 file at path; throws InputError naming it on failure.
  explicit CheckpointWriter(const std::string& path);
  ~CheckpointWriter();
  /// Closes the file; throws InputError (e.g. disk full) if it could not be completed.
  void close();

  void bytes(const std::string& name, const void* data, std::size_t count, std::size_t element_size);

  template <class T>
    requires std::is_trivially_copyable_v<T>
  void operator()(const std::string& name, const T& v) {
    bytes(name, &v, 1, sizeof(T));
  }
  template <class T, class A>
    requires std::is_trivially_copyable_v<T>
  void operator()(const std::string& name, const std::vector<T, A>& v) {
    bytes(name, v.data(), v.size(), sizeof(T));
  }
  void operator()(const std::string& name, const std::string& s) { bytes(name, s.data(), s.size(), 1); }
  void operator()(const std::string& name, const std::vector<std::string>& v);
  void operator()(const std::string& name, const std::vector<std::vector<double>>& v);

  ArchiveScopes scopes;

 private:
  struct File;
  std::unique_ptr<File> file_;
  std::string path_;
};

class CheckpointReader {
 public:
  static constexpr bool loading = true;
  /// Opens path; throws InputError naming it when it is missing or not an HDF5 file.
  explicit CheckpointReader(const std::string& path);
  ~CheckpointReader();

  /// The bytes of `name`; checks that they hold whole elements of element_size (and exactly
  /// `expected` of them when expected >= 0). Throws InputError naming the file and value.
  std::vector<unsigned char> bytes(const std::string& name, std::size_t element_size,
                                   long long expected = -1);
  bool contains(const std::string& name) const;

  template <class T>
    requires std::is_trivially_copyable_v<T>
  void operator()(const std::string& name, T& v) {
    const std::vector<unsigned char> b = bytes(name, sizeof(T), 1);
    std::memcpy(&v, b.data(), sizeof(T));
  }
  template <class T, class A>
    requires std::is_trivially_copyable_v<T>
  void operator()(const std::string& name, std::vector<T, A>& v) {
    const std::vector<unsigned char> b = bytes(name, sizeof(T));
    v.resize(b.size() / sizeof(T));
    if (!b.empty()) std::memcpy(static_cast<void*>(v.data()), b.data(), b.size());
  }
  void operator()(const std::string& name, std::string& s);
  void operator()(const std::string& name, std::vector<std::string>& v);
  void operator()(const std::string& name, std::vector<std::vector<double>>& v);

  ArchiveScopes scopes;

 private:
  struct File;
  std::unique_ptr<File> file_;
  std::string path_;
};

/// Opens a scope for the lifetime of the object: names inside become "scope.name".
template <class Archive>
class Scope {
 public:
  Scope(Archive& ar, const std::string& scope) : ar_(ar) { ar_.scopes.push(scope); }
  ~Scope() { ar_.scopes.pop(); }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  Archive& ar_;
};

}  // namespace granrheo::rheometer
