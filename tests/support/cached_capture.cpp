#include "cached_capture.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/base/job.h"

namespace s4d::test {
namespace fs = std::filesystem;
namespace {

// A new SynthOptions field must join the key below, or two option sets that differ only in it
// would share a capture. This size check fails to compile when the struct changes: add the
// field to optionsText, then update the size.
static_assert(sizeof(synth::SynthOptions) == 272,
              "SynthOptions changed: add the new field to optionsText() in cached_capture.cpp");

std::string optionsText(const synth::SynthOptions& o) {
  std::ostringstream s;
  s.precision(17);
  s << o.seconds << ' ' << o.seed << ' ' << o.sequenceName << ' ' << o.modelNpz << ' '
    << o.lidarBeams << ' ' << o.lidarColumns << ' ' << o.lidarRate << ' ' << o.lidarVerticalFovDeg
    << ' ' << o.lidarTiltDeg << ' ' << o.lidarMaxRange << ' ' << o.rangeNoise << ' '
    << o.dropoutRate << ' ' << o.strayRate << ' ' << o.videoWidth << ' ' << o.videoHeight << ' '
    << o.fps << ' ' << o.videoOffset << ' ' << o.videoDrift << ' ' << o.imuRate << ' '
    << o.imuOffset << ' ' << o.imuDrift << ' ' << o.imuPoseNoise << ' '
    << o.imuHeadingDriftDegPerMin << ' ' << o.imuTranslationDriftPerSec << ' ' << o.boxNoise << ' '
    << o.keypointNoise << ' ' << o.missRate << ' ' << o.falsePositiveRate << ' ' << o.passersBy
    << ' ' << o.threads << ' ' << synth::kGeneratorRevision;
  return s.str();
}

std::string hex64(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The running executable: its name, and a tag that changes whenever it is relinked.
std::string executableName() {
  return fs::read_symlink("/proc/self/exe").filename().string();
}
std::string executableIdentity() {
  struct stat st {};
  if (::stat("/proc/self/exe", &st) != 0) throw std::runtime_error("cannot stat /proc/self/exe");
  return hex64(std::to_string(st.st_ino) + ' ' + std::to_string(st.st_size) + ' ' +
               std::to_string(st.st_mtim.tv_sec) + '.' + std::to_string(st.st_mtim.tv_nsec));
}

void writeSummary(const fs::path& file, const synth::SynthSummary& s) {
  std::ofstream out(file);
  out << s.lidarFrames << ' ' << s.videoFrames << ' ' << s.imuFrames << ' ' << s.lidarPoints << ' '
      << s.humanPoints << ' ' << s.detections << ' ' << s.bytesOnDisk << ' ';
  out.precision(17);
  out << s.lidarStartTime << ' ' << s.videoEncoder << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

synth::SynthSummary readSummary(const fs::path& file) {
  std::ifstream in(file);
  synth::SynthSummary s;
  in >> s.lidarFrames >> s.videoFrames >> s.imuFrames >> s.lidarPoints >> s.humanPoints >>
      s.detections >> s.bytesOnDisk >> s.lidarStartTime >> s.videoEncoder;
  if (!in) throw std::runtime_error("cannot read the cached capture's summary " + file.string());
  return s;
}

// Holds an exclusive flock on a file for its lifetime (released by the kernel if we die).
class FileLock {
 public:
  explicit FileLock(const fs::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error("cannot lock " + file.string());
  }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

// Entries of an older build of this executable are never read again: remove them.
void removeStaleEntries(const fs::path& root, const std::string& prefix,
                        const std::string& current) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.rfind(current, 0) != 0) fs::remove_all(e.path(), ec);
  }
}

}  // namespace

synth::SynthSummary generateCaptureCached(const synth::SynthOptions& options,
                                          const fs::path& outDir) {
  const fs::path root = fs::path(S4D_BINARY_DIR) / "test-cache";
  fs::create_directories(root);
  const std::string exePrefix = executableName() + "-";
  const std::string identity = exePrefix + executableIdentity() + "-";
  const fs::path entry = root / (identity + hex64(optionsText(options)));
  const fs::path summaryFile = entry / "summary.txt";
  {
    FileLock lock(entry.string() + ".lock");
    if (!fs::exists(summaryFile)) {
      removeStaleEntries(root, exePrefix, identity);
      const fs::path staging = root / ("staging-" + std::to_string(::getpid()));
      fs::remove_all(staging);
      NullJobContext job;
      const synth::SynthSummary made = synth::generateCapture(options, staging / "seq", job);
      writeSummary(staging / "summary.txt", made);
      fs::remove_all(entry);
      fs::rename(staging, entry);
    }
  }
  fs::create_directories(outDir);
  fs::copy(entry / "seq", outDir,
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  synth::SynthSummary summary = readSummary(summaryFile);
  summary.sequenceDir = outDir;
  return summary;
}

}  // namespace s4d::test
