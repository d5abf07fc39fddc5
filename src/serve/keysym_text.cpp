#include "serve/keysym_text.h"

namespace qscope::serve {

uint32_t TextFromKeysym(uint32_t keysym) {
  if (keysym >= 0x20 && keysym <= 0x7e) return keysym;  // ASCII printable
  if (keysym >= 0xa0 && keysym <= 0xff) return keysym;  // Latin-1 = Unicode
  if ((keysym & 0xff000000u) == 0x01000000u) {          // Unicode keysyms
    const uint32_t cp = keysym & 0x00ffffffu;
    return (cp >= 0x20 && cp <= 0x10ffff && !(cp >= 0x7f && cp < 0xa0)) ? cp : 0;
  }
  if (keysym >= 0xffb0 && keysym <= 0xffb9) return '0' + (keysym - 0xffb0);  // KP_0..KP_9
  switch (keysym) {
    case 0xff80:
      return ' ';  // KP_Space
    case 0xffaa:
      return '*';  // KP_Multiply
    case 0xffab:
      return '+';  // KP_Add
    case 0xffac:
      return ',';  // KP_Separator
    case 0xffad:
      return '-';  // KP_Subtract
    case 0xffae:
      return '.';  // KP_Decimal
    case 0xffaf:
      return '/';  // KP_Divide
    case 0xffbd:
      return '=';  // KP_Equal
    case 0x20ac:
      return 0x20ac;  // EuroSign
    default:
      return 0;
  }
}

}  // namespace qscope::serve
