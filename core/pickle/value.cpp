#include "core/pickle/value.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "core/pickle/array.h"
#include "core/pickle/dict.h"

namespace s4d::py {
namespace {

[[noreturn]] void mismatch(const char* wanted, Kind got) {
  throw TypeMismatch(std::string("expected ") + wanted + ", got " + std::string(kindName(got)));
}

// Detaches a shared payload so the caller may change it without touching other copies.
template <typename T>
T& unshare(std::shared_ptr<T>& p) {
  if (p.use_count() > 1) p = std::make_shared<T>(*p);
  return *p;
}

bool scalarIsIntegral(const Array& a) {
  return isInteger(a.dtype) || a.dtype == DType::Bool;
}

std::size_t combineHash(std::size_t seed, std::size_t h) {
  return seed ^ (h + 0x9e3779b97f4a7c15ull + (seed << 6) + (seed >> 2));
}

std::size_t numberHash(const Value& v) {
  if (v.isBool() || v.isInt() || (v.isScalar() && scalarIsIntegral(v.asArray())))
    return std::hash<std::int64_t>{}(v.toInt());
  const double d = v.toDouble();
  if (std::isfinite(d) && d == std::trunc(d) && std::fabs(d) < 9.2e18)
    return std::hash<std::int64_t>{}(static_cast<std::int64_t>(d));
  return std::hash<double>{}(d);
}

bool numbersEqual(const Value& a, const Value& b) {
  const bool aInt = a.isBool() || a.isInt() || (a.isScalar() && scalarIsIntegral(a.asArray()));
  const bool bInt = b.isBool() || b.isInt() || (b.isScalar() && scalarIsIntegral(b.asArray()));
  if (aInt && bInt) return a.toInt() == b.toInt();
  return static_cast<long double>(a.toDouble()) == static_cast<long double>(b.toDouble());
}

void appendRepr(const Value& v, std::string& out, std::size_t maxLength) {
  if (out.size() > maxLength) return;
  switch (v.kind()) {
    case Kind::None:
      out += "None";
      return;
    case Kind::Bool:
      out += v.asBool() ? "True" : "False";
      return;
    case Kind::Int:
      out += std::to_string(v.asInt());
      return;
    case Kind::Float: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v.asFloat());
      out += buf;
      return;
    }
    case Kind::Str:
      out += "'" + v.asStr() + "'";
      return;
    case Kind::Bytes:
      out += v.asBytes().isByteArray ? "bytearray(" : "bytes(";
      out += std::to_string(v.asBytes().data.size()) + ")";
      return;
    case Kind::List:
    case Kind::Tuple: {
      out += v.isList() ? "[" : "(";
      bool first = true;
      for (const auto& item : v.asList()) {
        if (!first) out += ", ";
        first = false;
        appendRepr(item, out, maxLength);
        if (out.size() > maxLength) return;
      }
      out += v.isList() ? "]" : ")";
      return;
    }
    case Kind::Dict: {
      out += "{";
      bool first = true;
      for (const auto& [key, value] : v.asDict()) {
        if (!first) out += ", ";
        first = false;
        appendRepr(key, out, maxLength);
        out += ": ";
        appendRepr(value, out, maxLength);
        if (out.size() > maxLength) return;
      }
      out += "}";
      return;
    }
    case Kind::Array:
      out += "array(" + std::string(dtypeName(v.asArray().dtype)) + ", " +
             v.asArray().shapeString() + ")";
      return;
    case Kind::Scalar: {
      const Array& a = v.asArray();
      out += std::string(dtypeName(a.dtype)) + "(";
      if (isNumeric(a.dtype)) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", a.toVector<double>().at(0));
        out += buf;
      }
      out += ")";
      return;
    }
  }
}

}  // namespace

std::string_view kindName(Kind kind) {
  switch (kind) {
    case Kind::None:
      return "None";
    case Kind::Bool:
      return "bool";
    case Kind::Int:
      return "int";
    case Kind::Float:
      return "float";
    case Kind::Str:
      return "str";
    case Kind::Bytes:
      return "bytes";
    case Kind::List:
      return "list";
    case Kind::Tuple:
      return "tuple";
    case Kind::Dict:
      return "dict";
    case Kind::Array:
      return "numpy array";
    case Kind::Scalar:
      return "numpy scalar";
  }
  return "?";
}

Value::Value(Dict dict) : kind_(Kind::Dict), storage_(std::make_shared<Dict>(std::move(dict))) {}
Value::Value(Array array)
    : kind_(Kind::Array), storage_(std::make_shared<Array>(std::move(array))) {}

Value Value::bytes(std::string data, bool isByteArray) {
  return ValueAccess::fromShared(
      std::make_shared<BytesData>(BytesData{std::move(data), isByteArray}));
}
Value Value::list(List items) {
  return ValueAccess::fromShared(Kind::List, std::make_shared<List>(std::move(items)));
}
Value Value::tuple(List items) {
  return ValueAccess::fromShared(Kind::Tuple, std::make_shared<List>(std::move(items)));
}
Value Value::numpyScalar(Array array) {
  if (!array.shape.empty())
    throw TypeMismatch("a numpy scalar has shape (), not " + array.shapeString());
  return ValueAccess::fromShared(Kind::Scalar, std::make_shared<Array>(std::move(array)));
}

bool Value::isNumber() const {
  if (isBool() || isInt() || isFloat()) return true;
  return isScalar() && isNumeric(asArray().dtype);
}

bool Value::asBool() const {
  if (kind_ != Kind::Bool) mismatch("bool", kind_);
  return std::get<bool>(storage_);
}
std::int64_t Value::asInt() const {
  if (kind_ != Kind::Int) mismatch("int", kind_);
  return std::get<std::int64_t>(storage_);
}
double Value::asFloat() const {
  if (kind_ != Kind::Float) mismatch("float", kind_);
  return std::get<double>(storage_);
}
const std::string& Value::asStr() const {
  if (kind_ != Kind::Str) mismatch("str", kind_);
  return std::get<std::string>(storage_);
}
const BytesData& Value::asBytes() const {
  if (kind_ != Kind::Bytes) mismatch("bytes", kind_);
  return *std::get<std::shared_ptr<BytesData>>(storage_);
}
const List& Value::asList() const {
  if (!isSequence()) mismatch("list", kind_);
  return *std::get<std::shared_ptr<List>>(storage_);
}
const Dict& Value::asDict() const {
  if (kind_ != Kind::Dict) mismatch("dict", kind_);
  return *std::get<std::shared_ptr<Dict>>(storage_);
}
const Array& Value::asArray() const {
  if (kind_ != Kind::Array && kind_ != Kind::Scalar) mismatch("numpy array", kind_);
  return *std::get<std::shared_ptr<Array>>(storage_);
}

double Value::toDouble() const {
  switch (kind_) {
    case Kind::Bool:
      return asBool() ? 1.0 : 0.0;
    case Kind::Int:
      return static_cast<double>(asInt());
    case Kind::Float:
      return asFloat();
    case Kind::Scalar:
      if (isNumeric(asArray().dtype)) return asArray().toVector<double>().at(0);
      break;
    default:
      break;
  }
  mismatch("a number", kind_);
}

std::int64_t Value::toInt() const {
  switch (kind_) {
    case Kind::Bool:
      return asBool() ? 1 : 0;
    case Kind::Int:
      return asInt();
    case Kind::Scalar:
      if (scalarIsIntegral(asArray())) return asArray().toVector<std::int64_t>().at(0);
      break;
    default:
      break;
  }
  if (isNumber()) {
    const double d = toDouble();
    if (std::isfinite(d) && d == std::trunc(d) && std::fabs(d) < 9.2e18)
      return static_cast<std::int64_t>(d);
    throw TypeMismatch("expected an integer, got " + repr());
  }
  mismatch("an integer", kind_);
}

List& Value::mutableList() {
  if (!isSequence()) mismatch("list", kind_);
  return unshare(std::get<std::shared_ptr<List>>(storage_));
}
Dict& Value::mutableDict() {
  if (kind_ != Kind::Dict) mismatch("dict", kind_);
  return unshare(std::get<std::shared_ptr<Dict>>(storage_));
}
Array& Value::mutableArray() {
  if (kind_ != Kind::Array && kind_ != Kind::Scalar) mismatch("numpy array", kind_);
  return unshare(std::get<std::shared_ptr<Array>>(storage_));
}

bool Value::operator==(const Value& other) const {
  if (kind_ != other.kind_) return false;
  if (ValueAccess::payload(*this) != nullptr &&
      ValueAccess::payload(*this) == ValueAccess::payload(other))
    return kind_ != Kind::Float;  // same shared payload
  switch (kind_) {
    case Kind::None:
      return true;
    case Kind::Bool:
      return asBool() == other.asBool();
    case Kind::Int:
      return asInt() == other.asInt();
    case Kind::Float:
      return asFloat() == other.asFloat();
    case Kind::Str:
      return asStr() == other.asStr();
    case Kind::Bytes:
      return asBytes().data == other.asBytes().data &&
             asBytes().isByteArray == other.asBytes().isByteArray;
    case Kind::List:
    case Kind::Tuple:
      return asList() == other.asList();
    case Kind::Dict:
      return asDict() == other.asDict();
    case Kind::Array:
    case Kind::Scalar:
      return asArray() == other.asArray();
  }
  return false;
}

bool Value::isHashable() const {
  switch (kind_) {
    case Kind::List:
    case Kind::Dict:
    case Kind::Array:
      return false;
    case Kind::Bytes:
      return !asBytes().isByteArray;
    case Kind::Scalar:
      return isNumeric(asArray().dtype);
    case Kind::Tuple:
      for (const auto& item : asList())
        if (!item.isHashable()) return false;
      return true;
    default:
      return true;
  }
}

std::size_t Value::hash() const {
  switch (kind_) {
    case Kind::None:
      return 0x5bd1e995u;
    case Kind::Str:
      return std::hash<std::string_view>{}(asStr());
    case Kind::Bytes:
      if (asBytes().isByteArray) break;
      return combineHash(0xb17e5, std::hash<std::string_view>{}(asBytes().data));
    case Kind::Tuple: {
      std::size_t h = 0x7e11e;
      for (const auto& item : asList()) h = combineHash(h, item.hash());
      return h;
    }
    case Kind::Bool:
    case Kind::Int:
    case Kind::Float:
      return numberHash(*this);
    case Kind::Scalar:
      if (isNumber()) return numberHash(*this);
      break;
    default:
      break;
  }
  throw TypeMismatch("unhashable dict key of type " + std::string(kindName(kind_)));
}

bool Value::keyEquals(const Value& other) const {
  if (isNumber() && other.isNumber()) return numbersEqual(*this, other);
  if (kind_ != other.kind_) return false;
  if (kind_ == Kind::Tuple) {
    const auto& a = asList();
    const auto& b = other.asList();
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!a[i].keyEquals(b[i])) return false;
    return true;
  }
  return *this == other;
}

std::string Value::repr(std::size_t maxLength) const {
  std::string out;
  appendRepr(*this, out, maxLength);
  if (out.size() > maxLength) {
    out.resize(maxLength);
    out += "...";
  }
  return out;
}

std::shared_ptr<List> ValueAccess::sharedList(const Value& v) {
  auto* p = std::get_if<std::shared_ptr<List>>(&v.storage_);
  return p ? *p : nullptr;
}
std::shared_ptr<Dict> ValueAccess::sharedDict(const Value& v) {
  auto* p = std::get_if<std::shared_ptr<Dict>>(&v.storage_);
  return p ? *p : nullptr;
}
std::shared_ptr<Array> ValueAccess::sharedArray(const Value& v) {
  auto* p = std::get_if<std::shared_ptr<Array>>(&v.storage_);
  return p ? *p : nullptr;
}
const void* ValueAccess::payload(const Value& v) {
  return std::visit(
      [](const auto& s) -> const void* {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, std::shared_ptr<BytesData>> ||
                      std::is_same_v<S, std::shared_ptr<List>> ||
                      std::is_same_v<S, std::shared_ptr<Dict>> ||
                      std::is_same_v<S, std::shared_ptr<Array>>)
          return s.get();
        else
          return nullptr;
      },
      v.storage_);
}
Value ValueAccess::fromShared(Kind kind, std::shared_ptr<List> items) {
  Value v;
  v.kind_ = kind;
  v.storage_ = std::move(items);
  return v;
}
Value ValueAccess::fromShared(std::shared_ptr<Dict> dict) {
  Value v;
  v.kind_ = Kind::Dict;
  v.storage_ = std::move(dict);
  return v;
}
Value ValueAccess::fromShared(Kind kind, std::shared_ptr<Array> array) {
  Value v;
  v.kind_ = kind;
  v.storage_ = std::move(array);
  return v;
}
Value ValueAccess::fromShared(std::shared_ptr<BytesData> bytes) {
  Value v;
  v.kind_ = Kind::Bytes;
  v.storage_ = std::move(bytes);
  return v;
}

}  // namespace s4d::py
