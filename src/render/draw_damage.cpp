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

long long Area(PixelRect r) {
  return r.Empty() ? 0 : static_cast<long long>(r.x1 - r.x0) * (r.y1 - r.y0);
}
bool Overlap(PixelRect a, PixelRect b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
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

bool DrawDamage::Command::SameState(const Command& o) const {
  return clip.x == o.clip.x && clip.y == o.clip.y && clip.z == o.clip.z && clip.w == o.clip.w &&
         texture == o.texture && generation == o.generation;
}

namespace {
// The pixels triangles with these corners can touch (a pixel wider each side), inside `scissor`.
PixelRect BoxOf(const ImDrawVert* corners, size_t n, PixelRect scissor) {
  float x0 = FLT_MAX, y0 = FLT_MAX, x1 = -FLT_MAX, y1 = -FLT_MAX;
  for (size_t k = 0; k < n; ++k) {
    x0 = std::min(x0, corners[k].pos.x);
    y0 = std::min(y0, corners[k].pos.y);
    x1 = std::max(x1, corners[k].pos.x);
    y1 = std::max(y1, corners[k].pos.y);
  }
  if (x0 > x1) return {};
  const auto clamp = [](float f, int lo, int hi) {
    return static_cast<int>(std::clamp(f, static_cast<float>(lo), static_cast<float>(hi)));
  };
  return {clamp(std::floor(x0) - 1, scissor.x0, scissor.x1),
          clamp(std::floor(y0) - 1, scissor.y0, scissor.y1),
          clamp(std::ceil(x1) + 1, scissor.x0, scissor.x1),
          clamp(std::ceil(y1) + 1, scissor.y0, scissor.y1)};
}
bool SameCorner(const ImDrawVert& a, const ImDrawVert& b) {
  return std::memcmp(&a, &b, sizeof(ImDrawVert)) == 0;
}
}  // namespace

void DrawDamage::Capture(const ImDrawList& list, int width, int height, List* out) {
  List& l = *out;  // clear() below keeps the buffers of an earlier frame's list
  l.owner = list._OwnerName ? list._OwnerName : "";
  l.bounds = {};
  l.has_callback = false;
  l.commands.clear();
  l.commands.reserve(list.CmdBuffer.Size);
  // never shrunk, so an unchanged list reuses it without clearing it
  if (l.corners.size() < static_cast<size_t>(list.IdxBuffer.Size))
    l.corners.resize(list.IdxBuffer.Size);
  ImDrawVert* corners = l.corners.data();
  size_t used = 0;
  const size_t vertices = static_cast<size_t>(list.VtxBuffer.Size);
  for (const ImDrawCmd& c : list.CmdBuffer) {
    if (c.UserCallback) l.has_callback = true;
    if (c.ElemCount == 0 && !c.UserCallback) continue;  // draws nothing
    Command cmd{c.ClipRect, c.TextureId, TextureContentGeneration(c.TextureId),
                used,       0,           ScissorPixels(c.ClipRect, width, height),
                {}};
    // the triangles' corners in drawing order, wherever the buffers keep them
    const ImDrawIdx* idx = list.IdxBuffer.Data + c.IdxOffset;
    const ImDrawVert* vtx = list.VtxBuffer.Data + c.VtxOffset;
    for (unsigned k = 0; k < c.ElemCount; ++k) {
      if (c.VtxOffset + idx[k] < vertices) corners[used++] = vtx[idx[k]];
    }
    cmd.count = used - cmd.begin;
    // what the command can touch: its triangles' box in its scissor (windows' clip
    // rectangles often span the display); a callback may draw anywhere
    cmd.box = c.UserCallback ? cmd.scissor : BoxOf(corners + cmd.begin, cmd.count, cmd.scissor);
    l.bounds = UnionRect(l.bounds, cmd.box);
    l.commands.push_back(cmd);
  }
}

void DrawDamage::AddChanges(const List& now, const List& before, std::vector<PixelRect>* damage) {
  const auto add = [damage](PixelRect r) {
    if (!r.Empty()) damage->push_back(r);
  };
  if (now.commands.size() != before.commands.size()) {
    add(now.bounds);
    add(before.bounds);
    return;
  }
  for (size_t i = 0; i < now.commands.size(); ++i) {
    const Command& a = now.commands[i];
    const Command& b = before.commands[i];
    if (!a.SameState(b)) {
      add(a.box);
      add(b.box);
      continue;
    }
    const ImDrawVert* va = now.corners.data() + a.begin;
    const ImDrawVert* vb = before.corners.data() + b.begin;
    if (a.count == b.count && std::memcmp(va, vb, a.count * sizeof(ImDrawVert)) == 0) continue;
    // the triangles before the first and after the last difference are the same, drawn in the
    // same order: only the triangles between can change pixels (ImGui puts a whole window's
    // text and widgets in one command; a changed label damages the label, not the window)
    const size_t n = std::min(a.count, b.count);
    size_t head = 0;
    while (head < n && SameCorner(va[head], vb[head])) ++head;
    head -= head % 3;
    size_t tail = 0;
    while (tail < n - head && SameCorner(va[a.count - 1 - tail], vb[b.count - 1 - tail])) ++tail;
    tail -= tail % 3;
    add(BoxOf(va + head, a.count - head - tail, a.scissor));
    add(BoxOf(vb + head, b.count - head - tail, b.scissor));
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
      AddChanges(l, p, &damage);
    }
    for (size_t j = 0; j < previous_.size(); ++j)
      if (!matched[j]) add(previous_[j].bounds);  // gone
  }
  if (everything) damage = {all};
  damage = MergeRects(std::move(damage), kMaxDamageRects);
  // rectangles that fill most of their bounding box cost more as several (a command is
  // submitted once per rectangle it meets, its triangles sorted among them) than the few
  // pixels more of the box
  if (damage.size() > 1) {
    PixelRect box;
    long long area = 0;
    for (const PixelRect& r : damage) {
      box = UnionRect(box, r);
      area += Area(r);
    }
    if (area >= 0.75 * static_cast<double>(Area(box))) damage = {box};
  }
  previous_.swap(spare_);
  width_ = width;
  height_ = height;
  valid_ = true;
  return damage;
}

void DrawDamage::ClipTo(ImDrawData* draw_data, const std::vector<PixelRect>& rects, int width,
                        int height) {
  // whole pixels, so that the backend's truncation covers exactly the intersection; a command
  // over several rectangles is repeated, once per rectangle (they do not overlap), each time
  // with only its triangles that can reach a pixel centre there (llvmpipe's cost is per
  // triangle submitted, scissored or not). The kept indices go after the list's own.
  ImVector<ImDrawCmd> clipped;
  std::vector<ImDrawIdx> kept;
  for (int n = 0; n < draw_data->CmdListsCount; ++n) {
    ImDrawList& list = *draw_data->CmdLists[n];
    ImVector<ImDrawCmd>& commands = list.CmdBuffer;
    clipped.resize(0);
    kept.clear();
    const int own_indices = list.IdxBuffer.Size;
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
        const size_t first = kept.size();
        for (unsigned k = 0; k + 2 < c.ElemCount; k += 3) {
          const ImDrawIdx* t = list.IdxBuffer.Data + c.IdxOffset + k;
          const ImVec2 a = list.VtxBuffer.Data[c.VtxOffset + t[0]].pos;
          const ImVec2 b = list.VtxBuffer.Data[c.VtxOffset + t[1]].pos;
          const ImVec2 d = list.VtxBuffer.Data[c.VtxOffset + t[2]].pos;
          // its box meets the rectangle grown by a pixel (sub-pixel snapping)
          if (std::max({a.x, b.x, d.x}) < i.x0 - 1 || std::min({a.x, b.x, d.x}) > i.x1 + 1 ||
              std::max({a.y, b.y, d.y}) < i.y0 - 1 || std::min({a.y, b.y, d.y}) > i.y1 + 1)
            continue;
          kept.insert(kept.end(), t, t + 3);
        }
        if (kept.size() == first) continue;
        ImDrawCmd part = c;
        part.ClipRect = ImVec4(static_cast<float>(i.x0), static_cast<float>(i.y0),
                               static_cast<float>(i.x1), static_cast<float>(i.y1));
        part.IdxOffset = static_cast<unsigned>(own_indices + first);
        part.ElemCount = static_cast<unsigned>(kept.size() - first);
        clipped.push_back(part);
      }
    }
    list.IdxBuffer.resize(own_indices + static_cast<int>(kept.size()));
    std::copy(kept.begin(), kept.end(), list.IdxBuffer.Data + own_indices);
    commands.swap(clipped);
  }
}

namespace {

// The union of `rects` on a grid of kDamageTile-pixel cells (cut to the rectangles' bounding
// box): which cells it meets, and that set as rectangles that do not overlap, rows of cells
// first, then rows with the same runs joined into one rectangle.
struct CellSet {
  PixelRect box;
  int cols = 0, rows = 0;
  std::vector<uint8_t> cells;

  explicit CellSet(const std::vector<PixelRect>& rects) {
    for (const PixelRect& r : rects) box = UnionRect(box, r);
    box.x0 = box.x0 / kDamageTile * kDamageTile;
    box.y0 = box.y0 / kDamageTile * kDamageTile;
    cols = (box.x1 - box.x0 + kDamageTile - 1) / kDamageTile;
    rows = (box.y1 - box.y0 + kDamageTile - 1) / kDamageTile;
    cells.assign(static_cast<size_t>(cols) * rows, 0);
    for (const PixelRect& r : rects) Mark(r);
  }
  void Mark(PixelRect r) {
    if (r.Empty()) return;
    const int c0 = (r.x0 - box.x0) / kDamageTile, c1 = (r.x1 - 1 - box.x0) / kDamageTile;
    const int r0 = (r.y0 - box.y0) / kDamageTile, r1 = (r.y1 - 1 - box.y0) / kDamageTile;
    for (int y = r0; y <= r1; ++y)
      std::fill_n(&cells[static_cast<size_t>(y) * cols + c0], c1 - c0 + 1, 1);
  }
  PixelRect Pixels(int c0, int r0, int c1, int r1) const {  // cells [c0, c1) x [r0, r1)
    return {box.x0 + c0 * kDamageTile, box.y0 + r0 * kDamageTile,
            std::min(box.x1, box.x0 + c1 * kDamageTile),
            std::min(box.y1, box.y0 + r1 * kDamageTile)};
  }
  std::vector<PixelRect> Rects() const {
    struct Open {
      int c0, c1, r0;
    };
    std::vector<PixelRect> out;
    std::vector<Open> open, next;
    for (int y = 0; y <= rows; ++y) {
      next.clear();
      for (int x = 0; y < rows && x < cols;) {
        if (!cells[static_cast<size_t>(y) * cols + x]) {
          ++x;
          continue;
        }
        const int c0 = x;
        while (x < cols && cells[static_cast<size_t>(y) * cols + x]) ++x;
        next.push_back({c0, x, y});
      }
      // a run that matches one of the previous row continues its rectangle
      for (Open& n : next) {
        for (const Open& o : open)
          if (o.c0 == n.c0 && o.c1 == n.c1) n.r0 = o.r0;
      }
      for (const Open& o : open) {
        const bool continued = std::any_of(
            next.begin(), next.end(), [&](const Open& n) { return n.c0 == o.c0 && n.c1 == o.c1; });
        if (!continued) out.push_back(Pixels(o.c0, o.r0, o.c1, y));
      }
      open.swap(next);
    }
    return out;
  }
};

}  // namespace

std::vector<PixelRect> MergeRects(std::vector<PixelRect> rects, size_t max_rects) {
  // the union's cells: overlapping rectangles must not both be drawn (commands split over
  // them would blend a pixel twice)
  rects.erase(std::remove_if(rects.begin(), rects.end(), [](PixelRect r) { return r.Empty(); }),
              rects.end());
  if (rects.size() <= 1) return rects;
  rects = CellSet(rects).Rects();
  // too many: the pair whose bounding box adds the least area joins (and whatever that box
  // then overlaps), until at most max_rects remain; every join removes one
  max_rects = std::max<size_t>(1, max_rects);
  for (bool merged = rects.size() > max_rects; merged;) {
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
