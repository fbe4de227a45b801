// movingai_to_rube: converts a Moving AI grid map (.map) into a R.U.B.E.
// (b2dJson) level: one static body "map" whose blocked cells, merged into
// rectangles (row runs joined with the identical runs of the rows below),
// are box polygon fixtures, and a clockwise loop chain fixture "boundary"
// around the map (its normals face inward, so it holds bodies inside). One cell is one world unit; the map is
// flipped vertically so that y points up (cell (x, y) of the file covers [x, x+1] x [H-y-1, H-y]) and the
// picture looks like the file.
//
//   movingai_to_rube MAP.map OUT.json
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "navcore/io/movingai.h"

namespace {

struct Rect {
  int x0, x1, y0, y1;  // cells [x0, x1) x [y0, y1) of the file (y down)
};

// Greedy merge: every maximal run of blocked cells in a row, extended down
// while the next row has exactly the same run. Covers each blocked cell once.
std::vector<Rect> merge_blocked(const navcore::GridMap& g) {
  std::vector<Rect> done, open;
  for (int y = 0; y <= g.height; ++y) {
    std::vector<Rect> runs;
    for (int x = 0; y < g.height && x < g.width;) {
      if (!g.is_blocked(x, y)) {
        ++x;
        continue;
      }
      int end = x;
      while (end < g.width && g.is_blocked(end, y)) ++end;
      runs.push_back({x, end, y, y + 1});
      x = end;
    }
    std::vector<Rect> next;
    for (Rect r : runs) {
      bool extended = false;
      for (Rect& o : open) {
        if (o.x0 == r.x0 && o.x1 == r.x1 && o.y1 == y) {
          o.y1 = y + 1;
          next.push_back(o);
          o.x0 = o.x1;  // consumed
          extended = true;
          break;
        }
      }
      if (!extended) next.push_back(r);
    }
    for (const Rect& o : open)
      if (o.x0 != o.x1) done.push_back(o);
    open = std::move(next);
  }
  return done;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: movingai_to_rube MAP.map OUT.json\n");
    return 2;
  }
  navcore::GridMap grid;
  if (const navcore::Status s = navcore::io::load_movingai_map(argv[1], &grid); !s) {
    std::fprintf(stderr, "movingai_to_rube: %s\n", s.message.c_str());
    return 1;
  }
  const std::vector<Rect> rects = merge_blocked(grid);
  const int h = grid.height;
  std::string out =
      "{\n  \"gravity\": 0,\n  \"body\": [\n    {\"name\": \"map\", \"type\": 0, \"position\": 0, \"angle\": "
      "0,\n";
  out += "     \"fixture\": [\n";
  // The outline runs clockwise: Box2D chains collide on the side their normals
  // point to (right of each segment), which is then the inside of the map.
  const std::string w = std::to_string(grid.width), hs = std::to_string(h);
  out += "       {\"name\": \"boundary\", \"chain\": {\"vertices\": {\"x\": [0, 0, " + w + ", " + w +
         ", 0], \"y\": [0, " + hs + ", " + hs +
         ", 0, 0]}, \"hasPrevVertex\": true, \"hasNextVertex\": true}}";
  for (const Rect& r : rects) {
    // Flip y: file rows [y0, y1) become world [h - y1, h - y0]. Counter-clockwise.
    const std::string x0 = std::to_string(r.x0), x1 = std::to_string(r.x1);
    const std::string ylo = std::to_string(h - r.y1), yhi = std::to_string(h - r.y0);
    out += ",\n       {\"polygon\": {\"vertices\": {\"x\": [" + x0 + ", " + x1 + ", " + x1 + ", " + x0 +
           "], \"y\": [" + ylo + ", " + ylo + ", " + yhi + ", " + yhi + "]}}}";
  }
  out += "\n     ]}\n  ]\n}\n";
  std::ofstream file(argv[2], std::ios::binary);
  file << out;
  if (!file) {
    std::fprintf(stderr, "movingai_to_rube: cannot write %s\n", argv[2]);
    return 1;
  }
  std::fprintf(stderr, "movingai_to_rube: %dx%d map, %zu rectangles -> %s\n", grid.width, grid.height,
               rects.size(), argv[2]);
  return 0;
}
