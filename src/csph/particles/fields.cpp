#include "csph/particles/fields.hpp"

namespace csph {

int find_field(std::string_view name) {
  for (int k = 0; k < kFieldCount; ++k)
    if (kFieldTable[k].name == name) return k;
  return -1;
}

int components(FieldType t) {
  switch (t) {
    case FieldType::vec3:
      return 3;
    case FieldType::sym6:
      return 6;
    default:
      return 1;
  }
}

std::size_t element_bytes(FieldType t) {
  switch (t) {
    case FieldType::f64:
      return sizeof(double);
    case FieldType::vec3:
      return sizeof(Vec3);
    case FieldType::sym6:
      return sizeof(SymTensor3);
    case FieldType::i64:
      return sizeof(std::int64_t);
    case FieldType::i32:
      return sizeof(std::int32_t);
  }
  return 0;
}

}  // namespace csph
