#include "core/base/json_text.h"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace s4d {
namespace {

// Length of the valid UTF-8 sequence at s[i], 0 when the byte there starts none.
std::size_t utf8Length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned lowest = 0;
  if (c >= 0xC2 && c <= 0xDF)
    n = 2, lowest = 0x80;
  else if (c >= 0xE0 && c <= 0xEF)
    n = 3, lowest = 0x800;
  else if (c >= 0xF0 && c <= 0xF4)
    n = 4, lowest = 0x10000;
  else
    return 0;
  if (i + n > s.size()) return 0;
  unsigned code = c & (0xFF >> (n + 1));
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (b(i + k) & 0x3F);
  }
  if (code < lowest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

nlohmann::json escaped(const nlohmann::json& v) {
  if (v.is_string()) return escapeInvalidUtf8(v.get_ref<const std::string&>());
  if (v.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : v) out.push_back(escaped(e));
    return out;
  }
  if (v.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = v.begin(); it != v.end(); ++it) out[escapeInvalidUtf8(it.key())] = escaped(*it);
    return out;
  }
  return v;
}

}  // namespace

std::string escapeInvalidUtf8(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8Length(text, i);
    if (n) {
      out.append(text, i, n);
      i += n;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(text[i]));
    out += hex;
    ++i;
  }
  return out;
}

std::string jsonText(const nlohmann::json& value, int indent) {
  try {
    return value.dump(indent);
  } catch (const nlohmann::json::type_error& e) {
    if (e.id != 316) throw;  // 316: a string is not UTF-8
    return escaped(value).dump(indent);
  }
}

}  // namespace s4d
