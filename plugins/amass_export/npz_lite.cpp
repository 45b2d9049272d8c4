#include "npz_lite.h"

#include <QSaveFile>
#include <array>
#include <cstring>

#include "sloper4d/studio_plugin.h"

namespace s4d::amass {
namespace {

void put16(QByteArray& b, std::uint16_t v) {
  b.append(char(v & 0xff)).append(char(v >> 8));
}
void put32(QByteArray& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.append(char((v >> (8 * i)) & 0xff));
}

// MS-DOS time and date of 1980-01-01 00:00, like numpy's zip entries (no clock needed).
constexpr std::uint16_t kDosTime = 0, kDosDate = (0 << 9) | (1 << 5) | 1;

}  // namespace

NpyEntry float64Array(const QString& name, std::vector<std::uint64_t> shape,
                      const std::vector<double>& values) {
  NpyEntry e{name, "<f8", std::move(shape), {}};
  e.data.resize(static_cast<qsizetype>(values.size() * sizeof(double)));
  if (!values.empty())
    std::memcpy(e.data.data(), values.data(),
                values.size() * sizeof(double));  // x86-64: little endian
  return e;
}

NpyEntry unicodeScalar(const QString& name, const QString& text) {
  const auto ucs4 = text.toUcs4();
  NpyEntry e{name, "<U" + QByteArray::number(std::max<qsizetype>(1, ucs4.size())), {}, {}};
  for (char32_t c : ucs4) put32(e.data, static_cast<std::uint32_t>(c));
  if (ucs4.isEmpty()) put32(e.data, 0);
  return e;
}

QByteArray npyBytes(const NpyEntry& entry) {
  QByteArray shape = "(";
  for (std::size_t i = 0; i < entry.shape.size(); ++i) {
    shape += QByteArray::number(static_cast<qulonglong>(entry.shape[i]));
    if (entry.shape.size() == 1 || i + 1 < entry.shape.size()) shape += ",";
    if (i + 1 < entry.shape.size()) shape += " ";
  }
  shape += ")";
  QByteArray header =
      "{'descr': '" + entry.descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  const qsizetype unpadded = 10 + header.size() + 1;  // magic, version, length, header, '\n'
  header.append(QByteArray((64 - unpadded % 64) % 64, ' ')).append('\n');
  QByteArray out("\x93NUMPY\x01\x00", 8);
  put16(out, static_cast<std::uint16_t>(header.size()));
  return out + header + entry.data;
}

std::uint32_t crc32(const QByteArray& bytes) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) c = table[(c ^ static_cast<std::uint8_t>(ch)) & 0xff] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void writeNpz(const QString& path, const std::vector<NpyEntry>& entries) {
  auto fail = [&](const QString& why) {
    throw plugin::PluginError((path + ": " + why).toStdString());
  };
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) fail("cannot write: " + file.errorString());
  QByteArray central;
  std::uint64_t offset = 0;
  for (const NpyEntry& e : entries) {
    const QByteArray data = npyBytes(e);
    const QByteArray name = (e.name + ".npy").toUtf8();
    if (offset + data.size() + 30 + name.size() >= 0xFFFFFFFFull)
      fail("over 4 GiB: too big for this writer");
    const std::uint32_t crc = crc32(data);
    QByteArray local;
    put32(local, 0x04034b50);
    put16(local, 20), put16(local, 0), put16(local, 0), put16(local, kDosTime),
        put16(local, kDosDate);
    put32(local, crc), put32(local, data.size()), put32(local, data.size());
    put16(local, name.size()), put16(local, 0);
    local += name;
    put32(central, 0x02014b50);
    put16(central, 20), put16(central, 20), put16(central, 0), put16(central, 0);
    put16(central, kDosTime), put16(central, kDosDate);
    put32(central, crc), put32(central, data.size()), put32(central, data.size());
    put16(central, name.size()), put16(central, 0), put16(central, 0), put16(central, 0),
        put16(central, 0);
    put32(central, 0), put32(central, static_cast<std::uint32_t>(offset));
    central += name;
    if (file.write(local) != local.size() || file.write(data) != data.size())
      fail("write failed: " + file.errorString());
    offset += local.size() + data.size();
  }
  QByteArray end;
  put32(end, 0x06054b50);
  put16(end, 0), put16(end, 0), put16(end, entries.size()), put16(end, entries.size());
  put32(end, central.size()), put32(end, static_cast<std::uint32_t>(offset)), put16(end, 0);
  if (file.write(central) != central.size() || file.write(end) != end.size())
    fail("write failed: " + file.errorString());
  if (!file.commit()) fail("cannot save: " + file.errorString());
}

}  // namespace s4d::amass
