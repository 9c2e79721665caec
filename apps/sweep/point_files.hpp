#pragma once
// Where a sweep keeps each point: DIR/points/NAME.h5 (the result, written atomically by the
// run), NAME.log (its output), NAME.failed (why it failed, when it did). A point with a result
// is finished and never rerun; a failed one is rerun only on request.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/common/output_file.hpp"

namespace granrheo::apps {

enum class PointStatus { pending, done, failed };

class PointFiles {
 public:
  explicit PointFiles(std::string dir) : dir_(std::move(dir)) {}
  std::string folder() const { return (std::filesystem::path(dir_) / "points").string(); }
  std::string result(const std::string& name) const { return folder() + "/" + name + ".h5"; }
  std::string log(const std::string& name) const { return folder() + "/" + name + ".log"; }
  std::string failure(const std::string& name) const { return folder() + "/" + name + ".failed"; }

  PointStatus status(const std::string& name) const {
    std::error_code ec;
    if (std::filesystem::exists(result(name), ec)) return PointStatus::done;
    if (std::filesystem::exists(failure(name), ec)) return PointStatus::failed;
    return PointStatus::pending;
  }
  std::string failure_message(const std::string& name) const {
    std::ifstream in(failure(name));
    std::stringstream s;
    s << in.rdbuf();
    std::string m = s.str();
    while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
    return m;
  }
  void record_failure(const std::string& name, const std::string& message) const {
    write_atomically(failure(name), [&](std::ostream& o) { o << message << "\n"; });
  }
  void clear_failure(const std::string& name) const {
    std::error_code ec;
    std::filesystem::remove(failure(name), ec);
  }

 private:
  std::string dir_;
};

}  // namespace granrheo::apps
