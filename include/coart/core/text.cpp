// The bodies of coart/core/text.hpp (core/precompiled.hpp).
#include <coart/core/text.hpp>

#include <filesystem>
#include <fstream>

namespace coart {

COART_FUNCTION_BODY
std::string read_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw IoError(Location{path}, "is a directory, not a file");
  const bool stream = path == "/dev/stdin" || path.rfind("/dev/fd/", 0) == 0 ||
                      path.rfind("/proc/self/fd/", 0) == 0;
  if (fs::exists(st) && !fs::is_regular_file(st) && !stream)
    throw IoError(Location{path}, "is not a regular file (a FIFO, a device or a socket)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(Location{path}, "cannot open for reading");
  std::string data;
  if (!fs::is_regular_file(st)) {  // a pipe: read to its end, bounded
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      data.append(buf, static_cast<std::size_t>(in.gcount()));
      if (data.size() > max_stream_bytes)
        throw IoError(Location{path}, "more than " + std::to_string(max_stream_bytes >> 20) +
                                          " MiB: read it from a file");
    }
    if (in.bad()) throw IoError(Location{path}, "read failed");
    return data;
  }
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw IoError(Location{path}, "cannot read");
  data.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!data.empty() && !in.read(data.data(), static_cast<std::streamsize>(data.size())))
    throw IoError(Location{path}, "read failed");
  return data;
}
}  // namespace coart
