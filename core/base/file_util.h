#pragma once
// Small file helpers with errors that name the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace s4d {

// Opens `path` for reading and refuses anything but a regular file, before any read and
// without blocking (opening a FIFO for reading would wait for a writer): FormatError(path,
// "is a FIFO, not a regular file") for a FIFO, a directory, a socket or a device, and
// FormatError(path, "cannot open: ...") when it is missing or unreadable. Returns the file
// descriptor (close-on-exec, blocking reads).
int openRegularFile(const std::filesystem::path& path);
// The same check for readers that open by name themselves (streams, FFmpeg): throws as
// openRegularFile, opens nothing.
void requireRegularFile(const std::filesystem::path& path);

// Whole file into memory; throws FormatError(path, "cannot open ...") when unreadable.
std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path);
std::string readFileText(const std::filesystem::path& path);

// Writes to "<path>.tmp-<pid>", flushes (fsync) and renames over path, then syncs the
// folder so the rename itself survives a power cut. A crash leaves either the old file or
// the new one, never half of one (plus, at worst, the temporary). Creates parent folders.
void writeFileAtomic(const std::filesystem::path& path, std::string_view data);

// Makes a rename or a new file in `dir` durable (fsync of the folder). Best effort: some
// file systems refuse to sync a folder, which is not an error for the caller.
void syncDirectory(const std::filesystem::path& dir);

// The temporaries that atomic writers leave when their process is killed are named
// "<file>.tmp-<pid>" (writeFileAtomic, AtomicFileWriter) or "<file>.part-<pid>" (video).
// True when `name` has that form and no process with that pid is alive any more.
bool isStaleTemporaryName(const std::string& name);

// Removes the stale temporaries directly inside `dir` (not recursive) and returns them.
// A live writer's temporary is left alone.
std::vector<std::filesystem::path> removeStaleTemporaries(const std::filesystem::path& dir);

}  // namespace s4d
