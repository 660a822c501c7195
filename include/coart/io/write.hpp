#pragma once
/// \file write.hpp
/// Writers: motion tracks and curves to CSV and JSON, and OutputSet / write_file_atomically(),
/// which every coart output goes through: the bytes go to a temporary file beside the target,
/// renamed over the target only when complete (and, for several outputs, only when all are), so
/// a failure never leaves a partial file; check_outputs_distinct() refuses an output that is an
/// input or another output.
///
/// CSV: a header `time,<channel>,...` then one row per frame (the same layout
/// read_blendshape_csv reads back). JSON: `{"rate": r, "channels": [...], "times": [...],
/// "frames": [[...], ...]}`. Missing values (NaN) are written as empty CSV cells and JSON null.

#include <coart/core/error.hpp>
#include <coart/prep/motion_track.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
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
inline int register_temporary(const std::string& path) {
  if (path.size() >= sizeof(TemporarySlot::path)) return -1;
  for (std::size_t i = 0; i < temporary_slots().size(); ++i) {
    auto& slot = temporary_slots()[i];
    if (slot.used) continue;
    std::memcpy(slot.path, path.c_str(), path.size() + 1);
    slot.used = 1;
    return static_cast<int>(i);
  }
  return -1;
}
inline void release_temporary(int slot) {
  if (slot >= 0) temporary_slots()[static_cast<std::size_t>(slot)].used = 0;
}
}  // namespace detail

/// Remove every temporary an OutputSet is writing or holds; for a signal handler
/// (SIGINT, SIGTERM, SIGXFSZ) before the process dies, so no `.coart-*` file is left behind.
/// A folder registered before the files in it (a lower slot) is removed after them.
inline void remove_output_temporaries() noexcept {
  auto& slots = detail::temporary_slots();
  for (auto i = slots.size(); i-- > 0;)  // last slot first: a folder after its files
    if (slots[i].used) {
      std::remove(slots[i].path);
      slots[i].used = 0;
    }
}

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
      detail::release_temporary(p.slot);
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
    const std::filesystem::path target(path);
    if (std::error_code ec; std::filesystem::is_directory(target, ec))
      throw IoError(Location{path}, "is a directory");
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
    pending_.push_back({path, tmp, detail::register_temporary(tmp)});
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
      if (std::rename(p.tmp.c_str(), p.path.c_str()) != 0)
        throw IoError(Location{p.path}, "cannot rename the finished temporary file onto it");
      detail::release_temporary(p.slot);
      p.slot = -1;
      p.tmp.clear();
    }
    pending_.clear();
  }

 private:
  struct Pending {
    std::string path, tmp;
    int slot = -1;
  };
  std::vector<Pending> pending_;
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

namespace detail {
inline void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) return;  // empty cell
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

/// CSV rows (time + channels) appended to a chunk that `flush(chunk)` takes whenever it holds
/// about 1 MB, and at the end; stops with false when flush does.
template <class Flush>
bool write_csv(const std::vector<std::string>& channels, const std::vector<double>& times,
               const Eigen::MatrixXd& values, Flush&& flush) {
  std::string s = "time";
  for (const auto& c : channels) s += "," + c;
  s += "\n";
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    append_number(s, times[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
      s += ',';
      append_number(s, values(i, j));
    }
    s += '\n';
    if (s.size() >= (1u << 20) && !flush(s)) return false;
  }
  return flush(s);
}
}  // namespace detail

/// A track as CSV text.
template <class = void>
std::string motion_to_csv(const MotionTrack& t) {
  std::string s;
  detail::write_csv(t.channels, t.times, t.values, [&](std::string& chunk) {
    s += chunk;
    chunk.clear();
    return true;
  });
  return s;
}

/// The CSV of motion_to_csv() written to `f` a piece at a time (what OutputSet::add_written
/// takes): memory stays small however long the track. False when a write failed.
inline bool write_motion_csv(std::FILE* f, const std::vector<std::string>& channels,
                             const std::vector<double>& times, const Eigen::MatrixXd& values) {
  return detail::write_csv(channels, times, values, [&](std::string& chunk) {
    const bool ok = std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
    chunk.clear();
    return ok;
  });
}

/// A track as JSON.
template <class = void>
nlohmann::json motion_to_json(const MotionTrack& t) {
  nlohmann::json frames = nlohmann::json::array();
  for (Eigen::Index i = 0; i < t.frames(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < t.channel_count(); ++j) {
      const double v = t.values(i, j);
      row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    frames.push_back(std::move(row));
  }
  return {{"rate", t.rate},
          {"channels", t.channels},
          {"times", t.times},
          {"frames", std::move(frames)}};
}

/// A track as CSV or JSON text, chosen by the extension of `path` (.csv, .json).
template <class = void>
std::string motion_text(const std::string& path, const MotionTrack& t) {
  std::string ext(path.size() >= 5 ? path.substr(path.size() - 5) : path);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".json")  // a channel name read from a file may not be UTF-8
    return motion_to_json(t).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (ext.size() >= 4 && ext.substr(ext.size() - 4) == ".csv") return motion_to_csv(t);
  throw IoError(Location{path}, "unknown output format: use .csv or .json");
}

/// Write a track as CSV or JSON, chosen by the extension (.csv, .json); atomically.
template <class = void>
void write_motion(const std::string& path, const MotionTrack& t) {
  write_file_atomically(path, motion_text(path, t));
}

}  // namespace coart
