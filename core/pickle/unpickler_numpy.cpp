// The REDUCE / BUILD half of the unpickler: numpy arrays, dtypes and scalars, and the few
// builtins Python uses for bytes in old protocols.

#include <cstring>

#include "core/pickle/unpickler.h"
#include "core/pickle/utf8.h"

namespace s4d::py::detail {

Callable resolveGlobal(const std::string& module, const std::string& name) {
  const bool multiarray = module == "numpy.core.multiarray" || module == "numpy._core.multiarray";
  const bool numeric = module == "numpy.core.numeric" || module == "numpy._core.numeric";
  const bool builtins = module == "builtins" || module == "__builtin__";
  if (multiarray && name == "_reconstruct") return Callable::Reconstruct;
  if ((module == "numpy" || multiarray) && name == "ndarray") return Callable::NdArray;
  if ((module == "numpy" || multiarray) && name == "dtype") return Callable::DTypeCtor;
  if (multiarray && name == "scalar") return Callable::Scalar;
  if (numeric && name == "_frombuffer") return Callable::FromBuffer;
  if (module == "_codecs" && name == "encode") return Callable::CodecsEncode;
  if (module == "collections" && name == "OrderedDict") return Callable::OrderedDict;
  if (builtins && name == "bytearray") return Callable::ByteArray;
  if (builtins && name == "bytes") return Callable::Bytes;
  return Callable::None;
}

std::vector<Item> Unpickler::tupleItems(Item args, const char* what) {
  if (args.tag == Item::Tag::RawTuple) return std::move(*args.tuple);
  if (args.tag == Item::Tag::Value && args.value.isTuple()) {
    std::vector<Item> items;
    for (const Value& v : args.value.asList()) items.push_back(Item::of(v));
    return items;
  }
  fail(std::string(what) + " must be a tuple");
}

// The bytes of a bytes/bytearray item, or of a str holding Latin-1 code points (what
// Python 2 pickles hold, read as encoding='latin1').
std::string Unpickler::bytesOf(Item& it, const char* what) {
  if (it.tag == Item::Tag::RawBytes) return std::string(rawView(it));
  if (it.tag == Item::Tag::Value && it.value.isBytes()) return it.value.asBytes().data;
  if (it.tag == Item::Tag::Value && it.value.isStr()) {
    auto latin1 = utf8ToLatin1(it.value.asStr());
    if (!latin1) fail(std::string(what) + " is a str with characters above U+00FF");
    return *latin1;
  }
  fail(std::string(what) + " must be bytes");
}

std::vector<std::int64_t> Unpickler::shapeOf(Item& it) {
  if (it.tag != Item::Tag::Value || !it.value.isTuple())
    fail("array shape must be a tuple of ints");
  std::vector<std::int64_t> shape;
  for (const Value& d : it.value.asList()) {
    if (!d.isInt() || d.asInt() < 0) fail("array shape must be a tuple of non-negative ints");
    shape.push_back(d.asInt());
  }
  if (shape.size() > 64) fail("array has more than 64 dimensions");
  return shape;
}

std::size_t Unpickler::elementCount(const std::vector<std::int64_t>& shape, std::size_t itemBytes) {
  std::uint64_t count = 1;
  bool zero = false;
  for (const auto d : shape) {
    if (d == 0)
      zero = true;
    else if (!zero && count > limits::kMaxArrayBytes / static_cast<std::uint64_t>(d))
      fail("array shape " + shapeToString(shape) + " is too large");
    else if (!zero)
      count *= static_cast<std::uint64_t>(d);
  }
  if (zero) return 0;
  limits::checkAllocation(file_, count, itemBytes,
                          ("array at byte " + std::to_string(opStart_)).c_str());
  return static_cast<std::size_t>(count);
}

void Unpickler::reduce() {
  Item argsItem = pop();
  Item callable = pop();
  if (callable.tag != Item::Tag::Global) fail("REDUCE of something not callable");
  std::vector<Item> args = tupleItems(std::move(argsItem), "REDUCE arguments");
  const auto expect = [&](std::size_t n, const char* what) {
    if (args.size() != n)
      fail(std::string(what) + " takes " + std::to_string(n) + " arguments, got " +
           std::to_string(args.size()));
  };
  switch (callable.callable) {
    case Callable::Reconstruct: {
      expect(3, "numpy _reconstruct");
      if (args[0].tag != Item::Tag::Global || args[0].callable != Callable::NdArray)
        fail("numpy _reconstruct of a class other than numpy.ndarray");
      Array empty;
      empty.dtype = DType::Int8;  // what _reconstruct(ndarray, (0,), b'b') returns
      empty.shape = {0};
      countObject();
      return pushValue(Value(std::move(empty)));
    }
    case Callable::DTypeCtor: {
      if (args.empty() || args.size() > 3) fail("numpy.dtype takes 1 to 3 arguments");
      if (args[0].tag != Item::Tag::Value || !args[0].value.isStr())
        fail("numpy.dtype of a non-string");
      const std::string& name = args[0].value.asStr();
      const auto dtype = parseDType(name);
      if (!dtype) fail("numpy dtype '" + name + "' is not supported");
      Item d;
      d.tag = Item::Tag::DType;
      d.dtype = std::make_shared<DTypeObject>();
      d.dtype->dtype = *dtype;
      d.dtype->bigEndian = name[0] == '>';
      return push(std::move(d));
    }
    case Callable::Scalar:
      return pushValue(reduceScalar(args));
    case Callable::FromBuffer:
      return pushValue(reduceFromBuffer(args));
    case Callable::CodecsEncode: {
      expect(2, "_codecs.encode");
      if (args[0].tag != Item::Tag::Value || !args[0].value.isStr() ||
          args[1].tag != Item::Tag::Value || !args[1].value.isStr())
        fail("_codecs.encode needs (str, str)");
      const std::string& enc = args[1].value.asStr();
      if (enc != "latin1" && enc != "latin-1" && enc != "iso-8859-1")
        fail("_codecs.encode with encoding '" + enc + "' is not supported");
      countObject();
      return pushValue(Value::bytes(bytesOf(args[0], "_codecs.encode argument")));
    }
    case Callable::OrderedDict:
      if (!args.empty()) fail("OrderedDict() with arguments is not supported");
      return pushOrderedDict();
    case Callable::ByteArray:
      return pushValue(reduceByteArray(args));
    case Callable::Bytes:
      if (!args.empty()) fail("bytes() with arguments is not supported");
      countObject();
      return pushValue(Value::bytes(""));
    case Callable::NdArray:
    case Callable::None:
      break;
  }
  fail("calling this global is not supported");
}

const DTypeObject& Unpickler::dtypeArg(Item& it, const char* what) {
  if (it.tag != Item::Tag::DType) fail(std::string(what) + " must be a numpy.dtype");
  return *it.dtype;
}

Value Unpickler::reduceScalar(std::vector<Item>& args) {
  if (args.size() != 2) fail("numpy scalar() takes 2 arguments");
  const DTypeObject& d = dtypeArg(args[0], "numpy scalar() dtype");
  if (d.dtype == DType::Object) fail("numpy object scalars are not supported");
  std::string raw = bytesOf(args[1], "numpy scalar data");
  if (raw.size() != itemSize(d.dtype))
    fail("numpy scalar of dtype " + std::string(dtypeName(d.dtype)) + " has " +
         std::to_string(raw.size()) + " bytes");
  Array a;
  a.dtype = d.dtype;
  a.bigEndian = d.bigEndian;
  a.data.assign(raw.begin(), raw.end());
  countObject();
  return Value::numpyScalar(std::move(a));
}

Value Unpickler::reduceFromBuffer(std::vector<Item>& args) {
  if (args.size() != 4) fail("numpy _frombuffer takes 4 arguments");
  const DTypeObject& d = dtypeArg(args[1], "numpy _frombuffer dtype");
  if (d.dtype == DType::Object) fail("numpy _frombuffer with dtype object");
  Array a;
  a.dtype = d.dtype;
  a.bigEndian = d.bigEndian;
  a.shape = shapeOf(args[2]);
  if (args[3].tag != Item::Tag::Value || !args[3].value.isStr() ||
      (args[3].value.asStr() != "C" && args[3].value.asStr() != "F"))
    fail("numpy _frombuffer order must be 'C' or 'F'");
  a.fortranOrder = args[3].value.asStr() == "F" && a.shape.size() > 1;
  const std::size_t count = elementCount(a.shape, itemSize(a.dtype));
  Item& buffer = args[0];
  if (buffer.tag == Item::Tag::RawBytes) {
    if (buffer.length != count * itemSize(a.dtype))
      fail("numpy buffer of " + std::to_string(buffer.length) + " bytes for shape " +
           a.shapeString() + " of " + std::string(dtypeName(a.dtype)));
    const auto* p = in_.data() + buffer.offset;
    a.data.assign(p, p + buffer.length);
  } else {
    const std::string raw = bytesOf(buffer, "numpy _frombuffer buffer");
    if (raw.size() != count * itemSize(a.dtype))
      fail("numpy buffer of " + std::to_string(raw.size()) + " bytes for shape " + a.shapeString());
    a.data.assign(raw.begin(), raw.end());
  }
  countObject();
  return Value(std::move(a));
}

Value Unpickler::reduceByteArray(std::vector<Item>& args) {
  countObject();
  if (args.empty()) return Value::bytes("", true);
  if (args.size() == 1) return Value::bytes(bytesOf(args[0], "bytearray argument"), true);
  if (args.size() == 2 && args[1].tag == Item::Tag::Value && args[1].value.isStr())
    return Value::bytes(bytesOf(args[0], "bytearray argument"), true);
  fail("bytearray() with these arguments is not supported");
}

void Unpickler::build() {
  Item state = pop();
  Item& target = top();
  if (target.tag == Item::Tag::DType) return buildDType(*target.dtype, std::move(state));
  if (target.tag == Item::Tag::Value && target.value.isArray())
    return buildArray(*ValueAccess::sharedArray(target.value), std::move(state));
  fail("BUILD (__setstate__) is only supported for numpy arrays and dtypes");
}

// numpy dtype state: (version, byteorder, subarray, names, fields, elsize, alignment,
// flags[, metadata]).
void Unpickler::buildDType(DTypeObject& dtype, Item state) {
  std::vector<Item> s = tupleItems(std::move(state), "numpy dtype state");
  if (s.size() < 8 || s.size() > 9)
    fail("numpy dtype state has " + std::to_string(s.size()) + " entries");
  for (auto& item : s)
    if (item.tag != Item::Tag::Value) fail("numpy dtype state holds numpy internals");
  if (!s[1].value.isStr()) fail("numpy dtype byte order must be a str");
  const std::string& order = s[1].value.asStr();
  if (order != "<" && order != ">" && order != "|" && order != "=")
    fail("numpy dtype byte order '" + order + "'");
  if (!s[2].value.isNone() || !s[3].value.isNone() || !s[4].value.isNone())
    fail("structured or sub-array numpy dtypes are not supported");
  dtype.bigEndian = order == ">";
}

// numpy array state: (version, shape, dtype, is_fortran, rawdata); version 0 lacks the
// version. Object arrays carry a list of their elements instead of bytes.
void Unpickler::buildArray(Array& array, Item state) {
  std::vector<Item> s = tupleItems(std::move(state), "numpy array state");
  if (s.size() == 5) s.erase(s.begin());
  if (s.size() != 4) fail("numpy array state has " + std::to_string(s.size()) + " entries");
  const DTypeObject& d = dtypeArg(s[1], "numpy array state dtype");
  array.dtype = d.dtype;
  array.bigEndian = d.bigEndian;
  array.shape = shapeOf(s[0]);
  if (s[2].tag != Item::Tag::Value || !(s[2].value.isBool() || s[2].value.isInt()))
    fail("numpy is_fortran flag must be a bool");
  array.fortranOrder = s[2].value.toInt() != 0 && array.shape.size() > 1;
  const std::size_t count = elementCount(array.shape, itemSize(array.dtype));
  array.data.clear();
  array.objects.clear();
  Item& raw = s[3];
  if (array.dtype == DType::Object) {
    if (raw.tag != Item::Tag::Value || !raw.value.isList())
      fail("numpy object array data must be a list");
    if (raw.value.asList().size() != count)
      fail("numpy object array of shape " + array.shapeString() + " holds " +
           std::to_string(raw.value.asList().size()) + " objects");
    array.objects = raw.value.asList();
    objectArrays_.push_back(ValueAccess::sharedArray(top().value));
    return;
  }
  const std::size_t want = count * itemSize(array.dtype);
  if (raw.tag == Item::Tag::RawBytes) {
    if (raw.length != want)
      fail("numpy array data has " + std::to_string(raw.length) + " bytes, shape " +
           array.shapeString() + " of " + std::string(dtypeName(array.dtype)) + " needs " +
           std::to_string(want));
    const auto* p = in_.data() + raw.offset;
    array.data.assign(p, p + raw.length);
    return;
  }
  const std::string bytes = bytesOf(raw, "numpy array data");
  if (bytes.size() != want)
    fail("numpy array data has " + std::to_string(bytes.size()) + " bytes, shape " +
         array.shapeString() + " needs " + std::to_string(want));
  array.data.assign(bytes.begin(), bytes.end());
}

}  // namespace s4d::py::detail
