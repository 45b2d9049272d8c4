#pragma once
// Python pickle opcodes (Lib/pickletools.py) used by the reader and the writer.

#include <cstdint>
#include <string_view>

namespace s4d::py::op {

inline constexpr std::uint8_t kMark = '(', kStop = '.', kPop = '0', kPopMark = '1', kDup = '2';
inline constexpr std::uint8_t kBinInt = 'J', kBinInt1 = 'K', kBinInt2 = 'M', kNone = 'N';
inline constexpr std::uint8_t kReduce = 'R', kBinString = 'T', kShortBinString = 'U';
inline constexpr std::uint8_t kBinUnicode = 'X', kAppend = 'a', kBuild = 'b', kGlobal = 'c';
inline constexpr std::uint8_t kDict = 'd', kEmptyDict = '}', kAppends = 'e', kGet = 'g';
inline constexpr std::uint8_t kBinGet = 'h', kLongBinGet = 'j', kList = 'l', kEmptyList = ']';
inline constexpr std::uint8_t kPut = 'p', kBinPut = 'q', kLongBinPut = 'r', kSetItem = 's';
inline constexpr std::uint8_t kTuple = 't', kEmptyTuple = ')', kSetItems = 'u', kBinFloat = 'G';
// Protocol 2
inline constexpr std::uint8_t kProto = 0x80, kNewObj = 0x81, kTuple1 = 0x85, kTuple2 = 0x86;
inline constexpr std::uint8_t kTuple3 = 0x87, kNewTrue = 0x88, kNewFalse = 0x89;
inline constexpr std::uint8_t kLong1 = 0x8a, kLong4 = 0x8b;
// Protocol 3
inline constexpr std::uint8_t kBinBytes = 'B', kShortBinBytes = 'C';
// Protocol 4
inline constexpr std::uint8_t kShortBinUnicode = 0x8c, kBinUnicode8 = 0x8d, kBinBytes8 = 0x8e;
inline constexpr std::uint8_t kStackGlobal = 0x93, kMemoize = 0x94, kFrame = 0x95;
// Protocol 5
inline constexpr std::uint8_t kByteArray8 = 0x96, kNextBuffer = 0x97, kReadonlyBuffer = 0x98;

// pickletools' name of an opcode ("BINUNICODE"), or "" when unknown.
std::string_view name(std::uint8_t code);

}  // namespace s4d::py::op
