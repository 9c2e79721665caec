#pragma once
// Atomic replacement of an output file: written to a temporary beside it (PATH.tmpPID), then
// renamed onto PATH, so that a killed run never leaves a file that looks complete. The process
// id keeps the temporaries of processes writing the same file at once (MPI ranks) apart.
#include <functional>
#include <ostream>
#include <string>

namespace granrheo::core {

/// The temporary `replace_atomically` writes for `path` (`suffix` appended, e.g. ".png").
std::string temporary_path_for(const std::string& path, const std::string& suffix = "");

/// Calls `write(temporary)`, which must create and close the file at `temporary`, then
/// renames it onto `path`. When `write` (or the rename) throws, the temporary is removed and
/// the error rethrown; a std::system_error becomes an InputError naming `what` and `path`.
void replace_atomically(const std::string& path, const std::function<void(const std::string& temporary)>& write,
                        const std::string& what = "output file", const std::string& suffix = "");

/// A text file replaced atomically: `body` writes to the stream; a write that fails (disk
/// full) is an InputError naming the file.
void write_text_atomically(const std::string& path, const std::function<void(std::ostream&)>& body,
                           const std::string& what = "output file");

}  // namespace granrheo::core
