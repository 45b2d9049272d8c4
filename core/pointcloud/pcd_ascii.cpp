#include "core/pointcloud/pcd_ascii.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "core/base/error.h"
#include "core/base/limits.h"

namespace s4d {
namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

template <typename F>
bool parseFloat(const char* b, const char* e, F& v) {
  const auto r = std::from_chars(b, e, v);
  if (r.ptr != e) return false;
  if (r.ec == std::errc()) return true;
  if (r.ec != std::errc::result_out_of_range) return false;
  // Subnormals (e.g. packed colours printed as floats): let strtod round them.
  char tmp[64];
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(e - b), sizeof(tmp) - 1);
  std::memcpy(tmp, b, n);
  tmp[n] = '\0';
  v = static_cast<F>(std::strtod(tmp, nullptr));
  return true;
}

// Stores one text value as `type` at `out`. Integer fields accept a float token ("11.0").
bool storeValue(ScalarType type, const char* b, const char* e, std::uint8_t* out) {
  auto put = [&](auto v) {
    std::memcpy(out, &v, sizeof(v));
    return true;
  };
  if (type == ScalarType::F32) {
    float v;
    return parseFloat(b, e, v) && put(v);
  }
  if (type == ScalarType::F64) {
    double v;
    return parseFloat(b, e, v) && put(v);
  }
  std::int64_t si = 0;
  std::uint64_t ui = 0;
  const bool isUnsigned = type == ScalarType::U8 || type == ScalarType::U16 ||
                          type == ScalarType::U32 || type == ScalarType::U64;
  bool ok = false;
  if (isUnsigned) {
    const auto r = std::from_chars(b, e, ui);
    ok = r.ec == std::errc() && r.ptr == e;
  } else {
    const auto r = std::from_chars(b, e, si);
    ok = r.ec == std::errc() && r.ptr == e;
  }
  if (!ok) {
    double d;
    if (!parseFloat(b, e, d) || !std::isfinite(d)) return false;
    // A value no 64-bit integer holds is bad input (casting it would be undefined).
    if (d <= -9.2233720368547758e18 ||
        d >= (isUnsigned ? 1.8446744073709552e19 : 9.2233720368547758e18))
      return false;
    if (isUnsigned)
      ui = d < 0 ? 0 : static_cast<std::uint64_t>(d);
    else
      si = static_cast<std::int64_t>(d);
  }
  switch (type) {
    case ScalarType::I8:
      return put(static_cast<std::int8_t>(si));
    case ScalarType::U8:
      return put(static_cast<std::uint8_t>(ui));
    case ScalarType::I16:
      return put(static_cast<std::int16_t>(si));
    case ScalarType::U16:
      return put(static_cast<std::uint16_t>(ui));
    case ScalarType::I32:
      return put(static_cast<std::int32_t>(si));
    case ScalarType::U32:
      return put(static_cast<std::uint32_t>(ui));
    case ScalarType::I64:
      return put(si);
    default:
      return put(ui);
  }
}

template <typename T>
void appendNumber(std::string& out, T v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

void appendValue(ScalarType type, const std::uint8_t* p, std::string& out) {
  auto get = [&](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return v;
  };
  switch (type) {
    case ScalarType::I8:
      return appendNumber(out, int(get(std::int8_t{})));
    case ScalarType::U8:
      return appendNumber(out, unsigned(get(std::uint8_t{})));
    case ScalarType::I16:
      return appendNumber(out, get(std::int16_t{}));
    case ScalarType::U16:
      return appendNumber(out, get(std::uint16_t{}));
    case ScalarType::I32:
      return appendNumber(out, get(std::int32_t{}));
    case ScalarType::U32:
      return appendNumber(out, get(std::uint32_t{}));
    case ScalarType::I64:
      return appendNumber(out, get(std::int64_t{}));
    case ScalarType::U64:
      return appendNumber(out, get(std::uint64_t{}));
    case ScalarType::F32: {
      const float v = get(float{});
      if (std::isnan(v)) return out.append("nan"), void();
      return appendNumber(out, v);
    }
    case ScalarType::F64: {
      const double v = get(double{});
      if (std::isnan(v)) return out.append("nan"), void();
      return appendNumber(out, v);
    }
  }
}

}  // namespace

std::vector<std::uint8_t> pcdAsciiToRecords(const std::string& file, const PcdHeader& header,
                                            const std::uint8_t* data, std::size_t size) {
  std::size_t valuesPerPoint = 0;
  for (const auto& f : header.fields) valuesPerPoint += f.count;
  // Every value takes at least one character: refuse a lying POINTS before allocating.
  if (header.points * valuesPerPoint > size)
    throw FormatError(file, "ascii data section has " + std::to_string(size) +
                                " bytes, too few for POINTS " + std::to_string(header.points) +
                                " x " + std::to_string(valuesPerPoint) +
                                " values (truncated file or lying header)");
  limits::checkAllocation(file, header.points, header.pointBytes, "POINTS");
  std::vector<std::uint8_t> records(header.points * header.pointBytes);
  const char* p = reinterpret_cast<const char*>(data);
  const char* const end = p + size;
  std::size_t line = 0;
  for (std::uint64_t i = 0; i < header.points; ++i) {
    // Next non-empty line.
    const char* lineEnd;
    for (;;) {
      if (p >= end)
        throw FormatError(file, "ascii data has " + std::to_string(i) + " points but POINTS says " +
                                    std::to_string(header.points) + " (truncated file)");
      lineEnd = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (!lineEnd) lineEnd = end;
      ++line;
      const char* q = p;
      while (q < lineEnd && isSpace(*q)) ++q;
      if (q < lineEnd) break;
      p = lineEnd + 1;
    }
    std::uint8_t* record = records.data() + i * header.pointBytes;
    std::size_t parsed = 0;
    for (const auto& f : header.fields) {
      const std::size_t elem = scalarSize(f.type);
      for (std::uint32_t c = 0; c < f.count; ++c) {
        while (p < lineEnd && isSpace(*p)) ++p;
        const char* tokenEnd = p;
        while (tokenEnd < lineEnd && !isSpace(*tokenEnd)) ++tokenEnd;
        if (p == tokenEnd)
          throw FormatError(file, "ascii data point " + std::to_string(i) + " (data line " +
                                      std::to_string(line) + ") has " + std::to_string(parsed) +
                                      " values, expected " + std::to_string(valuesPerPoint));
        if (!storeValue(f.type, p, tokenEnd, record + f.offset + c * elem))
          throw FormatError(file, "ascii data line " + std::to_string(line) + ": field '" + f.name +
                                      "' value '" + std::string(p, tokenEnd) + "' is not a number");
        p = tokenEnd;
        ++parsed;
      }
    }
    while (p < lineEnd && isSpace(*p)) ++p;
    if (p != lineEnd)
      throw FormatError(file, "ascii data line " + std::to_string(line) + " has more than " +
                                  std::to_string(valuesPerPoint) + " values");
    p = lineEnd + 1;
  }
  return records;
}

void appendPcdAsciiRows(const PcdHeader& header, const std::uint8_t* records, std::string& out) {
  for (std::uint64_t i = 0; i < header.points; ++i) {
    const std::uint8_t* record = records + i * header.pointBytes;
    bool first = true;
    for (const auto& f : header.fields) {
      const std::size_t elem = scalarSize(f.type);
      for (std::uint32_t c = 0; c < f.count; ++c) {
        if (!first) out.push_back(' ');
        first = false;
        appendValue(f.type, record + f.offset + c * elem, out);
      }
    }
    out.push_back('\n');
  }
}

}  // namespace s4d
