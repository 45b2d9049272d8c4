// .npy header parsing/encoding and streaming read/write.
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"
#include "core/npz/atomic_file.h"
#include "core/npz/npy.h"
#include "core/npz/npy_stream.h"

namespace s4d {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMaxHeaderBytes = 1 << 20;  // numpy itself caps headers far lower

std::string where(const std::string& name) {
  return name.empty() ? std::string() : "array '" + name + "': ";
}

// A tiny reader for the Python literal numpy writes as the header.
class DictParser {
 public:
  DictParser(std::string_view text, const std::string& file, const std::string& name)
      : s_(text), file_(file), name_(name) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw FormatError(file_, where(name_) + "bad .npy header (" + problem +
                                 "): " + std::string(s_.substr(0, 200)));
  }
  void skipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool consume(char c) {
    skipSpace();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  void expect(char c) {
    if (!consume(c)) fail(std::string("expected '") + c + "'");
  }
  std::string string() {
    skipSpace();
    if (pos_ >= s_.size() || (s_[pos_] != '\'' && s_[pos_] != '"')) fail("expected a string");
    const char quote = s_[pos_++];
    const auto end = s_.find(quote, pos_);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string out(s_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return out;
  }
  bool boolean() {
    skipSpace();
    if (s_.substr(pos_, 4) == "True") return pos_ += 4, true;
    if (s_.substr(pos_, 5) == "False") return pos_ += 5, false;
    fail("expected True or False");
  }
  std::vector<std::uint64_t> tuple() {
    expect('(');
    std::vector<std::uint64_t> dims;
    while (!consume(')')) {
      skipSpace();
      if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_])))
        fail("shape must hold non-negative integers");
      std::uint64_t v = 0;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
        if (v > (~0ull) / 10 - 9) fail("shape value overflows");
        v = v * 10 + (s_[pos_++] - '0');
      }
      if (pos_ < s_.size() && s_[pos_] == 'L') ++pos_;  // Python 2 longs
      dims.push_back(v);
      if (!consume(',')) {
        expect(')');
        break;
      }
    }
    return dims;
  }
  bool atEnd() {
    skipSpace();
    return pos_ >= s_.size();
  }
  char peek() {
    skipSpace();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }

 private:
  std::string_view s_;
  const std::string& file_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

void parseDescr(const std::string& d, NpyHeader& h, const DictParser& p) {
  if (d.size() < 3) p.fail("unsupported dtype '" + d + "'");
  const char order = d[0], kind = d[1];
  if (order != '<' && order != '>' && order != '|' && order != '=')
    p.fail("unsupported dtype '" + d + "'");
  int size = 0;
  for (std::size_t i = 2; i < d.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(d[i])) || size > 100)
      p.fail("unsupported dtype '" + d + "'");
    size = size * 10 + (d[i] - '0');
  }
  const bool ok =
      (kind == 'b' && size == 1) ||
      ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8)) ||
      (kind == 'f' && (size == 4 || size == 8));
  if (!ok) p.fail("unsupported dtype '" + d + "' (only bool, int, uint, float32/64)");
  h.dtype = {static_cast<NpyKind>(kind), size};
  h.bigEndian = order == '>' && size > 1;
}

void readExactly(ByteSource& src, std::uint8_t* dst, std::size_t n, const std::string& file,
                 const std::string& name, const char* what) {
  const std::size_t got = src.read(dst, n);
  if (got != n)
    throw FormatError(file, where(name) + "truncated: " + what + " ends after " +
                                std::to_string(got) + " of " + std::to_string(n) + " bytes");
}

void byteSwap(std::uint8_t* data, std::uint64_t count, int size) {
  for (std::uint64_t i = 0; i < count; ++i, data += size)
    for (int a = 0, b = size - 1; a < b; ++a, --b) std::swap(data[a], data[b]);
}

}  // namespace

NpyHeader parseNpyHeaderDict(std::string_view dict, const std::string& file,
                             const std::string& name) {
  DictParser p(dict, file, name);
  NpyHeader h;
  bool haveDescr = false, haveOrder = false, haveShape = false;
  p.expect('{');
  while (!p.consume('}')) {
    const std::string key = p.string();
    p.expect(':');
    if (key == "descr") {
      if (p.peek() == '[') p.fail("structured dtypes are not supported");
      parseDescr(p.string(), h, p);
      haveDescr = true;
    } else if (key == "fortran_order") {
      h.fortranOrder = p.boolean();
      haveOrder = true;
    } else if (key == "shape") {
      h.shape = p.tuple();
      haveShape = true;
    } else {
      p.fail("unknown key '" + key + "'");
    }
    if (!p.consume(',')) {
      p.expect('}');
      break;
    }
  }
  if (!haveDescr || !haveOrder || !haveShape) p.fail("missing descr, fortran_order or shape");
  return h;
}

std::string encodeNpyPreamble(const NpyArray& array) {
  std::string dict = "{'descr': '" + array.dtype().descr() +
                     "', 'fortran_order': " + (array.fortranOrder() ? "True" : "False") +
                     ", 'shape': " + array.shapeString() + ", }";
  auto build = [&](int major) {
    const std::size_t lenBytes = major == 1 ? 2 : 4;
    const std::size_t fixed = 6 + 2 + lenBytes;
    std::size_t total = fixed + dict.size() + 1;
    total = (total + 63) / 64 * 64;
    const std::size_t headerLen = total - fixed;
    std::string out(kMagic, 6);
    out += static_cast<char>(major);
    out += '\0';
    for (std::size_t i = 0; i < lenBytes; ++i)
      out += static_cast<char>((headerLen >> (8 * i)) & 0xff);
    out += dict;
    out.append(headerLen - dict.size() - 1, ' ');
    out += '\n';
    return std::pair{out, headerLen};
  };
  auto [v1, len1] = build(1);
  if (len1 <= 0xffff) return v1;
  return build(2).first;
}

NpyArray readNpyFrom(ByteSource& source, const std::string& file, const std::string& name) {
  std::uint8_t pre[10];
  readExactly(source, pre, 8, file, name, "the .npy preamble");
  if (std::memcmp(pre, kMagic, 6) != 0)
    throw FormatError(file, where(name) + "not a .npy stream (bad magic)");
  const int major = pre[6];
  if (major < 1 || major > 3)
    throw FormatError(file, where(name) + "unsupported .npy format version " +
                                std::to_string(major) + "." + std::to_string(pre[7]));
  std::uint64_t headerLen = 0;
  if (major == 1) {
    readExactly(source, pre + 8, 2, file, name, "the .npy preamble");
    headerLen = pre[8] | (pre[9] << 8);
  } else {
    std::uint8_t len[4];
    readExactly(source, len, 4, file, name, "the .npy preamble");
    headerLen = len[0] | (len[1] << 8) | (len[2] << 16) | (std::uint64_t(len[3]) << 24);
  }
  if (headerLen > kMaxHeaderBytes ||
      (source.remaining() != ByteSource::kUnknown && headerLen > source.remaining()))
    throw FormatError(file, where(name) + "header length " + std::to_string(headerLen) +
                                " is impossible (truncated or corrupt file)");
  std::string dict(headerLen, '\0');
  readExactly(source, reinterpret_cast<std::uint8_t*>(dict.data()), headerLen, file, name,
              "the .npy header");
  const NpyHeader h = parseNpyHeaderDict(dict, file, name);

  std::uint64_t count = 1;
  for (auto d : h.shape) {
    if (d != 0 && count > limits::kMaxArrayBytes / d)
      throw FormatError(file, where(name) + "shape " + npyShapeString(h.shape) +
                                  " is over the limit of " +
                                  std::to_string(limits::kMaxArrayBytes) + " bytes");
    count *= d;
  }
  const std::string what = name.empty() ? std::string("array") : "array '" + name + "'";
  limits::checkAllocation(file, count, h.dtype.itemSize, what.c_str());
  const std::uint64_t left = source.remaining();
  if (left != ByteSource::kUnknown && count * h.dtype.itemSize > left)
    throw FormatError(file, where(name) + "truncated: header claims shape " +
                                npyShapeString(h.shape) + " (" +
                                std::to_string(count * h.dtype.itemSize) + " bytes) but only " +
                                std::to_string(left) + " bytes follow");
  NpyArray array(h.dtype, h.shape, h.fortranOrder);
  auto bytes = array.mutableBytes();
  readExactly(source, bytes.data(), bytes.size(), file, name, "the array data");
  if (h.bigEndian) byteSwap(bytes.data(), count, h.dtype.itemSize);
  array.setOrigin(file, name);
  return array;
}

std::size_t FileRangeSource::read(std::uint8_t* dst, std::size_t n) {
  const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(n, left_));
  const std::size_t got = want ? std::fread(dst, 1, want, file_) : 0;
  left_ -= got;
  return got;
}

NpyArray readNpy(const std::filesystem::path& path) {
  requireRegularFile(path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw FormatError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  try {
    FileRangeSource source(f, ec ? ByteSource::kUnknown : size);
    NpyArray array = readNpyFrom(source, path.string(), "");
    std::uint8_t extra;
    if (source.read(&extra, 1) != 0)
      throw FormatError(path.string(), "unexpected bytes after the array data");
    std::fclose(f);
    array.setOrigin(path.string(), path.stem().string());
    return array;
  } catch (...) {
    std::fclose(f);
    throw;
  }
}

void writeNpy(const std::filesystem::path& path, const NpyArray& array) {
  AtomicFileWriter out(path);
  out.write(encodeNpyPreamble(array));
  out.write(array.bytes().data(), array.bytes().size());
  out.commit();
}

}  // namespace s4d
