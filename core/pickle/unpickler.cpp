#include "core/pickle/unpickler.h"

#include <unordered_set>

#include "core/base/file_util.h"
#include "core/pickle/utf8.h"

namespace s4d::py {
namespace detail {

Value Unpickler::run() {
  try {
    Value result = loop();
    finish(result);
    return result;
  } catch (const TypeMismatch& e) {  // e.g. an unhashable dict key
    releaseAll();
    fail(e.what());
  } catch (...) {
    releaseAll();
    throw;
  }
}

Value Unpickler::materialize(Item it) {
  switch (it.tag) {
    case Item::Tag::Value:
      return std::move(it.value);
    case Item::Tag::RawBytes:
      countObject();
      return Value::bytes(std::string(rawView(it)), it.byteArray);
    case Item::Tag::Global:
      fail("a numpy/builtin global used as a plain value is not supported");
    case Item::Tag::DType:
      fail("a numpy.dtype object used as a plain value is not supported");
    case Item::Tag::RawTuple:
      fail("a tuple holding numpy internals used as a value");
  }
  fail("bad stack item");
}

Item Unpickler::makeTuple(std::size_t from) {
  bool plain = true;
  std::size_t depth = 0;
  for (std::size_t i = from; i < stack_.size(); ++i) {
    const auto t = stack_[i].tag;
    if (t == Item::Tag::Global || t == Item::Tag::DType || t == Item::Tag::RawTuple) plain = false;
    depth = std::max(depth, stack_[i].depth);
  }
  Item result;
  if (plain) {
    List items;
    items.reserve(stack_.size() - from);
    for (std::size_t i = from; i < stack_.size(); ++i)
      items.push_back(materialize(std::move(stack_[i])));
    result = Item::of(newList(Kind::Tuple, std::move(items)));
  } else {
    if (depth >= 32) fail("numpy reconstruction arguments nested too deeply");
    auto items = std::make_shared<std::vector<Item>>();
    for (std::size_t i = from; i < stack_.size(); ++i) items->push_back(std::move(stack_[i]));
    result.tag = Item::Tag::RawTuple;
    result.tuple = std::move(items);
    result.depth = depth + 1;
  }
  stack_.resize(from);
  return result;
}

namespace {
bool hasChildren(const Value& v) {
  return v.isSequence() || v.isDict() || (v.isArray() && v.asArray().dtype == DType::Object);
}
const Value* childAt(const Value& v, std::size_t i) {
  if (v.isSequence()) return i < v.asList().size() ? &v.asList()[i] : nullptr;
  if (v.isDict()) {
    const auto& items = v.asDict().items();
    if (i / 2 >= items.size()) return nullptr;
    return i % 2 == 0 ? &items[i / 2].first : &items[i / 2].second;
  }
  const auto& objects = v.asArray().objects;
  return i < objects.size() ? &objects[i] : nullptr;
}
}  // namespace

// Python allows self-containing structures; a Value cannot hold one. Walks the result
// once (without recursion), refuses cycles and too deep nesting, and empties containers
// that did not make it into the result.
void Unpickler::finish(const Value& root) {
  std::unordered_set<const void*> done, onPath;
  struct Frame {
    const Value* value;
    std::size_t next;
  };
  std::vector<Frame> path;
  if (hasChildren(root)) {
    onPath.insert(ValueAccess::payload(root));
    path.push_back({&root, 0});
  }
  while (!path.empty()) {
    Frame& f = path.back();
    const Value* child = childAt(*f.value, f.next++);
    if (!child) {
      const void* p = ValueAccess::payload(*f.value);
      onPath.erase(p);
      done.insert(p);
      path.pop_back();
      continue;
    }
    if (!hasChildren(*child)) continue;
    const void* p = ValueAccess::payload(*child);
    if (onPath.count(p)) fail("self-containing (recursive) structures are not supported");
    if (done.count(p)) continue;
    if (path.size() >= options_.maxDepth)
      fail("containers nested deeper than " + std::to_string(options_.maxDepth));
    onPath.insert(p);
    path.push_back({child, 0});
  }
  for (auto& l : lists_)
    if (!done.count(l.get())) l->clear();
  for (auto& d : dicts_)
    if (!done.count(d.get())) d->clear();
  for (auto& a : objectArrays_)
    if (!done.count(a.get())) a->objects.clear();
  lists_.clear();
  dicts_.clear();
  objectArrays_.clear();
}

Value Unpickler::loop() {
  while (pos_ < in_.size()) {
    opStart_ = pos_;
    opcode_ = in_[pos_++];
    if (opcode_ == op::kStop) {
      opcode_ = op::kStop;
      if (stack_.size() <= base()) fail("STOP with an empty stack");
      return materialize(pop());
    }
    dispatch(opcode_);
  }
  opStart_ = pos_;
  opcode_ = 0;
  fail(in_.empty() ? "empty file" : "truncated: the pickle ends without STOP");
}

void Unpickler::pushOrderedDict() {
  Value d = newDict();
  ValueAccess::sharedDict(d)->isOrderedDict = true;
  pushValue(std::move(d));
}

void Unpickler::pushString(std::size_t n) {
  const std::string_view s = readSpan(checkedLength(n));
  if (!isValidUtf8(s)) fail("string is not valid UTF-8");
  countObject();
  pushValue(Value(std::string(s)));
}

void Unpickler::pushLatin1(std::size_t n) {
  const std::string_view s = readSpan(checkedLength(n));
  countObject();
  pushValue(Value(latin1ToUtf8(s)));
}

void Unpickler::pushRawBytes(std::size_t n, bool byteArray) {
  checkedLength(n);
  Item it;
  it.tag = Item::Tag::RawBytes;
  it.offset = pos_;
  it.length = n;
  it.byteArray = byteArray;
  pos_ += n;
  push(std::move(it));
}

// Little-endian two's complement of n bytes; must fit in int64.
void Unpickler::pushLong(std::size_t n) {
  const std::string_view s = readSpan(checkedLength(n));
  if (n == 0) return pushValue(Value(0));
  const bool negative = (static_cast<std::uint8_t>(s[n - 1]) & 0x80) != 0;
  const std::uint8_t fill = negative ? 0xff : 0x00;
  for (std::size_t i = 8; i < n; ++i)
    if (static_cast<std::uint8_t>(s[i]) != fill) fail("integer does not fit in 64 bits");
  std::uint64_t u = negative ? ~std::uint64_t{0} : 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 8); ++i) {
    u &= ~(std::uint64_t{0xff} << (8 * i));
    u |= std::uint64_t{static_cast<std::uint8_t>(s[i])} << (8 * i);
  }
  const auto v = static_cast<std::int64_t>(u);
  if (n > 8 && (v < 0) != negative) fail("integer does not fit in 64 bits");
  pushValue(Value(v));
}

void Unpickler::appendItems(std::size_t from, Item& target) {
  if (target.tag != Item::Tag::Value || !target.value.isList())
    fail("APPEND to a " +
         std::string(target.tag == Item::Tag::Value ? kindName(target.value.kind())
                                                    : std::string_view("numpy internal")) +
         ", not a list");
  auto list = ValueAccess::sharedList(target.value);
  for (std::size_t i = from; i < stack_.size(); ++i)
    list->push_back(materialize(std::move(stack_[i])));
  stack_.resize(from);
}

void Unpickler::setItems(std::size_t from, Item& target) {
  if (target.tag != Item::Tag::Value || !target.value.isDict())
    fail("SETITEM on something not a dict");
  if ((stack_.size() - from) % 2 != 0) fail("odd number of items for SETITEMS");
  auto dict = ValueAccess::sharedDict(target.value);
  for (std::size_t i = from; i < stack_.size(); i += 2) {
    Value key = materialize(std::move(stack_[i]));
    if (!key.isHashable()) fail("unhashable dict key of type " + std::string(kindName(key.kind())));
    dict->set(std::move(key), materialize(std::move(stack_[i + 1])));
  }
  stack_.resize(from);
}

void Unpickler::dispatch(std::uint8_t code) {
  switch (code) {
    case op::kProto: {
      const auto v = readLE<std::uint8_t>();
      if (v > 5) fail("unsupported pickle protocol " + std::to_string(v));
      return;
    }
    case op::kFrame: {
      const auto n = readLE<std::uint64_t>();
      if (n > remaining())
        fail("frame of " + std::to_string(n) + " bytes runs past the end of the file");
      return;
    }
    case op::kNone:
      return pushValue(Value());
    case op::kNewTrue:
      return pushValue(Value(true));
    case op::kNewFalse:
      return pushValue(Value(false));
    case op::kBinInt:
      return pushValue(Value(readLE<std::int32_t>()));
    case op::kBinInt1:
      return pushValue(Value(readLE<std::uint8_t>()));
    case op::kBinInt2:
      return pushValue(Value(readLE<std::uint16_t>()));
    case op::kLong1:
      return pushLong(readLE<std::uint8_t>());
    case op::kLong4: {
      const auto n = readLE<std::int32_t>();
      if (n < 0) fail("negative LONG4 length");
      return pushLong(static_cast<std::size_t>(n));
    }
    case op::kBinFloat: {
      auto bits = readLE<std::uint64_t>();
      if constexpr (std::endian::native == std::endian::little) bits = reverseBytes(bits);
      return pushValue(Value(std::bit_cast<double>(bits)));
    }
    case op::kShortBinUnicode:
      return pushString(readLE<std::uint8_t>());
    case op::kBinUnicode:
      return pushString(readLE<std::uint32_t>());
    case op::kBinUnicode8:
      return pushString(checkedLength(readLE<std::uint64_t>()));
    case op::kShortBinString:
      return pushLatin1(readLE<std::uint8_t>());
    case op::kBinString: {
      const auto n = readLE<std::int32_t>();
      if (n < 0) fail("negative BINSTRING length");
      return pushLatin1(static_cast<std::size_t>(n));
    }
    case op::kShortBinBytes:
      return pushRawBytes(readLE<std::uint8_t>(), false);
    case op::kBinBytes:
      return pushRawBytes(readLE<std::uint32_t>(), false);
    case op::kBinBytes8:
      return pushRawBytes(checkedLength(readLE<std::uint64_t>()), false);
    case op::kByteArray8:
      return pushRawBytes(checkedLength(readLE<std::uint64_t>()), true);
    case op::kNextBuffer:
      fail(
          "out-of-band buffers (protocol 5 buffer_callback) are not supported; "
          "pickle the data in-band");
    case op::kReadonlyBuffer:
      if (top().tag != Item::Tag::RawBytes &&
          !(top().tag == Item::Tag::Value && top().value.isBytes()))
        fail("READONLY_BUFFER on something not a buffer");
      return;
    case op::kEmptyList:
      return pushValue(newList(Kind::List, {}));
    case op::kEmptyTuple:
      return pushValue(newList(Kind::Tuple, {}));
    case op::kEmptyDict:
      return pushValue(newDict());
    case op::kMark:
      return marks_.push_back(stack_.size());
    case op::kTuple: {
      const std::size_t m = popMark();
      return push(makeTuple(m));
    }
    case op::kTuple1:
      return tupleOf(1);
    case op::kTuple2:
      return tupleOf(2);
    case op::kTuple3:
      return tupleOf(3);
    case op::kList: {
      const std::size_t m = popMark();
      Item list = Item::of(newList(Kind::List, {}));
      appendItems(m, list);
      return push(std::move(list));
    }
    case op::kDict: {
      const std::size_t m = popMark();
      Item dict = Item::of(newDict());
      setItems(m, dict);
      return push(std::move(dict));
    }
    case op::kAppend: {
      if (stack_.size() < base() + 2) fail("stack underflow");
      return appendItems(stack_.size() - 1, stack_[stack_.size() - 2]);
    }
    case op::kAppends: {
      const std::size_t m = popMark();
      if (m == 0 || m <= base()) fail("APPENDS without a list below the MARK");
      return appendItems(m, stack_[m - 1]);
    }
    case op::kSetItem: {
      if (stack_.size() < base() + 3) fail("stack underflow");
      return setItems(stack_.size() - 2, stack_[stack_.size() - 3]);
    }
    case op::kSetItems: {
      const std::size_t m = popMark();
      if (m == 0 || m <= base()) fail("SETITEMS without a dict below the MARK");
      return setItems(m, stack_[m - 1]);
    }
    case op::kPop:
      if (stack_.size() > base()) {
        stack_.pop_back();
      } else {
        stack_.resize(popMark());
      }
      return;
    case op::kPopMark:
      return stack_.resize(popMark());
    case op::kDup:
      return push(top());
    case op::kPut:
      return void(memo_[parseDecimal(readLine())] = top());
    case op::kBinPut:
      return void(memo_[readLE<std::uint8_t>()] = top());
    case op::kLongBinPut:
      return void(memo_[readLE<std::uint32_t>()] = top());
    case op::kMemoize: {
      const std::uint64_t key = memo_.size();
      memo_[key] = top();
      return;
    }
    case op::kGet:
    case op::kBinGet:
    case op::kLongBinGet: {
      const std::uint64_t key = code == op::kGet      ? parseDecimal(readLine())
                                : code == op::kBinGet ? readLE<std::uint8_t>()
                                                      : readLE<std::uint32_t>();
      const auto it = memo_.find(key);
      if (it == memo_.end()) fail("memo key " + std::to_string(key) + " was never stored");
      return push(it->second);
    }
    case op::kGlobal:
    case op::kStackGlobal: {
      std::string module, name;
      if (code == op::kGlobal) {
        module = readLine();
        name = readLine();
      } else {
        Item n = pop();
        Item m = pop();
        if (n.tag != Item::Tag::Value || !n.value.isStr() || m.tag != Item::Tag::Value ||
            !m.value.isStr())
          fail("STACK_GLOBAL needs two strings");
        module = m.value.asStr();
        name = n.value.asStr();
      }
      Item g;
      g.tag = Item::Tag::Global;
      g.callable = resolveGlobal(module, name);
      if (g.callable == Callable::None)
        fail("global '" + module + "." + name +
             "' is not allowed (only numpy arrays and basic Python types are read)");
      return push(std::move(g));
    }
    case op::kReduce:
      return reduce();
    case op::kBuild:
      return build();
    case op::kNewObj: {
      Item args = pop();
      Item cls = pop();
      if (cls.tag != Item::Tag::Global || cls.callable != Callable::OrderedDict)
        fail("NEWOBJ is only supported for collections.OrderedDict");
      if (tupleItems(std::move(args), "NEWOBJ arguments").size() != 0)
        fail("OrderedDict.__new__ with arguments");
      return pushOrderedDict();
    }
    default: {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", code);
      fail(std::string("unknown or unsupported opcode ") + hex);
    }
  }
}

}  // namespace detail

Value loadPickle(std::span<const std::uint8_t> bytes, const std::string& fileName,
                 const PickleReadOptions& options) {
  detail::Unpickler unpickler(bytes, fileName, options);
  return unpickler.run();
}

Value readPickle(const std::filesystem::path& path, const PickleReadOptions& options) {
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  return loadPickle(bytes, path.string(), options);
}

}  // namespace s4d::py
