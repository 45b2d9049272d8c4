#pragma once
// Small file helpers with errors that name the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace s4d {

// Whole file into memory; throws FormatError(path, "cannot open ...") when unreadable.
std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path);
std::string readFileText(const std::filesystem::path& path);

// Writes to "<path>.tmp-<pid>", flushes (fsync) and renames over path, so a crash leaves
// either the old file or the new one, never half of one. Creates parent directories.
void writeFileAtomic(const std::filesystem::path& path, std::string_view data);

}  // namespace s4d
