// What changed on screen between two ImGui frames, from their draw data alone: each draw list
// (one per window, tooltip, popup) is compared with the previous frame's list of the same owner,
// byte for byte (vertices, indices, commands, the content generation of each texture used).
// The damage is the area every list that changed, appeared or disappeared can touch (its
// triangles' boxes inside their clip rectangles), as a few rectangles that do not overlap;
// none when the frame would draw the same pixels. FrameDriver renders only
// inside it (glScissor and clip rectangles), so an unchanged frame costs no rasterising, no
// read-back and no diff, and a button's highlight costs the button's window, not the screen.
#pragma once

#include <imgui.h>

#include <cstdint>
#include <string>
#include <vector>

#include "render/image.h"

namespace qscope::render {

// Textures whose pixels change under the same ImTextureID (the heat maps' render targets) say
// so here, so a draw list that shows them counts as changed. Render thread only.
void NoteTextureContentChanged(ImTextureID texture);
uint64_t TextureContentGeneration(ImTextureID texture);  // 0 for a texture never noted

class DrawDamage {
 public:
  // The damage of `draw_data` (display of `width` x `height` pixels) against the previous call,
  // then remembers it. Everything is damaged after Invalidate(), a size change, or when a
  // list has a user callback (its drawing cannot be compared) or the lists change their order.
  std::vector<PixelRect> Update(const ImDrawData& draw_data, int width, int height);
  // The next Update() damages the whole display (new size, fonts rebuilt, first frame).
  void Invalidate() { valid_ = false; }

  // Restricts every command to the rectangles `rects` (which must not overlap): one command
  // per rectangle it meets, clipped to it, none when it meets none. Inside them the backend
  // then covers the same pixels as with the original clip rectangles: the frame comes out
  // as if drawn whole.
  static void ClipTo(ImDrawData* draw_data, const std::vector<PixelRect>& rects, int width,
                     int height);

 private:
  struct Command {
    ImVec4 clip;
    ImTextureID texture;
    uint64_t generation;
    unsigned vtx_offset, idx_offset, elem_count;
    bool operator==(const Command& o) const;
  };
  struct List {
    std::string owner;
    std::vector<uint8_t> vertices, indices;
    std::vector<Command> commands;
    PixelRect bounds;  // union of the commands' clip rectangles, inside the display
    bool has_callback = false;
  };
  static void Capture(const ImDrawList& list, int width, int height, List* out);

  std::vector<List> previous_;
  std::vector<List> spare_;  // the frame before previous_: its buffers are reused
  int width_ = 0, height_ = 0;
  bool valid_ = false;
};

// The union (bounding box) of two rectangles; an empty one is ignored.
PixelRect UnionRect(PixelRect a, PixelRect b);

// At most this many damage rectangles a frame (more cost more draw calls than they save).
constexpr size_t kMaxDamageRects = 6;
// Rectangles that cover at least `rects` and do not overlap, at most `max_rects` of them
// (overlapping ones merged, then the pairs whose bounding box adds the least area).
std::vector<PixelRect> MergeRects(std::vector<PixelRect> rects, size_t max_rects);

}  // namespace qscope::render
