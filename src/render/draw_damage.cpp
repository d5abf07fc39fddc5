#include "render/draw_damage.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>
#include <utility>

namespace qscope::render {
namespace {

std::unordered_map<ImTextureID, uint64_t>& Generations() {
  static std::unordered_map<ImTextureID, uint64_t> generations;
  return generations;
}

// The pixels the OpenGL3 backend's scissor covers for a clip rectangle (it truncates the corner
// and the size separately, in GL's bottom-up rows), top-down, inside the display.
PixelRect ScissorPixels(const ImVec4& clip, int width, int height) {
  const int x0 = static_cast<int>(clip.x);
  const int x1 = x0 + static_cast<int>(clip.z - clip.x);
  const int gl_y = static_cast<int>(static_cast<float>(height) - clip.w);
  const int y1 = height - gl_y, y0 = y1 - static_cast<int>(clip.w - clip.y);
  return {std::clamp(x0, 0, width), std::clamp(y0, 0, height), std::clamp(x1, 0, width),
          std::clamp(y1, 0, height)};
}

}  // namespace

void NoteTextureContentChanged(ImTextureID texture) { ++Generations()[texture]; }

uint64_t TextureContentGeneration(ImTextureID texture) {
  const auto& g = Generations();
  const auto it = g.find(texture);
  return it == g.end() ? 0 : it->second;
}

PixelRect UnionRect(PixelRect a, PixelRect b) {
  if (a.Empty()) return b;
  if (b.Empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

bool DrawDamage::Command::operator==(const Command& o) const {
  return clip.x == o.clip.x && clip.y == o.clip.y && clip.z == o.clip.z && clip.w == o.clip.w &&
         texture == o.texture && generation == o.generation && vtx_offset == o.vtx_offset &&
         idx_offset == o.idx_offset && elem_count == o.elem_count;
}

void DrawDamage::Capture(const ImDrawList& list, int width, int height, List* out) {
  List& l = *out;  // assign() below reuses the buffers of an earlier frame's list
  l.owner = list._OwnerName ? list._OwnerName : "";
  l.bounds = {};
  l.has_callback = false;
  l.commands.clear();
  const auto* v = reinterpret_cast<const uint8_t*>(list.VtxBuffer.Data);
  l.vertices.assign(v, v + static_cast<size_t>(list.VtxBuffer.Size) * sizeof(ImDrawVert));
  const auto* i = reinterpret_cast<const uint8_t*>(list.IdxBuffer.Data);
  l.indices.assign(i, i + static_cast<size_t>(list.IdxBuffer.Size) * sizeof(ImDrawIdx));
  l.commands.reserve(list.CmdBuffer.Size);
  for (const ImDrawCmd& c : list.CmdBuffer) {
    if (c.UserCallback) l.has_callback = true;
    if (c.ElemCount == 0 && !c.UserCallback) continue;  // draws nothing
    l.commands.push_back({c.ClipRect, c.TextureId, TextureContentGeneration(c.TextureId),
                          c.VtxOffset, c.IdxOffset, c.ElemCount});
    // what the command can touch: its triangles' box (a pixel wider each side) in its scissor
    // (windows' clip rectangles often span the display)
    float x0 = FLT_MAX, y0 = FLT_MAX, x1 = -FLT_MAX, y1 = -FLT_MAX;
    for (unsigned k = 0; k < c.ElemCount; ++k) {
      const size_t vi = c.VtxOffset + list.IdxBuffer.Data[c.IdxOffset + k];
      if (vi >= static_cast<size_t>(list.VtxBuffer.Size)) continue;
      const ImVec2 p = list.VtxBuffer.Data[vi].pos;
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x);
      y1 = std::max(y1, p.y);
    }
    if (c.UserCallback || x0 > x1) {
      x0 = y0 = -FLT_MAX / 2;
      x1 = y1 = FLT_MAX / 2;
    }
    const PixelRect s = ScissorPixels(c.ClipRect, width, height);
    const auto clamp = [](float f, int lo, int hi) {
      return static_cast<int>(std::clamp(f, static_cast<float>(lo), static_cast<float>(hi)));
    };
    const PixelRect box{clamp(std::floor(x0) - 1, s.x0, s.x1),
                        clamp(std::floor(y0) - 1, s.y0, s.y1), clamp(std::ceil(x1) + 1, s.x0, s.x1),
                        clamp(std::ceil(y1) + 1, s.y0, s.y1)};
    l.bounds = UnionRect(l.bounds, box);
  }
}

std::vector<PixelRect> DrawDamage::Update(const ImDrawData& draw_data, int width, int height) {
  std::vector<List>& now = spare_;
  now.resize(static_cast<size_t>(draw_data.CmdListsCount));
  bool everything = !valid_ || width != width_ || height != height_ ||
                    draw_data.DisplayPos.x != 0 || draw_data.DisplayPos.y != 0;
  for (int n = 0; n < draw_data.CmdListsCount; ++n) {
    Capture(*draw_data.CmdLists[n], width, height, &now[n]);
    everything = everything || now[n].has_callback;
  }
  const PixelRect all{0, 0, width, height};
  std::vector<PixelRect> damage;
  const auto add = [&damage](PixelRect r) {
    if (!r.Empty()) damage.push_back(r);
  };
  if (!everything) {
    // match each list with the previous frame's list of the same owner (k-th of that name)
    std::map<std::pair<std::string, int>, size_t> before;
    {
      std::map<std::string, int> seen;
      for (size_t j = 0; j < previous_.size(); ++j)
        before[{previous_[j].owner, seen[previous_[j].owner]++}] = j;
    }
    std::vector<bool> matched(previous_.size(), false);
    std::map<std::string, int> seen;
    long last = -1;
    for (const List& l : now) {
      const auto it = before.find({l.owner, seen[l.owner]++});
      if (it == before.end()) {
        add(l.bounds);  // new: a tooltip, a popup
        continue;
      }
      const List& p = previous_[it->second];
      matched[it->second] = true;
      if (static_cast<long>(it->second) < last) everything = true;  // the order changed
      last = static_cast<long>(it->second);
      if (l.vertices != p.vertices || l.indices != p.indices || l.commands != p.commands) {
        add(l.bounds);
        add(p.bounds);
      }
    }
    for (size_t j = 0; j < previous_.size(); ++j)
      if (!matched[j]) add(previous_[j].bounds);  // gone
  }
  if (everything) damage = {all};
  damage = MergeRects(std::move(damage), kMaxDamageRects);
  previous_.swap(spare_);
  width_ = width;
  height_ = height;
  valid_ = true;
  return damage;
}

void DrawDamage::ClipTo(ImDrawData* draw_data, const std::vector<PixelRect>& rects, int width,
                        int height) {
  // whole pixels, so that the backend's truncation covers exactly the intersection; a command
  // over several rectangles is repeated, once per rectangle (they do not overlap)
  ImVector<ImDrawCmd> clipped;
  for (int n = 0; n < draw_data->CmdListsCount; ++n) {
    ImVector<ImDrawCmd>& commands = draw_data->CmdLists[n]->CmdBuffer;
    clipped.resize(0);
    for (const ImDrawCmd& c : commands) {
      if (c.UserCallback) {
        clipped.push_back(c);
        continue;
      }
      const PixelRect s = ScissorPixels(c.ClipRect, width, height);
      for (const PixelRect& r : rects) {
        const PixelRect i{std::max(s.x0, r.x0), std::max(s.y0, r.y0), std::min(s.x1, r.x1),
                          std::min(s.y1, r.y1)};
        if (i.Empty()) continue;
        ImDrawCmd part = c;
        part.ClipRect = ImVec4(static_cast<float>(i.x0), static_cast<float>(i.y0),
                               static_cast<float>(i.x1), static_cast<float>(i.y1));
        clipped.push_back(part);
      }
    }
    commands.swap(clipped);
  }
}

namespace {
long long Area(PixelRect r) {
  return r.Empty() ? 0 : static_cast<long long>(r.x1 - r.x0) * (r.y1 - r.y0);
}
bool Overlap(PixelRect a, PixelRect b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}
}  // namespace

std::vector<PixelRect> MergeRects(std::vector<PixelRect> rects, size_t max_rects) {
  // overlapping rectangles always merge (the commands split over them must not draw a pixel
  // twice: blending would differ); then the pair whose union adds the least area, until at
  // most max_rects remain
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < rects.size() && !merged; ++i) {
      for (size_t j = i + 1; j < rects.size() && !merged; ++j) {
        if (Overlap(rects[i], rects[j])) {
          rects[i] = UnionRect(rects[i], rects[j]);
          rects.erase(rects.begin() + static_cast<long>(j));
          merged = true;
        }
      }
    }
    if (!merged && rects.size() > max_rects) {
      size_t bi = 0, bj = 1;
      long long best = -1;
      for (size_t i = 0; i < rects.size(); ++i) {
        for (size_t j = i + 1; j < rects.size(); ++j) {
          const long long added =
              Area(UnionRect(rects[i], rects[j])) - Area(rects[i]) - Area(rects[j]);
          if (best < 0 || added < best) {
            best = added;
            bi = i;
            bj = j;
          }
        }
      }
      rects[bi] = UnionRect(rects[bi], rects[bj]);
      rects.erase(rects.begin() + static_cast<long>(bj));
      merged = true;
    }
  }
  return rects;
}

}  // namespace qscope::render
