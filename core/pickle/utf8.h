#pragma once
// UTF-8 checks and Latin-1 conversions for pickle strings (Python decodes BINUNICODE with
// 'surrogatepass', so encoded surrogates are accepted).

#include <optional>
#include <string>
#include <string_view>

namespace s4d::py {

bool isValidUtf8(std::string_view text);
// Each byte becomes one code point (Python's bytes.decode('latin1')).
std::string latin1ToUtf8(std::string_view bytes);
// Inverse of latin1ToUtf8; nothing when a code point is above U+00FF or the text is not UTF-8.
std::optional<std::string> utf8ToLatin1(std::string_view text);

}  // namespace s4d::py
