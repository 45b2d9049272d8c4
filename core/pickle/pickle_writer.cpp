#include "core/pickle/pickle_writer.h"

#include <bit>
#include <cstring>
#include <map>
#include <utility>

#include "core/base/file_util.h"
#include "core/pickle/array.h"
#include "core/pickle/dict.h"
#include "core/pickle/opcodes.h"
#include "core/pickle/utf8.h"

namespace s4d::py {
namespace {

constexpr std::size_t kFrameTarget = 64 * 1024;  // Python's _FRAME_SIZE_TARGET
constexpr std::size_t kBatch = 1000;             // Python's _BATCHSIZE for APPENDS/SETITEMS

class Pickler {
 public:
  explicit Pickler(const PickleWriteOptions& options) : options_(options) {
    if (options.protocol < 2 || options.protocol > 4)
      throw InvalidArgument("pickle protocol must be 2, 3 or 4, not " +
                            std::to_string(options.protocol));
  }

  std::string run(const Value& value) {
    out_ += static_cast<char>(op::kProto);
    out_ += static_cast<char>(options_.protocol);
    startFrame();
    save(value, 0);
    out_ += static_cast<char>(op::kStop);
    endFrame();
    return std::move(out_);
  }

 private:
  bool framed() const { return options_.protocol >= 4; }
  void startFrame() {
    if (!framed()) return;
    frameStart_ = out_.size();
    out_.append(9, '\0');  // FRAME + 8-byte length, filled in by endFrame()
  }
  void endFrame() {
    if (!framed()) return;
    const std::uint64_t n = out_.size() - frameStart_ - 9;
    if (n == 0) {
      out_.resize(frameStart_);
      return;
    }
    out_[frameStart_] = static_cast<char>(op::kFrame);
    for (int i = 0; i < 8; ++i)
      out_[frameStart_ + 1 + i] = static_cast<char>((n >> (8 * i)) & 0xff);
  }
  void maybeCommitFrame() {
    if (framed() && out_.size() - frameStart_ >= kFrameTarget) {
      endFrame();
      startFrame();
    }
  }

  void byte(std::uint8_t b) { out_ += static_cast<char>(b); }
  template <typename T>
  void little(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      out_ += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff);
  }

  void saveInt(std::int64_t v) {
    if (v >= 0 && v <= 0xff) {
      byte(op::kBinInt1);
      byte(static_cast<std::uint8_t>(v));
    } else if (v >= 0 && v <= 0xffff) {
      byte(op::kBinInt2);
      little(static_cast<std::uint16_t>(v));
    } else if (v >= INT32_MIN && v <= INT32_MAX) {
      byte(op::kBinInt);
      little(static_cast<std::uint32_t>(static_cast<std::int32_t>(v)));
    } else {
      // Shortest two's complement, as Python's encode_long.
      std::uint8_t bytes[8];
      for (int i = 0; i < 8; ++i)
        bytes[i] = static_cast<std::uint8_t>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff);
      int n = 8;
      while (n > 1) {
        const bool topFill = v < 0 ? bytes[n - 1] == 0xff : bytes[n - 1] == 0x00;
        const bool signOk = v < 0 ? (bytes[n - 2] & 0x80) != 0 : (bytes[n - 2] & 0x80) == 0;
        if (!(topFill && signOk)) break;
        --n;
      }
      byte(op::kLong1);
      byte(static_cast<std::uint8_t>(n));
      out_.append(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(n));
    }
  }
  void saveFloat(double d) {
    byte(op::kBinFloat);
    const auto bits = std::bit_cast<std::uint64_t>(d);
    for (int i = 7; i >= 0; --i) out_ += static_cast<char>((bits >> (8 * i)) & 0xff);
  }
  void saveStr(std::string_view s) {
    if (!isValidUtf8(s)) throw InvalidArgument("pickle: str value is not valid UTF-8");
    if (framed() && s.size() < 256) {
      byte(op::kShortBinUnicode);
      byte(static_cast<std::uint8_t>(s.size()));
    } else if (s.size() <= 0xffffffffu) {
      byte(op::kBinUnicode);
      little(static_cast<std::uint32_t>(s.size()));
    } else if (framed()) {
      byte(op::kBinUnicode8);
      little(static_cast<std::uint64_t>(s.size()));
    } else {
      throw InvalidArgument("pickle: str over 4 GiB needs protocol 4");
    }
    out_.append(s);
  }
  // Big payloads go outside frames, as Python does, so a reader can copy them directly.
  void saveBytesPayload(std::string_view header, std::string_view payload) {
    if (framed() && payload.size() >= kFrameTarget) {
      endFrame();
      out_.append(header);
      out_.append(payload);
      startFrame();
      return;
    }
    out_.append(header);
    out_.append(payload);
  }
  void saveBytes(std::string_view data) {
    if (options_.protocol == 2) {
      // Python 2 has no bytes type: Python 3 writes _codecs.encode(latin1 text, 'latin1').
      if (data.empty()) {
        saveGlobal("__builtin__", "bytes");
        byte(op::kEmptyTuple);
        byte(op::kReduce);
        return;
      }
      saveGlobal("_codecs", "encode");
      saveStr(latin1ToUtf8(data));
      saveStr("latin1");
      byte(op::kTuple2);
      byte(op::kReduce);
      return;
    }
    std::string header;
    if (data.size() < 256) {
      header += static_cast<char>(op::kShortBinBytes);
      header += static_cast<char>(data.size());
    } else if (data.size() <= 0xffffffffu) {
      header += static_cast<char>(op::kBinBytes);
      for (int i = 0; i < 4; ++i) header += static_cast<char>((data.size() >> (8 * i)) & 0xff);
    } else if (framed()) {
      header += static_cast<char>(op::kBinBytes8);
      for (int i = 0; i < 8; ++i)
        header += static_cast<char>((static_cast<std::uint64_t>(data.size()) >> (8 * i)) & 0xff);
    } else {
      throw InvalidArgument("pickle: bytes over 4 GiB need protocol 4");
    }
    saveBytesPayload(header, data);
  }

  void memoPut() {
    if (framed()) {
      byte(op::kMemoize);
    } else if (memoCount_ < 256) {
      byte(op::kBinPut);
      byte(static_cast<std::uint8_t>(memoCount_));
    } else {
      byte(op::kLongBinPut);
      little(static_cast<std::uint32_t>(memoCount_));
    }
    ++memoCount_;
  }
  void memoGet(std::size_t index) {
    if (index < 256) {
      byte(op::kBinGet);
      byte(static_cast<std::uint8_t>(index));
    } else {
      byte(op::kLongBinGet);
      little(static_cast<std::uint32_t>(index));
    }
  }
  // Globals and dtypes are written once and fetched from the memo afterwards.
  bool fetch(const std::string& key) {
    const auto it = memo_.find(key);
    if (it == memo_.end()) return false;
    memoGet(it->second);
    return true;
  }
  void remember(const std::string& key) {
    memo_[key] = memoCount_;
    memoPut();
  }
  void saveGlobal(const std::string& module, const std::string& name) {
    const std::string key = "g:" + module + "." + name;
    if (fetch(key)) return;
    if (framed()) {
      saveStr(module);
      saveStr(name);
      byte(op::kStackGlobal);
    } else {
      byte(op::kGlobal);
      out_ += module + "\n" + name + "\n";
    }
    remember(key);
  }
  // numpy.dtype(name, False, True) + BUILD (3, byteorder, None, None, None, -1, -1, flags).
  void saveDType(DType dtype, bool bigEndian) {
    const bool single = itemSize(dtype) == 1 || dtype == DType::Object;
    const char order = single ? '|' : (bigEndian ? '>' : '<');
    const std::string key = std::string("d:") + std::string(dtypeName(dtype)) + order;
    if (fetch(key)) return;
    saveGlobal("numpy", "dtype");
    saveStr(dtypeName(dtype));
    byte(op::kNewFalse);
    byte(op::kNewTrue);
    byte(op::kTuple3);
    byte(op::kReduce);
    byte(op::kMark);
    saveInt(3);
    saveStr(std::string(1, order));
    byte(op::kNone);
    byte(op::kNone);
    byte(op::kNone);
    saveInt(-1);
    saveInt(-1);
    saveInt(dtype == DType::Object ? 63 : 0);  // NPY_OBJECT's flags, as numpy writes them
    byte(op::kTuple);
    byte(op::kBuild);
    remember(key);
  }
  void saveShape(const std::vector<std::int64_t>& shape) {
    if (shape.empty()) return byte(op::kEmptyTuple);
    if (shape.size() > 3) byte(op::kMark);
    for (const auto d : shape) saveInt(d);
    static constexpr std::uint8_t kTupleN[] = {0, op::kTuple1, op::kTuple2, op::kTuple3};
    byte(shape.size() > 3 ? op::kTuple : kTupleN[shape.size()]);
  }
  void checkArray(const Array& a) {
    for (const auto d : a.shape)
      if (d < 0) throw InvalidArgument("pickle: array with negative dimension " + a.shapeString());
    if (a.dtype == DType::Object) {
      if (a.objects.size() != a.size())
        throw InvalidArgument("pickle: object array " + a.shapeString() + " holds " +
                              std::to_string(a.objects.size()) + " objects");
    } else if (a.data.size() != a.size() * itemSize(a.dtype)) {
      throw InvalidArgument("pickle: array " + a.shapeString() + " of " +
                            std::string(dtypeName(a.dtype)) + " has " +
                            std::to_string(a.data.size()) + " data bytes");
    }
  }
  std::string_view rawBytes(const Array& a) {
    return {reinterpret_cast<const char*>(a.data.data()), a.data.size()};
  }
  // _reconstruct(ndarray, (0,), b'b') + BUILD (1, shape, dtype, is_fortran, data).
  void saveArray(const Array& a, std::size_t depth) {
    checkArray(a);
    saveGlobal("numpy.core.multiarray", "_reconstruct");
    saveGlobal("numpy", "ndarray");
    saveInt(0);
    byte(op::kTuple1);
    saveBytes("b");
    byte(op::kTuple3);
    byte(op::kReduce);
    byte(op::kMark);
    saveInt(1);
    saveShape(a.shape);
    saveDType(a.dtype, a.bigEndian);
    byte(a.fortranOrder && a.shape.size() > 1 ? op::kNewTrue : op::kNewFalse);
    if (a.dtype == DType::Object)
      saveList(a.objects, depth + 1);
    else
      saveBytes(rawBytes(a));
    byte(op::kTuple);
    byte(op::kBuild);
  }
  void saveScalar(const Array& a) {
    if (a.dtype == DType::Object)
      throw InvalidArgument("pickle: numpy object scalars are not supported");
    checkArray(a);
    saveGlobal("numpy.core.multiarray", "scalar");
    saveDType(a.dtype, a.bigEndian);
    saveBytes(rawBytes(a));
    byte(op::kTuple2);
    byte(op::kReduce);
  }
  void saveList(const List& items, std::size_t depth) {
    byte(op::kEmptyList);
    for (std::size_t i = 0; i < items.size(); i += kBatch) {
      const std::size_t n = std::min(kBatch, items.size() - i);
      if (n > 1) byte(op::kMark);
      for (std::size_t k = i; k < i + n; ++k) save(items[k], depth + 1);
      byte(n > 1 ? op::kAppends : op::kAppend);
    }
  }
  void saveTuple(const List& items, std::size_t depth) {
    if (items.empty()) return byte(op::kEmptyTuple);
    if (items.size() > 3) byte(op::kMark);
    for (const auto& item : items) save(item, depth + 1);
    static constexpr std::uint8_t kTupleN[] = {0, op::kTuple1, op::kTuple2, op::kTuple3};
    byte(items.size() > 3 ? op::kTuple : kTupleN[items.size()]);
  }
  void saveDict(const Dict& dict, std::size_t depth) {
    if (dict.isOrderedDict) {
      saveGlobal("collections", "OrderedDict");
      byte(op::kEmptyTuple);
      byte(op::kReduce);
    } else {
      byte(op::kEmptyDict);
    }
    const auto& items = dict.items();
    for (std::size_t i = 0; i < items.size(); i += kBatch) {
      const std::size_t n = std::min(kBatch, items.size() - i);
      if (n > 1) byte(op::kMark);
      for (std::size_t k = i; k < i + n; ++k) {
        save(items[k].first, depth + 1);
        save(items[k].second, depth + 1);
      }
      byte(n > 1 ? op::kSetItems : op::kSetItem);
    }
  }

  void save(const Value& v, std::size_t depth) {
    if (depth > options_.maxDepth)
      throw InvalidArgument("pickle: values nested deeper than " +
                            std::to_string(options_.maxDepth));
    switch (v.kind()) {
      case Kind::None:
        byte(op::kNone);
        break;
      case Kind::Bool:
        byte(v.asBool() ? op::kNewTrue : op::kNewFalse);
        break;
      case Kind::Int:
        saveInt(v.asInt());
        break;
      case Kind::Float:
        saveFloat(v.asFloat());
        break;
      case Kind::Str:
        saveStr(v.asStr());
        break;
      case Kind::Bytes:
        if (v.asBytes().isByteArray) {
          saveGlobal(options_.protocol == 2 ? "__builtin__" : "builtins", "bytearray");
          saveBytes(v.asBytes().data);
          byte(op::kTuple1);
          byte(op::kReduce);
        } else {
          saveBytes(v.asBytes().data);
        }
        break;
      case Kind::List:
        saveList(v.asList(), depth);
        break;
      case Kind::Tuple:
        saveTuple(v.asList(), depth);
        break;
      case Kind::Dict:
        saveDict(v.asDict(), depth);
        break;
      case Kind::Array:
        saveArray(v.asArray(), depth);
        break;
      case Kind::Scalar:
        saveScalar(v.asArray());
        break;
    }
    maybeCommitFrame();
  }

  PickleWriteOptions options_;
  std::string out_;
  std::size_t frameStart_ = 0;
  std::size_t memoCount_ = 0;
  std::map<std::string, std::size_t> memo_;
};

}  // namespace

std::string dumpPickle(const Value& value, const PickleWriteOptions& options) {
  return Pickler(options).run(value);
}

void writePickle(const std::filesystem::path& path, const Value& value,
                 const PickleWriteOptions& options) {
  writeFileAtomic(path, dumpPickle(value, options));
}

}  // namespace s4d::py
