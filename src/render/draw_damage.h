// What changed on screen between two ImGui frames, from their draw data alone: each draw list
// (one per window, tooltip, popup) is compared with the previous frame's list of the same owner,
// command by command (clip rectangle, texture and the content generation of it, the triangles'
// corners in drawing order). The damage is the area the triangles that changed can touch
// (from a command's first to its last differing triangle, old and new), and all of a list that
// appeared or disappeared, as a few rectangles that do not overlap;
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
  // per rectangle it meets, clipped to it, with only its triangles that can reach a pixel
  // there (their indices appended to the list's index buffer), none when it meets none. Inside
  // them the backend then covers the same pixels as with the original clip rectangles: the
  // frame comes out as if drawn whole.
  static void ClipTo(ImDrawData* draw_data, const std::vector<PixelRect>& rects, int width,
                     int height);

 private:
  struct Command {
    ImVec4 clip;
    ImTextureID texture;
    uint64_t generation;
    size_t begin, count;                     // its triangles' corners in List::corners
    PixelRect scissor;                       // the pixels of `clip`
    PixelRect box;                           // what it can touch
    bool SameState(const Command& o) const;  // clip, texture and its content
  };
  struct List {
    std::string owner;
    // every command's triangles, 3 corners each, in order (the commands say which part is in
    // use; kept at its largest size from frame to frame)
    std::vector<ImDrawVert> corners;
    std::vector<Command> commands;
    PixelRect bounds;  // union of the commands' boxes
    bool has_callback = false;
  };
  static void Capture(const ImDrawList& list, int width, int height, List* out);
  // The damage between a list and the previous frame's list of the same owner: per command,
  // the triangles from the first to the last that differ (old and new).
  static void AddChanges(const List& now, const List& before, std::vector<PixelRect>* damage);

  std::vector<List> previous_;
  std::vector<List> spare_;  // the frame before previous_: its buffers are reused
  int width_ = 0, height_ = 0;
  bool valid_ = false;
};

// The union (bounding box) of two rectangles; an empty one is ignored.
PixelRect UnionRect(PixelRect a, PixelRect b);

// At most this many damage rectangles a frame (more cost more draw calls than they save).
constexpr size_t kMaxDamageRects = 8;
// The grid damage is rounded out to (pixels): finer costs more rectangles.
constexpr int kDamageTile = 16;
// Rectangles that cover at least `rects` and do not overlap, at most `max_rects` of them: the
// union of `rects` rounded out to kDamageTile cells (inside their bounding box), cut into
// rows; while there are too many, the pair whose bounding box adds the least area joins.
std::vector<PixelRect> MergeRects(std::vector<PixelRect> rects, size_t max_rects);

}  // namespace qscope::render
