#pragma once
// A minimal numpy .npz writer (np.savez layout: a stored zip of .npy 1.0 entries), enough
// for float64 arrays and a unicode string scalar, which AMASS files hold ('gender').
// Self-contained so the plugin needs nothing but Qt Core.

#include <QByteArray>
#include <QString>
#include <cstdint>
#include <vector>

namespace s4d::amass {

struct NpyEntry {
  QString name;                      // without ".npy"
  QByteArray descr;                  // "<f8", "<U4", ...
  std::vector<std::uint64_t> shape;  // empty = 0-d
  QByteArray data;                   // C order, little endian
};

NpyEntry float64Array(const QString& name, std::vector<std::uint64_t> shape,
                      const std::vector<double>& values);
NpyEntry unicodeScalar(const QString& name, const QString& text);  // numpy '<U<n>' 0-d

// The .npy bytes of one entry (header padded to 64 bytes, as numpy writes it).
QByteArray npyBytes(const NpyEntry& entry);
std::uint32_t crc32(const QByteArray& bytes);

// Writes the archive atomically (QSaveFile). Throws plugin::PluginError naming the file.
void writeNpz(const QString& path, const std::vector<NpyEntry>& entries);

}  // namespace s4d::amass
