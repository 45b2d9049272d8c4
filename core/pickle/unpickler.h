#pragma once
// Internal to core/pickle: the pickle virtual machine behind loadPickle(). Split over
// unpickler.cpp (opcodes, stack, memo) and unpickler_numpy.cpp (numpy reconstruction).

#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/pickle/array.h"
#include "core/pickle/dict.h"
#include "core/pickle/opcodes.h"
#include "core/pickle/pickle_reader.h"

namespace s4d::py::detail {

// The whitelisted globals a pickle may name.
enum class Callable : std::uint8_t {
  None,
  Reconstruct,   // numpy.core.multiarray._reconstruct
  NdArray,       // numpy.ndarray
  DTypeCtor,     // numpy.dtype
  Scalar,        // numpy.core.multiarray.scalar
  FromBuffer,    // numpy.core.numeric._frombuffer (protocol 5)
  CodecsEncode,  // _codecs.encode (bytes in protocol 2)
  OrderedDict,
  ByteArray,
  Bytes,
};
Callable resolveGlobal(const std::string& module, const std::string& name);

// Reverses the bytes of an integer (std::byteswap is C++23).
template <typename T>
T reverseBytes(T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  std::memcpy(&v, b, sizeof(T));
  return v;
}

struct DTypeObject {
  DType dtype = DType::Float64;
  bool bigEndian = false;
};

// One entry of the pickle stack. Most are Values; the others exist only while numpy
// objects are being rebuilt and never reach the result.
struct Item {
  enum class Tag : std::uint8_t { Value, RawBytes, Global, DType, RawTuple };
  Tag tag = Tag::Value;
  Callable callable = Callable::None;
  bool byteArray = false;
  std::size_t depth = 0;               // RawTuple nesting
  std::size_t offset = 0, length = 0;  // RawBytes: a span of the input, copied only when used
  Value value;
  std::shared_ptr<DTypeObject> dtype;
  std::shared_ptr<std::vector<Item>> tuple;

  static Item of(Value v) {
    Item it;
    it.value = std::move(v);
    return it;
  }
};

class Unpickler {
 public:
  Unpickler(std::span<const std::uint8_t> bytes, const std::string& file,
            const PickleReadOptions& options)
      : in_(bytes), file_(file), options_(options) {}

  ~Unpickler() { releaseAll(); }

  Value run();

 private:
  // ---- errors and input ---------------------------------------------------------------
  [[noreturn]] void fail(const std::string& problem) const {
    const std::string_view name = op::name(opcode_);
    throw FormatError(file_, "byte " + std::to_string(opStart_) +
                                 (name.empty() ? "" : " (" + std::string(name) + ")") + ": " +
                                 problem);
  }
  std::size_t remaining() const { return in_.size() - pos_; }
  void need(std::uint64_t n) const {
    if (n > remaining())
      fail("truncated: needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) +
           " left in the file");
  }
  // Refuses a length field that cannot be satisfied by the rest of the file.
  std::size_t checkedLength(std::uint64_t n) const {
    limits::checkAllocation(file_, n, 1,
                            ("length field at byte " + std::to_string(opStart_)).c_str(),
                            remaining() == 0 ? 1 : remaining());
    need(n);
    return static_cast<std::size_t>(n);
  }
  template <typename T>
  T readLE() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) v = reverseBytes(v);
    pos_ += sizeof(T);
    return v;
  }
  std::string_view readSpan(std::size_t n) {
    need(n);
    std::string_view s(reinterpret_cast<const char*>(in_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::string readLine() {
    const std::size_t kMaxLine = 1024;  // GLOBAL names and text memo keys are short
    for (std::size_t i = pos_; i < in_.size() && i - pos_ < kMaxLine; ++i) {
      if (in_[i] == '\n') {
        std::string line(reinterpret_cast<const char*>(in_.data() + pos_), i - pos_);
        pos_ = i + 1;
        return line;
      }
    }
    fail("missing end of line");
  }
  std::uint64_t parseDecimal(const std::string& text) const {
    if (text.empty() || text.size() > 18) fail("bad memo key '" + text + "'");
    std::uint64_t v = 0;
    for (const char c : text) {
      if (c < '0' || c > '9') fail("bad memo key '" + text + "'");
      v = v * 10 + static_cast<std::uint64_t>(c - '0');
    }
    return v;
  }

  // ---- object accounting and cycle safety -----------------------------------------------
  void countObject() {
    if (++objects_ > options_.maxObjects)
      fail("more than " + std::to_string(options_.maxObjects) + " objects");
  }
  Value newList(Kind kind, List items) {
    countObject();
    auto p = std::make_shared<List>(std::move(items));
    lists_.push_back(p);
    return ValueAccess::fromShared(kind, std::move(p));
  }
  Value newDict() {
    countObject();
    auto p = std::make_shared<Dict>();
    dicts_.push_back(p);
    return ValueAccess::fromShared(p);
  }
  // Empties every container built so far, so that neither cycles nor deep chains are left
  // to recursive destructors.
  void releaseAll() {
    for (auto& l : lists_) l->clear();
    for (auto& d : dicts_) d->clear();
    for (auto& a : objectArrays_) a->objects.clear();
    lists_.clear();
    dicts_.clear();
    objectArrays_.clear();
  }
  void finish(const Value& root);

  // ---- stack ----------------------------------------------------------------------------
  std::size_t base() const { return marks_.empty() ? 0 : marks_.back(); }
  Item pop() {
    if (stack_.size() <= base()) fail("stack underflow");
    Item it = std::move(stack_.back());
    stack_.pop_back();
    return it;
  }
  Item& top() {
    if (stack_.size() <= base()) fail("stack underflow");
    return stack_.back();
  }
  std::size_t popMark() {
    if (marks_.empty()) fail("no MARK on the stack");
    const std::size_t m = marks_.back();
    marks_.pop_back();
    return m;
  }
  void push(Item it) { stack_.push_back(std::move(it)); }
  void pushValue(Value v) { push(Item::of(std::move(v))); }

  Value materialize(Item it);
  std::string_view rawView(const Item& it) const {
    return {reinterpret_cast<const char*>(in_.data() + it.offset), it.length};
  }
  // Builds a tuple from stack items [from, end): a Value when it holds only values.
  Item makeTuple(std::size_t from);
  void tupleOf(std::size_t n) {
    if (stack_.size() < base() + n) fail("stack underflow");
    push(makeTuple(stack_.size() - n));
  }

  Value loop();
  void dispatch(std::uint8_t code);
  void reduce();
  void build();
  void appendItems(std::size_t from, Item& target);
  void setItems(std::size_t from, Item& target);
  void pushString(std::size_t n);
  void pushOrderedDict();
  void pushLatin1(std::size_t n);
  void pushRawBytes(std::size_t n, bool byteArray);
  void pushLong(std::size_t n);

  // numpy reconstruction (unpickler_numpy.cpp)
  std::vector<Item> tupleItems(Item args, const char* what);
  Value reduceScalar(std::vector<Item>& args);
  Value reduceFromBuffer(std::vector<Item>& args);
  Value reduceByteArray(std::vector<Item>& args);
  void buildArray(Array& array, Item state);
  void buildDType(DTypeObject& dtype, Item state);
  std::string bytesOf(Item& it, const char* what);
  const DTypeObject& dtypeArg(Item& it, const char* what);
  std::vector<std::int64_t> shapeOf(Item& it);
  std::size_t elementCount(const std::vector<std::int64_t>& shape, std::size_t itemBytes);

  std::span<const std::uint8_t> in_;
  const std::string& file_;
  PickleReadOptions options_;
  std::size_t pos_ = 0;
  std::size_t opStart_ = 0;
  std::uint8_t opcode_ = 0;
  std::size_t objects_ = 0;
  std::vector<Item> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint64_t, Item> memo_;
  std::vector<std::shared_ptr<List>> lists_;
  std::vector<std::shared_ptr<Dict>> dicts_;
  std::vector<std::shared_ptr<Array>> objectArrays_;
  bool stopped_ = false;
};

}  // namespace s4d::py::detail
