#include "core/pointcloud/scalar_type.h"

namespace s4d {

std::optional<ScalarType> pcdScalarType(char type, std::size_t size) {
  switch (type) {
    case 'I':
      if (size == 1) return ScalarType::I8;
      if (size == 2) return ScalarType::I16;
      if (size == 4) return ScalarType::I32;
      if (size == 8) return ScalarType::I64;
      break;
    case 'U':
      if (size == 1) return ScalarType::U8;
      if (size == 2) return ScalarType::U16;
      if (size == 4) return ScalarType::U32;
      if (size == 8) return ScalarType::U64;
      break;
    case 'F':
      if (size == 4) return ScalarType::F32;
      if (size == 8) return ScalarType::F64;
      break;
    default:
      break;
  }
  return std::nullopt;
}

char pcdTypeLetter(ScalarType t) {
  switch (t) {
    case ScalarType::I8:
    case ScalarType::I16:
    case ScalarType::I32:
    case ScalarType::I64:
      return 'I';
    case ScalarType::F32:
    case ScalarType::F64:
      return 'F';
    default:
      return 'U';
  }
}

std::optional<ScalarType> plyScalarType(std::string_view name) {
  if (name == "char" || name == "int8") return ScalarType::I8;
  if (name == "uchar" || name == "uint8") return ScalarType::U8;
  if (name == "short" || name == "int16") return ScalarType::I16;
  if (name == "ushort" || name == "uint16") return ScalarType::U16;
  if (name == "int" || name == "int32") return ScalarType::I32;
  if (name == "uint" || name == "uint32") return ScalarType::U32;
  if (name == "float" || name == "float32") return ScalarType::F32;
  if (name == "double" || name == "float64") return ScalarType::F64;
  return std::nullopt;
}

const char* plyTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::I8:
      return "char";
    case ScalarType::U8:
      return "uchar";
    case ScalarType::I16:
      return "short";
    case ScalarType::U16:
      return "ushort";
    case ScalarType::I32:
      return "int";
    case ScalarType::U32:
      return "uint";
    case ScalarType::F32:
      return "float";
    case ScalarType::F64:
      return "double";
    default:
      return "double";  // PLY has no 64-bit integers; writers never ask for them
  }
}

}  // namespace s4d
