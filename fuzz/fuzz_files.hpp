// A private directory for the files a target hands to code that reads paths, made once per fuzzer process
// (so that parallel jobs never share one) and removed at exit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace dtrrt::fuzz {

inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    // tmpfs when there is one: a file rewritten for every input on ext4 made the file targets ten times
    // slower.
    std::error_code ec;
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::string templ = (base / "dtrrt-fuzz-XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) std::abort();
    std::atexit([] { std::filesystem::remove_all(scratchDir()); });
    return std::filesystem::path(templ);
  }();
  return dir;
}

inline std::string writeScratch(const std::string& name, std::string_view bytes) {
  const std::string path = (scratchDir() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string writeScratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  return writeScratch(name, std::string_view(reinterpret_cast<const char*>(data), size));
}

}  // namespace dtrrt::fuzz
