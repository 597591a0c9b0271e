// Copyright 2026 The spherecover Authors.
// Reading a data file whole (private), with a cap on its size, so that a
// wrong path (/dev/zero, a disk image, a directory) is refused at once with
// the file's name instead of filling memory for minutes.
#ifndef SPHERECOVER_CORE_DATA_FILE_INTERNAL_H_
#define SPHERECOVER_CORE_DATA_FILE_INTERNAL_H_

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "spherecover/core/error.h"

namespace spherecover::internal {

// The caps, each far above the largest file of its kind the project writes
// (data/: lattices up to 23 KB, the covering table 0.6 MB, the study store
// 2.3 MB; a cover of 5e6 centres in 8-D about 1.2 GB).
inline constexpr std::uintmax_t kMaxLatticeFileBytes = std::uintmax_t{16} << 20;
inline constexpr std::uintmax_t kMaxTableFileBytes = std::uintmax_t{256} << 20;
inline constexpr std::uintmax_t kMaxCoverFileBytes = std::uintmax_t{2} << 30;

inline std::string ByteSize(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 30) && bytes % (std::uintmax_t{1} << 30) == 0) {
    return std::to_string(bytes >> 30) + " GiB";
  }
  return std::to_string(bytes >> 20) + " MiB";
}

// The contents of path; DataFileError (naming path) when it cannot be opened,
// is a directory, or holds more than max_bytes. A regular file is refused
// from its size before it is read; anything else (a pipe, a device) is read
// until the cap is passed.
inline std::string ReadDataFile(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!ec && fs::is_directory(st)) throw DataFileError(path, "", "is a directory, not a file");
  const std::string too_large = "larger than the " + ByteSize(max_bytes) +
                                " a file of this kind may have; is it the right file?";
  if (!ec && fs::is_regular_file(st)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) {
      throw DataFileError(path, "", "has " + std::to_string(size) + " bytes, " + too_large);
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw DataFileError(
        path, "",
        std::string("cannot open file") + (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }
  std::string text;
  std::array<char, 1 << 16> block;
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    text.append(block.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) throw DataFileError(path, "", too_large);
  }
  if (in.bad()) throw DataFileError(path, "", "read failed");
  return text;
}

}  // namespace spherecover::internal

#endif  // SPHERECOVER_CORE_DATA_FILE_INTERNAL_H_
