#include "core/video/mp4_sample_table.h"

#include <array>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"

namespace s4d::mp4 {
namespace {

constexpr std::uint64_t kMaxMoovBytes = 1ull << 30;  // 1 GiB of sample tables is absurd already

// Bounds-checked big-endian reader over one box's payload.
class Reader {
 public:
  Reader(const std::string& file, const std::uint8_t* data, std::size_t size)
      : file_(file), data_(data), size_(size) {}
  std::size_t remaining() const { return size_ - pos_; }
  std::size_t pos() const { return pos_; }
  void skip(std::size_t n) {
    need(n);
    pos_ += n;
  }
  std::uint8_t u8() {
    need(1);
    return data_[pos_++];
  }
  std::uint32_t u32() {
    need(4);
    const auto* p = data_ + pos_;
    pos_ += 4;
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           p[3];
  }
  std::uint64_t u64() {
    const std::uint64_t hi = u32();
    return (hi << 32) | u32();
  }
  std::string fourcc() {
    need(4);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), 4);
    pos_ += 4;
    return s;
  }
  Reader sub(std::size_t n) {
    need(n);
    Reader r(file_, data_ + pos_, n);
    pos_ += n;
    return r;
  }
  // Count of table entries of `entryBytes` each, checked against the bytes left.
  std::uint32_t entryCount(std::size_t entryBytes, const char* box) {
    const std::uint32_t n = u32();
    if (entryBytes > 0 && n > remaining() / entryBytes)
      throw FormatError(file_, std::string("MP4 '") + box + "' box claims " + std::to_string(n) +
                                   " entries, more than its size holds");
    return n;
  }
  [[noreturn]] void fail(const std::string& problem) const { throw FormatError(file_, problem); }

 private:
  void need(std::size_t n) const {
    if (n > size_ - pos_) throw FormatError(file_, "MP4 box is truncated");
  }
  const std::string& file_;
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

struct BoxHeader {
  std::string type;
  std::uint64_t payloadSize = 0;
};

// Reads the next child box header inside `r`; the payload follows.
BoxHeader nextBox(Reader& r) {
  BoxHeader h;
  std::uint64_t size = r.u32();
  h.type = r.fourcc();
  std::uint64_t headerBytes = 8;
  if (size == 1) {
    size = r.u64();
    headerBytes = 16;
  } else if (size == 0) {
    size = r.remaining() + headerBytes;
  }
  if (size < headerBytes || size - headerBytes > r.remaining())
    r.fail("MP4 box '" + h.type + "' has an invalid size");
  h.payloadSize = size - headerBytes;
  return h;
}

struct StblTables {
  std::vector<std::uint32_t> sampleSizes;
  std::uint32_t constantSize = 0, sampleCount = 0;
  std::vector<std::array<std::uint32_t, 2>> stsc;  // (first chunk, samples per chunk)
  std::vector<std::uint64_t> chunkOffsets;
  std::vector<std::int32_t> ctts;
  bool haveSizes = false;
};

void readStbl(Reader r, StblTables& t, const std::string& file) {
  while (r.remaining() >= 8) {
    const BoxHeader h = nextBox(r);
    Reader b = r.sub(h.payloadSize);
    if (h.type == "stsz") {
      b.skip(4);
      t.constantSize = b.u32();
      t.sampleCount = b.u32();
      t.haveSizes = true;
      if (t.constantSize == 0) {
        if (t.sampleCount > b.remaining() / 4)
          b.fail("MP4 'stsz' box lists more samples than it holds");
        t.sampleSizes.resize(t.sampleCount);
        for (auto& s : t.sampleSizes) s = b.u32();
      }
    } else if (h.type == "stz2") {
      b.skip(7);
      const unsigned bits = b.u8();
      t.sampleCount = b.u32();
      if (bits != 4 && bits != 8 && bits != 16) b.fail("MP4 'stz2' box has an invalid field size");
      if (t.sampleCount > b.remaining() * 8 / bits) b.fail("MP4 'stz2' box is truncated");
      t.sampleSizes.resize(t.sampleCount);
      t.haveSizes = true;
      std::uint8_t pending = 0;
      for (std::uint32_t i = 0; i < t.sampleCount; ++i) {
        if (bits == 16) {
          t.sampleSizes[i] = (std::uint32_t{b.u8()} << 8) | b.u8();
        } else if (bits == 8) {
          t.sampleSizes[i] = b.u8();
        } else {
          if (i % 2 == 0) pending = b.u8();
          t.sampleSizes[i] = i % 2 == 0 ? pending >> 4 : pending & 0xF;
        }
      }
    } else if (h.type == "stsc") {
      b.skip(4);
      const std::uint32_t n = b.entryCount(12, "stsc");
      t.stsc.resize(n);
      for (auto& e : t.stsc) {
        e[0] = b.u32();
        e[1] = b.u32();
        b.skip(4);
      }
    } else if (h.type == "stco" || h.type == "co64") {
      b.skip(4);
      const bool wide = h.type == "co64";
      const std::uint32_t n = b.entryCount(wide ? 8 : 4, h.type.c_str());
      t.chunkOffsets.resize(n);
      for (auto& o : t.chunkOffsets) o = wide ? b.u64() : b.u32();
    } else if (h.type == "ctts") {
      b.skip(4);
      const std::uint32_t n = b.entryCount(8, "ctts");
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t count = b.u32();
        const auto offset = static_cast<std::int32_t>(b.u32());  // signed in v1, and in practice
        limits::checkAllocation(file, std::uint64_t{t.ctts.size()} + count, 4, "MP4 'ctts' table");
        t.ctts.insert(t.ctts.end(), count, offset);
      }
    }
  }
}

void finishTrack(TrackSamples& track, const StblTables& t, const std::string& file) {
  if (!t.haveSizes) return;  // no sample table: nothing to list
  const std::uint32_t n = t.sampleCount;
  track.offsets.reserve(n);
  std::uint32_t sample = 0;
  for (std::size_t e = 0; e < t.stsc.size() && sample < n; ++e) {
    const std::uint32_t first = t.stsc[e][0];
    const std::uint32_t last = e + 1 < t.stsc.size()
                                   ? t.stsc[e + 1][0]
                                   : static_cast<std::uint32_t>(t.chunkOffsets.size()) + 1;
    if (first == 0 || last < first || last - 1 > t.chunkOffsets.size())
      throw FormatError(file, "MP4 'stsc' box refers to chunks that do not exist");
    for (std::uint32_t chunk = first; chunk < last && sample < n; ++chunk) {
      std::uint64_t offset = t.chunkOffsets[chunk - 1];
      for (std::uint32_t k = 0; k < t.stsc[e][1] && sample < n; ++k, ++sample) {
        track.offsets.push_back(offset);
        offset += t.constantSize ? t.constantSize : t.sampleSizes[sample];
      }
    }
  }
  if (track.offsets.size() != n)
    throw FormatError(file, "MP4 sample table lists " + std::to_string(n) +
                                " samples but its "
                                "chunks hold only " +
                                std::to_string(track.offsets.size()));
  if (!t.ctts.empty()) {
    track.ctsOffsets = t.ctts;
    track.ctsOffsets.resize(n, t.ctts.back());  // short tables repeat the last offset
  }
}

void readTrak(Reader r, MovieSamples& movie, const std::string& file) {
  TrackSamples track;
  StblTables tables;
  // trak > tkhd, mdia > (mdhd, hdlr, minf > stbl)
  std::function<void(Reader)> walk = [&](Reader box) {
    while (box.remaining() >= 8) {
      const BoxHeader h = nextBox(box);
      Reader b = box.sub(h.payloadSize);
      if (h.type == "mdia" || h.type == "minf") {
        walk(b);
      } else if (h.type == "stbl") {
        readStbl(b, tables, file);
      } else if (h.type == "tkhd") {
        const unsigned version = b.u8();
        b.skip(3 + (version == 1 ? 16 : 8));
        track.trackId = b.u32();
      } else if (h.type == "mdhd") {
        const unsigned version = b.u8();
        b.skip(3 + (version == 1 ? 16 : 8));
        track.timescale = b.u32();
      } else if (h.type == "hdlr") {
        b.skip(8);
        track.handler = b.fourcc();
      }
    }
  };
  walk(r);
  finishTrack(track, tables, file);
  movie.tracks.push_back(std::move(track));
}

}  // namespace

MovieSamples readMovieSamples(const std::filesystem::path& path) {
  const std::string file = path.string();
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw FormatError(file, "cannot open");
  const auto fileSize = static_cast<std::uint64_t>(in.tellg());
  // Walk the top-level boxes by their headers only, to find 'moov' wherever it is.
  std::uint64_t pos = 0;
  std::optional<std::pair<std::uint64_t, std::uint64_t>> moov;  // payload offset, size
  bool fragmentBoxes = false;
  while (pos + 8 <= fileSize) {
    std::uint8_t hdr[16];
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(hdr), 8)) break;
    std::uint64_t size = (std::uint64_t{hdr[0]} << 24) | (hdr[1] << 16) | (hdr[2] << 8) | hdr[3];
    const std::string type(reinterpret_cast<char*>(hdr + 4), 4);
    std::uint64_t headerBytes = 8;
    if (size == 1) {
      if (!in.read(reinterpret_cast<char*>(hdr + 8), 8)) break;
      size = 0;
      for (int i = 8; i < 16; ++i) size = (size << 8) | hdr[i];
      headerBytes = 16;
    } else if (size == 0) {
      size = fileSize - pos;
    }
    if (size < headerBytes)
      throw FormatError(file, "MP4 top-level box '" + type + "' has an invalid size");
    if (type == "moov") {
      if (pos + size > fileSize) throw FormatError(file, "MP4 'moov' box is truncated");
      moov = std::make_pair(pos + headerBytes, size - headerBytes);
    }
    if (type == "moof") fragmentBoxes = true;
    pos += size;
  }
  if (!moov) throw FormatError(file, "no MP4 'moov' box (not an MP4/MOV file, or truncated)");
  if (moov->second > kMaxMoovBytes) throw FormatError(file, "MP4 'moov' box is implausibly large");
  std::vector<std::uint8_t> bytes(moov->second);
  in.seekg(static_cast<std::streamoff>(moov->first));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw FormatError(file, "cannot read the MP4 'moov' box");

  MovieSamples movie;
  movie.fragmented = fragmentBoxes;
  Reader r(file, bytes.data(), bytes.size());
  while (r.remaining() >= 8) {
    const BoxHeader h = nextBox(r);
    Reader b = r.sub(h.payloadSize);
    if (h.type == "trak") readTrak(b, movie, file);
    if (h.type == "mvex") movie.fragmented = true;
  }
  return movie;
}

}  // namespace s4d::mp4
