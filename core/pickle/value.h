#pragma once
// A Python value as the SLOPER4D pickles hold them: None, bool, int, float, str, bytes,
// list, tuple, dict and numpy arrays / scalars.
//
// Values have value semantics: copies are cheap because containers, bytes and arrays are
// shared, and a shared payload is copied only when one copy is changed (copy on write).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/base/error.h"

namespace s4d::py {

class Value;
class Dict;
struct Array;
using List = std::vector<Value>;

enum class Kind : std::uint8_t {
  None,
  Bool,
  Int,
  Float,
  Str,
  Bytes,  // bytes or bytearray
  List,
  Tuple,
  Dict,
  Array,   // numpy.ndarray
  Scalar,  // numpy scalar (np.float64(1.5), np.int64(3)): an Array of shape ()
};
std::string_view kindName(Kind kind);

// A Value used as the wrong kind (a programming error, or unchecked input: file readers
// turn such problems into FormatError through View).
class TypeMismatch : public Error {
 public:
  using Error::Error;
};

struct BytesData {
  std::string data;
  bool isByteArray = false;  // Python bytearray rather than bytes
};

class Value {
 public:
  Value() = default;  // None
  Value(std::nullptr_t) {}
  Value(bool b) : kind_(Kind::Bool), storage_(b) {}
  template <typename T,
            std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Value(T i) : kind_(Kind::Int), storage_(static_cast<std::int64_t>(i)) {}
  Value(double f) : kind_(Kind::Float), storage_(f) {}
  Value(std::string s) : kind_(Kind::Str), storage_(std::move(s)) {}
  Value(const char* s) : Value(std::string(s)) {}
  Value(std::string_view s) : Value(std::string(s)) {}
  Value(Dict dict);
  Value(Array array);  // Kind::Array

  static Value bytes(std::string data, bool isByteArray = false);
  static Value list(List items = {});
  static Value tuple(List items = {});
  static Value numpyScalar(Array array);  // array.shape must be empty and one element

  Kind kind() const { return kind_; }
  bool isNone() const { return kind_ == Kind::None; }
  bool isBool() const { return kind_ == Kind::Bool; }
  bool isInt() const { return kind_ == Kind::Int; }
  bool isFloat() const { return kind_ == Kind::Float; }
  bool isStr() const { return kind_ == Kind::Str; }
  bool isBytes() const { return kind_ == Kind::Bytes; }
  bool isList() const { return kind_ == Kind::List; }
  bool isTuple() const { return kind_ == Kind::Tuple; }
  bool isSequence() const { return isList() || isTuple(); }
  bool isDict() const { return kind_ == Kind::Dict; }
  bool isArray() const { return kind_ == Kind::Array; }
  bool isScalar() const { return kind_ == Kind::Scalar; }
  // bool, int, float, or a numeric numpy scalar.
  bool isNumber() const;

  // Strict accessors: throw TypeMismatch for another kind.
  bool asBool() const;
  std::int64_t asInt() const;
  double asFloat() const;
  const std::string& asStr() const;
  const BytesData& asBytes() const;
  const List& asList() const;  // list or tuple
  const Dict& asDict() const;
  const Array& asArray() const;  // array or numpy scalar

  // Lenient numeric conversions of any number (bool, int, float, numpy scalar).
  double toDouble() const;
  std::int64_t toInt() const;  // floats only when integral

  // Mutable access; copies a shared payload first.
  List& mutableList();
  Dict& mutableDict();
  Array& mutableArray();

  // Deep equality: same kinds, same contents; arrays equal in dtype, byte order, memory
  // order, shape and bytes. Floats compare by value (NaN != NaN, as in Python).
  bool operator==(const Value& other) const;
  bool operator!=(const Value& other) const { return !(*this == other); }

  // Python's rules for dict keys: numbers equal across bool/int/float hash alike.
  bool isHashable() const;
  std::size_t hash() const;  // throws TypeMismatch when not hashable
  bool keyEquals(const Value& other) const;

  // Short human-readable form for messages and tests: "{'a': [1, 2]}", "array(f8, (3,4))".
  std::string repr(std::size_t maxLength = 200) const;

 private:
  friend struct ValueAccess;
  using Storage = std::variant<std::monostate, bool, std::int64_t, double, std::string,
                               std::shared_ptr<BytesData>, std::shared_ptr<List>,
                               std::shared_ptr<Dict>, std::shared_ptr<Array>>;
  Kind kind_ = Kind::None;
  Storage storage_;
};

// Shared-payload access for the pickle reader, which needs Python's reference semantics
// while it builds a value. Not for general use.
struct ValueAccess {
  static std::shared_ptr<List> sharedList(const Value& v);
  static std::shared_ptr<Dict> sharedDict(const Value& v);
  static std::shared_ptr<Array> sharedArray(const Value& v);
  static const void* payload(const Value& v);  // nullptr for inline kinds
  static Value fromShared(Kind kind, std::shared_ptr<List> items);
  static Value fromShared(std::shared_ptr<Dict> dict);
  static Value fromShared(Kind kind, std::shared_ptr<Array> array);
  static Value fromShared(std::shared_ptr<BytesData> bytes);
};

}  // namespace s4d::py
