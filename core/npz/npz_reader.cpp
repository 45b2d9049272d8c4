// NpzReader: zip central directory (with zip64), stored and deflated entries, CRC checks.
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"
#include "core/npz/npy_stream.h"
#include "core/npz/npz.h"
#include "core/npz/zip_bytes.h"

namespace s4d {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr openOrThrow(const std::filesystem::path& path) {
  requireRegularFile(path);
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw FormatError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  return f;
}

void readAt(std::FILE* f, std::uint64_t offset, std::uint8_t* dst, std::size_t n,
            const std::string& file, const char* what) {
  if (fseeko(f, static_cast<off_t>(offset), SEEK_SET) != 0 || std::fread(dst, 1, n, f) != n)
    throw FormatError(file, std::string("truncated zip archive: cannot read ") + what);
}

// Deflate stream of a zip entry, inflated on the fly.
class InflateSource final : public ByteSource {
 public:
  InflateSource(std::FILE* f, std::uint64_t compressed, std::uint64_t uncompressed,
                std::string file, std::string name)
      : in_(f, compressed), left_(uncompressed), file_(std::move(file)), name_(std::move(name)) {
    if (inflateInit2(&z_, -MAX_WBITS) != Z_OK)
      throw FormatError(file_, "array '" + name_ + "': cannot start zlib");
  }
  ~InflateSource() override { inflateEnd(&z_); }

  std::size_t read(std::uint8_t* dst, std::size_t n) override {
    z_.next_out = dst;
    z_.avail_out = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    while (z_.avail_out > 0 && !ended_) {
      if (z_.avail_in == 0) {
        const std::size_t got = in_.read(buffer_, sizeof(buffer_));
        if (got == 0) break;  // compressed data ended early: the caller reports truncation
        z_.next_in = buffer_;
        z_.avail_in = static_cast<uInt>(got);
      }
      const int rc = inflate(&z_, Z_NO_FLUSH);
      if (rc == Z_STREAM_END)
        ended_ = true;
      else if (rc != Z_OK && rc != Z_BUF_ERROR)
        throw FormatError(file_, "array '" + name_ + "': corrupt deflate data (" +
                                     (z_.msg ? z_.msg : "zlib error") + ")");
    }
    const std::size_t produced = static_cast<std::size_t>(z_.next_out - dst);
    left_ -= std::min<std::uint64_t>(left_, produced);
    return produced;
  }
  std::uint64_t remaining() const override { return left_; }

 private:
  FileRangeSource in_;
  std::uint64_t left_;
  std::string file_, name_;
  z_stream z_{};
  bool ended_ = false;
  std::uint8_t buffer_[1 << 16];
};

// Passes bytes through and keeps their CRC-32 and count.
class CrcSource final : public ByteSource {
 public:
  explicit CrcSource(ByteSource& inner) : inner_(inner) {}
  std::size_t read(std::uint8_t* dst, std::size_t n) override {
    const std::size_t got = inner_.read(dst, n);
    if (got > 0) crc_ = crc32_z(crc_, dst, got);  // a null buffer would reset the CRC
    total_ += got;
    return got;
  }
  std::uint64_t remaining() const override { return inner_.remaining(); }
  std::uint32_t crc() const { return static_cast<std::uint32_t>(crc_); }
  std::uint64_t total() const { return total_; }

 private:
  ByteSource& inner_;
  uLong crc_ = crc32(0, nullptr, 0);
  std::uint64_t total_ = 0;
};

// Applies a zip64 extra field to the fields that hold their 0xffffffff placeholders.
void applyZip64Extra(const std::uint8_t* extra, std::size_t len, NpzEntryInfo& e, bool sizesMax,
                     bool compMax, bool offsetMax, const std::string& file) {
  std::size_t pos = 0;
  while (pos + 4 <= len) {
    const std::uint16_t id = zip::get16(extra + pos);
    const std::uint16_t size = zip::get16(extra + pos + 2);
    if (pos + 4 + size > len) break;
    if (id == zip::kZip64ExtraId) {
      const std::uint8_t* p = extra + pos + 4;
      std::size_t left = size;
      auto take = [&](std::uint64_t& field) {
        if (left < 8) throw FormatError(file, "entry '" + e.zipName + "': short zip64 field");
        field = zip::get64(p);
        p += 8;
        left -= 8;
      };
      if (sizesMax) take(e.uncompressedSize);
      if (compMax) take(e.compressedSize);
      if (offsetMax) take(e.localHeaderOffset);
      return;
    }
    pos += 4 + size;
  }
  if (sizesMax || compMax || offsetMax)
    throw FormatError(file, "entry '" + e.zipName + "': zip64 sizes without a zip64 field");
}

}  // namespace

NpzReader::NpzReader(std::filesystem::path path) : path_(std::move(path)) {
  const std::string file = path_.string();
  auto f = openOrThrow(path_);
  std::error_code ec;
  const std::uint64_t fileSize = std::filesystem::file_size(path_, ec);
  if (ec || fileSize < 22) throw FormatError(file, "not a zip archive (too short)");

  // End of central directory: last 22 bytes plus up to 64 KiB of comment.
  const std::size_t tailLen =
      static_cast<std::size_t>(std::min<std::uint64_t>(fileSize, 22 + 65535 + 20));
  std::vector<std::uint8_t> tail(tailLen);
  readAt(f.get(), fileSize - tailLen, tail.data(), tailLen, file, "the end record");
  std::size_t eocd = std::string::npos;
  for (std::size_t i = tailLen - 22 + 1; i-- > 0;)
    if (zip::get32(&tail[i]) == zip::kEndSig) {
      eocd = i;
      break;
    }
  if (eocd == std::string::npos) throw FormatError(file, "not a zip archive (no end record)");
  const std::uint8_t* e = &tail[eocd];
  std::uint64_t count = zip::get16(e + 10);
  std::uint64_t cdSize = zip::get32(e + 12);
  std::uint64_t cdOffset = zip::get32(e + 16);
  if (zip::get16(e + 4) != 0 || zip::get16(e + 6) != 0)
    throw FormatError(file, "multi-disk zip archives are not supported");
  const std::uint64_t eocdOffset = fileSize - tailLen + eocd;
  if (eocd >= 20 && zip::get32(&tail[eocd - 20]) == zip::kZip64LocatorSig) {
    const std::uint64_t z64Offset = zip::get64(&tail[eocd - 20 + 8]);
    std::uint8_t rec[56];
    if (z64Offset + 56 > fileSize) throw FormatError(file, "zip64 end record out of range");
    readAt(f.get(), z64Offset, rec, 56, file, "the zip64 end record");
    if (zip::get32(rec) != zip::kZip64EndSig) throw FormatError(file, "bad zip64 end record");
    count = zip::get64(rec + 32);
    cdSize = zip::get64(rec + 40);
    cdOffset = zip::get64(rec + 48);
  }
  if (cdOffset > eocdOffset || cdSize > eocdOffset - cdOffset)
    throw FormatError(file, "central directory lies outside the file (truncated?)");
  limits::checkAllocation(file, count, 46, "zip entries", cdSize);
  std::vector<std::uint8_t> cd(static_cast<std::size_t>(cdSize));
  readAt(f.get(), cdOffset, cd.data(), cd.size(), file, "the central directory");

  std::size_t pos = 0;
  entries_.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t i = 0; i < count; ++i) {
    if (pos + 46 > cd.size() || zip::get32(&cd[pos]) != zip::kCentralHeaderSig)
      throw FormatError(file, "corrupt central directory at entry " + std::to_string(i));
    const std::uint8_t* h = &cd[pos];
    const std::size_t nameLen = zip::get16(h + 28), extraLen = zip::get16(h + 30),
                      commentLen = zip::get16(h + 32);
    if (pos + 46 + nameLen + extraLen + commentLen > cd.size())
      throw FormatError(file, "corrupt central directory at entry " + std::to_string(i));
    NpzEntryInfo info;
    info.zipName.assign(reinterpret_cast<const char*>(h + 46), nameLen);
    if (zip::get16(h + 8) & 1)
      throw FormatError(file, "entry '" + info.zipName + "' is encrypted (not supported)");
    info.method = zip::get16(h + 10);
    info.crc32 = zip::get32(h + 16);
    info.compressedSize = zip::get32(h + 20);
    info.uncompressedSize = zip::get32(h + 24);
    info.localHeaderOffset = zip::get32(h + 42);
    applyZip64Extra(h + 46 + nameLen, extraLen, info, info.uncompressedSize == zip::k32Max,
                    info.compressedSize == zip::k32Max, info.localHeaderOffset == zip::k32Max,
                    file);
    if (info.localHeaderOffset > cdOffset || info.compressedSize > cdOffset)
      throw FormatError(file, "entry '" + info.zipName + "' lies outside the archive");
    info.name = info.zipName;
    if (info.name.size() > 4 && info.name.ends_with(".npy")) info.name.resize(info.name.size() - 4);
    entries_.push_back(std::move(info));
    pos += 46 + nameLen + extraLen + commentLen;
  }
}

std::vector<std::string> NpzReader::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

const NpzEntryInfo* NpzReader::find(std::string_view name) const {
  for (const auto& e : entries_)
    if (e.name == name || e.zipName == name) return &e;
  return nullptr;
}

NpyArray NpzReader::read(std::string_view name) const {
  const std::string file = path_.string();
  const NpzEntryInfo* e = find(name);
  if (!e) throw FormatError(file, "no array '" + std::string(name) + "' in the archive");
  auto f = openOrThrow(path_);
  std::uint8_t lh[30];
  readAt(f.get(), e->localHeaderOffset, lh, 30, file, "a local header");
  if (zip::get32(lh) != zip::kLocalHeaderSig)
    throw FormatError(file, "entry '" + e->zipName + "': bad local header");
  const std::uint64_t dataStart =
      e->localHeaderOffset + 30 + zip::get16(lh + 26) + zip::get16(lh + 28);
  std::error_code ec;
  const std::uint64_t fileSize = std::filesystem::file_size(path_, ec);
  if (dataStart + e->compressedSize > fileSize)
    throw FormatError(file, "entry '" + e->zipName + "': data runs past the end (truncated)");
  if (fseeko(f.get(), static_cast<off_t>(dataStart), SEEK_SET) != 0)
    throw FormatError(file, "entry '" + e->zipName + "': cannot seek");

  std::unique_ptr<ByteSource> raw;
  if (e->method == 0) {
    if (e->compressedSize != e->uncompressedSize)
      throw FormatError(file, "entry '" + e->zipName + "': stored sizes disagree");
    raw = std::make_unique<FileRangeSource>(f.get(), e->compressedSize);
  } else if (e->method == 8) {
    raw = std::make_unique<InflateSource>(f.get(), e->compressedSize, e->uncompressedSize, file,
                                          e->name);
  } else {
    throw FormatError(file, "entry '" + e->zipName + "': unsupported compression method " +
                                std::to_string(e->method));
  }
  CrcSource source(*raw);
  NpyArray array = readNpyFrom(source, file, e->name);
  std::uint8_t extra;
  if (source.read(&extra, 1) != 0)
    throw FormatError(file, "array '" + e->name + "': unexpected bytes after the array data");
  if (source.total() != e->uncompressedSize)
    throw FormatError(file, "array '" + e->name + "': entry size " +
                                std::to_string(e->uncompressedSize) + " but " +
                                std::to_string(source.total()) + " bytes decoded");
  if (source.crc() != e->crc32)
    throw FormatError(file, "array '" + e->name + "': CRC-32 mismatch (corrupt archive)");
  return array;
}

std::map<std::string, NpyArray> NpzReader::readAll() const {
  std::map<std::string, NpyArray> out;
  for (const auto& e : entries_) out.emplace(e.name, read(e.zipName));
  return out;
}

std::map<std::string, NpyArray> readNpz(const std::filesystem::path& path) {
  return NpzReader(path).readAll();
}

}  // namespace s4d
