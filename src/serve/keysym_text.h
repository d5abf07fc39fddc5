// X11/RFB keysyms as text: the Unicode character a key press types, for ImGui text input.
#pragma once

#include <cstdint>

namespace qscope::serve {

// The character typed by `keysym` (Latin-1 keysyms, keypad digits and operators, and the
// 0x01000000 + code point Unicode keysyms); 0 for keys that type nothing (arrows, modifiers,
// function keys, Return, BackSpace...). Legacy non-Latin-1 keysym tables are not covered:
// noVNC and modern viewers send those characters as Unicode keysyms.
uint32_t TextFromKeysym(uint32_t keysym);

}  // namespace qscope::serve
