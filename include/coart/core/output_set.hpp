#pragma once
/// \file output_set.hpp
/// OutputSet and write_file_atomically(), which every coart output goes through: the bytes go to
/// a temporary file beside the target, renamed over the target only when complete (and, for
/// several outputs, only when all are), so a failure never leaves a partial file;
/// check_outputs_distinct() refuses an output that is an input or another output.

#include <coart/core/error.hpp>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace coart {

namespace detail {
/// The temporaries being written, for remove_output_temporaries() (a signal handler may call it:
/// it only reads these fixed buffers and unlinks).
struct TemporarySlot {
  volatile std::sig_atomic_t used = 0;
  char path[4096] = {};
};
inline std::array<TemporarySlot, 64>& temporary_slots() {
  static std::array<TemporarySlot, 64> slots;
  return slots;
}
}  // namespace detail

/// Register `path` (a file or a folder a command is about to create) so that
/// remove_output_temporaries() removes it, as it does OutputSet's temporaries: for a scratch
/// folder a signal must not leave behind. Register a folder before the files in it (it is removed
/// after them). Returns the slot to release_output_temporary() once the path is gone or kept, or
/// -1 when the path is too long (4095 bytes) or 64 are registered (it is then not removed).
inline int register_output_temporary(const std::string& path) {
  if (path.size() >= sizeof(detail::TemporarySlot::path)) return -1;
  for (std::size_t i = 0; i < detail::temporary_slots().size(); ++i) {
    auto& slot = detail::temporary_slots()[i];
    if (slot.used) continue;
    std::memcpy(slot.path, path.c_str(), path.size() + 1);
    slot.used = 1;
    return static_cast<int>(i);
  }
  return -1;
}
/// Forget a registered path (`slot` from register_output_temporary(); -1 is ignored).
inline void release_output_temporary(int slot) {
  if (slot >= 0) detail::temporary_slots()[static_cast<std::size_t>(slot)].used = 0;
}

/// Remove every temporary an OutputSet is writing or holds, and every registered path; for a
/// signal handler (SIGINT, SIGTERM, SIGXFSZ) before the process dies, so no `.coart-*` file is
/// left behind.
/// A folder registered before the files in it (a lower slot) is removed after them.
inline void remove_output_temporaries() noexcept {
  auto& slots = detail::temporary_slots();
  for (auto i = slots.size(); i-- > 0;)  // last slot first: a folder after its files
    if (slots[i].used) {
      std::remove(slots[i].path);
      slots[i].used = 0;
    }
}

namespace detail {  // the former private names
inline int register_temporary(const std::string& path) { return register_output_temporary(path); }
inline void release_temporary(int slot) { release_output_temporary(slot); }
}  // namespace detail

/// Outputs written together: each goes to a short temporary beside its target
/// (`.coart-XXXXXX.tmp` in the same directory, so any legal target name works and the rename does
/// not cross file systems); commit() renames them all only when every one was written, so a
/// command that fails leaves no output. Uncommitted temporaries are removed by the destructor.
class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet() {
    for (auto& p : pending_) {
      std::remove(p.tmp.c_str());
      release_output_temporary(p.slot);
    }
  }

  /// Write `bytes` to a temporary for `path` now; IoError naming `path` when that fails.
  void add(const std::string& path, std::string_view bytes) {
    add_written(path, [&](std::FILE* f) {
      return std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    });
  }

  /// Let `write(std::FILE*) -> bool` (false: a write failed) fill the temporary for `path` now,
  /// so a long output goes to disk as it is made instead of being held whole in memory.
  template <class Writer>
  void add_written(const std::string& path, Writer&& write) {
    for (const auto& p : pending_)
      if (p.path == path) throw IoError(Location{path}, "is given as two outputs");
    const std::filesystem::path target = output_target(path);
    static const char alphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    std::random_device rd;
    std::FILE* f = nullptr;
    std::string tmp;
    for (int attempt = 0; attempt < 100 && !f; ++attempt) {
      std::string name = ".coart-";
      for (int i = 0; i < 6; ++i) name += alphabet[rd() % (sizeof alphabet - 1)];
      tmp = (target.parent_path() / (name + ".tmp")).string();
      f = std::fopen(tmp.c_str(), "wbx");  // exclusive: never an existing file
      if (!f && errno != EEXIST) break;
    }
    if (!f) throw IoError(Location{path}, "cannot open for writing");
    pending_.push_back({path, target.string(), tmp, register_output_temporary(tmp)});
    bool ok = false;
    try {
      ok = write(f);
    } catch (...) {
      std::fclose(f);
      throw;
    }
    if (std::fclose(f) != 0 || !ok) throw IoError(Location{path}, "write failed (disk full?)");
  }

  /// Rename every temporary onto its target.
  void commit() {
    for (auto& p : pending_) {
      if (std::rename(p.tmp.c_str(), p.target.c_str()) != 0)
        throw IoError(Location{p.path}, "cannot rename the finished temporary file onto it");
      release_output_temporary(p.slot);
      p.slot = -1;
      p.tmp.clear();
    }
    pending_.clear();
  }

 private:
  struct Pending {
    std::string path, target, tmp;  ///< as given, the file replaced (a link's target), temporary
    int slot = -1;
  };
  std::vector<Pending> pending_;

  /// The file an output replaces: `path`, or the file a symbolic link at `path` points to. A
  /// directory, a device, a FIFO, a socket or a read-only file is refused (IoError), never
  /// replaced.
  static std::filesystem::path output_target(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path target(path);
    if (fs::is_symlink(fs::symlink_status(target, ec))) {
      target = fs::canonical(target, ec);
      if (ec) throw IoError(Location{path}, "is a symbolic link to a missing file");
    }
    const fs::file_status st = fs::status(target, ec);
    if (!fs::exists(st)) return target;
    if (fs::is_directory(st)) throw IoError(Location{path}, "is a directory");
    if (!fs::is_regular_file(st))
      throw IoError(Location{path},
                    "is not a regular file (a device, FIFO or socket): refusing "
                    "to replace it");
    constexpr auto writable =
        fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
    if ((st.permissions() & writable) == fs::perms::none)
      throw IoError(Location{path}, "is read-only: refusing to replace it");
    return target;
  }
};

/// Write `bytes` to `path` through a temporary file and a rename (a one-file OutputSet). Throws
/// IoError naming the file.
inline void write_file_atomically(const std::string& path, std::string_view bytes) {
  OutputSet out;
  out.add(path, bytes);
  out.commit();
}

/// Refuse outputs that would overwrite an input or each other: an existing file is compared by
/// identity (device and inode, so another name or a link to the same file is caught), a new one
/// by its canonical path. Empty names are skipped. IoError names the output.
inline void check_outputs_distinct(const std::vector<std::string>& inputs,
                                   const std::vector<std::string>& outputs) {
  namespace fs = std::filesystem;
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code ea, eb, ec;
    const bool xa = fs::exists(a, ea), xb = fs::exists(b, eb);
    if (xa && xb) return fs::equivalent(a, b, ec);
    if (xa || xb) return false;
    return fs::weakly_canonical(a, ea) == fs::weakly_canonical(b, eb);
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].empty()) continue;
    for (const auto& in : inputs)
      if (!in.empty() && same(outputs[i], in))
        throw IoError(Location{outputs[i]},
                      "the output is the input " + in + ": refusing to overwrite it");
    for (std::size_t k = 0; k < i; ++k)
      if (!outputs[k].empty() && same(outputs[i], outputs[k]))
        throw IoError(Location{outputs[i]}, "is also the output " + outputs[k]);
  }
}

}  // namespace coart
