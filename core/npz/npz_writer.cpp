// NpzWriter: stored or deflated .npy entries, zip64 records where sizes need them.
#include <zlib.h>

#include <algorithm>

#include "core/base/error.h"
#include "core/npz/npz.h"
#include "core/npz/zip_bytes.h"

namespace s4d {
namespace {

constexpr std::uint16_t kDosDate1980 = (0 << 9) | (1 << 5) | 1;  // deterministic timestamps
constexpr std::uint16_t kVersionMadeBy = (3 << 8) | 45;          // unix, zip 4.5
constexpr std::uint64_t kZip64Threshold = 0xffffffffull - (1ull << 24);

std::string localHeader(const NpzEntryInfo& e, bool zip64) {
  std::string h;
  zip::put32(h, zip::kLocalHeaderSig);
  zip::put16(h, zip64 ? 45 : 20);
  zip::put16(h, 0);  // flags
  zip::put16(h, e.method);
  zip::put16(h, 0);
  zip::put16(h, kDosDate1980);
  zip::put32(h, e.crc32);
  zip::put32(h, zip64 ? zip::k32Max : e.compressedSize);
  zip::put32(h, zip64 ? zip::k32Max : e.uncompressedSize);
  zip::put16(h, e.zipName.size());
  zip::put16(h, zip64 ? 20 : 0);
  h += e.zipName;
  if (zip64) {
    zip::put16(h, zip::kZip64ExtraId);
    zip::put16(h, 16);
    zip::put64(h, e.uncompressedSize);
    zip::put64(h, e.compressedSize);
  }
  return h;
}

std::string centralHeader(const NpzEntryInfo& e, bool force64) {
  const bool big = force64 || e.uncompressedSize >= zip::k32Max ||
                   e.compressedSize >= zip::k32Max || e.localHeaderOffset >= zip::k32Max;
  std::string h;
  zip::put32(h, zip::kCentralHeaderSig);
  zip::put16(h, kVersionMadeBy);
  zip::put16(h, big ? 45 : 20);
  zip::put16(h, 0);
  zip::put16(h, e.method);
  zip::put16(h, 0);
  zip::put16(h, kDosDate1980);
  zip::put32(h, e.crc32);
  zip::put32(h, big ? zip::k32Max : e.compressedSize);
  zip::put32(h, big ? zip::k32Max : e.uncompressedSize);
  zip::put16(h, e.zipName.size());
  zip::put16(h, big ? 28 : 0);
  zip::put16(h, 0);  // comment
  zip::put16(h, 0);  // disk
  zip::put16(h, 0);  // internal attributes
  zip::put32(h, 0644u << 16);
  zip::put32(h, big ? zip::k32Max : e.localHeaderOffset);
  h += e.zipName;
  if (big) {
    zip::put16(h, zip::kZip64ExtraId);
    zip::put16(h, 24);
    zip::put64(h, e.uncompressedSize);
    zip::put64(h, e.compressedSize);
    zip::put64(h, e.localHeaderOffset);
  }
  return h;
}

}  // namespace

NpzWriter::NpzWriter(std::filesystem::path path, NpzWriteOptions options)
    : out_(std::move(path)), options_(options) {
  if (options_.deflateLevel < 0 || options_.deflateLevel > 9)
    throw InvalidArgument("NpzWriteOptions::deflateLevel must be 0..9");
}

void NpzWriter::add(const std::string& name, const NpyArray& array) {
  if (closed_) throw InvalidArgument("NpzWriter::add after close");
  if (name.empty() || name.size() > 60000) throw InvalidArgument("npz array name '" + name + "'");
  for (const auto& w : written_)
    if (w.info.name == name) throw InvalidArgument("npz array '" + name + "' added twice");
  const std::string preamble = encodeNpyPreamble(array);
  const auto data = array.bytes();

  Written w;
  w.info.name = name;
  w.info.zipName = name + ".npy";
  w.info.method = options_.compression == NpzCompression::kDeflated ? 8 : 0;
  w.info.uncompressedSize = preamble.size() + data.size();
  w.info.localHeaderOffset = out_.position();
  uLong crc = crc32(0, nullptr, 0);
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(preamble.data()), preamble.size());
  if (!data.empty()) crc = crc32_z(crc, data.data(), data.size());  // null resets the CRC
  w.info.crc32 = static_cast<std::uint32_t>(crc);
  w.zip64 = options_.forceZip64 || w.info.uncompressedSize >= kZip64Threshold;

  if (w.info.method == 0) {
    w.info.compressedSize = w.info.uncompressedSize;
    out_.write(localHeader(w.info, w.zip64));
    out_.write(preamble);
    out_.write(data.data(), data.size());
  } else {
    const std::string header = localHeader(w.info, w.zip64);
    out_.write(header);
    const std::uint64_t dataStart = out_.position();
    z_stream z{};
    if (deflateInit2(&z, options_.deflateLevel, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) !=
        Z_OK)
      throw FormatError(out_.path().string(), "cannot start zlib");
    std::vector<std::uint8_t> buffer(1 << 16);
    auto pump = [&](const std::uint8_t* in, std::size_t n, bool last) {
      // zlib takes at most 4 GiB per call: feed big arrays in slices.
      do {
        const std::size_t slice = std::min<std::size_t>(n, 1u << 30);
        z.next_in = const_cast<Bytef*>(in);
        z.avail_in = static_cast<uInt>(slice);
        in += slice;
        n -= slice;
        const int flush = (last && n == 0) ? Z_FINISH : Z_NO_FLUSH;
        do {
          z.next_out = buffer.data();
          z.avail_out = static_cast<uInt>(buffer.size());
          deflate(&z, flush);
          out_.write(buffer.data(), buffer.size() - z.avail_out);
        } while (z.avail_out == 0 || (flush == Z_FINISH && z.avail_in > 0));
      } while (n > 0);
    };
    try {
      pump(reinterpret_cast<const std::uint8_t*>(preamble.data()), preamble.size(), false);
      pump(data.data(), data.size(), true);
    } catch (...) {
      deflateEnd(&z);
      throw;
    }
    deflateEnd(&z);
    w.info.compressedSize = out_.position() - dataStart;
    if (!w.zip64 && w.info.compressedSize >= zip::k32Max)
      throw FormatError(out_.path().string(), "array '" + name + "' does not compress into zip32");
    out_.patch(w.info.localHeaderOffset, localHeader(w.info, w.zip64));
  }
  written_.push_back(std::move(w));
}

void NpzWriter::close() {
  if (closed_) return;
  const std::uint64_t cdOffset = out_.position();
  for (const auto& w : written_) out_.write(centralHeader(w.info, options_.forceZip64));
  const std::uint64_t cdSize = out_.position() - cdOffset;
  const std::uint64_t n = written_.size();
  const bool zip64 =
      options_.forceZip64 || n >= zip::k16Max || cdOffset >= zip::k32Max || cdSize >= zip::k32Max;
  std::string end;
  if (zip64) {
    const std::uint64_t recordOffset = out_.position();
    zip::put32(end, zip::kZip64EndSig);
    zip::put64(end, 44);  // size of the rest of this record
    zip::put16(end, kVersionMadeBy);
    zip::put16(end, 45);
    zip::put32(end, 0);
    zip::put32(end, 0);
    zip::put64(end, n);
    zip::put64(end, n);
    zip::put64(end, cdSize);
    zip::put64(end, cdOffset);
    zip::put32(end, zip::kZip64LocatorSig);
    zip::put32(end, 0);
    zip::put64(end, recordOffset);
    zip::put32(end, 1);
  }
  zip::put32(end, zip::kEndSig);
  zip::put16(end, 0);
  zip::put16(end, 0);
  zip::put16(end, zip64 ? zip::k16Max : n);
  zip::put16(end, zip64 ? zip::k16Max : n);
  zip::put32(end, zip64 ? zip::k32Max : cdSize);
  zip::put32(end, zip64 ? zip::k32Max : cdOffset);
  zip::put16(end, 0);
  out_.write(end);
  out_.commit();
  closed_ = true;
}

void writeNpz(const std::filesystem::path& path, const std::map<std::string, NpyArray>& arrays,
              NpzWriteOptions options) {
  NpzWriter writer(path, options);
  for (const auto& [name, array] : arrays) writer.add(name, array);
  writer.close();
}

}  // namespace s4d
