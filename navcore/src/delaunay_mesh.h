// delaunay_mesh.h (internal): the working triangulation behind delaunay.h.
//
// The mesh is closed with "ghost" triangles: every convex-hull edge x->y
// (interior on its left) is paired with a ghost triangle (y, x, G) whose
// third vertex is the symbolic vertex at infinity G = kGhost. With them every half-edge has a twin, the mesh
// is a triangulated sphere, and the fan of half-edges around any vertex is a single cycle h -> twin(prev(h)).
// Invariants kept by every operation:
//   * triangles are counter-clockwise, ghosts store G in slot 2, so a ghost's
//     only finite edge is its slot 0, the reversed hull edge;
//   * tw[tw[h]] == h for every half-edge;
//   * vhe[v] is some half-edge leaving v (finite vertices only);
//   * outside the constraint phase, every finite edge is locally Delaunay
//     (incircle <= 0 across it), hence the finite triangles form a Delaunay
//     triangulation (Delaunay's lemma).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "navcore/delaunay.h"
#include "navcore/status.h"
#include "navcore/types.h"

namespace navcore::detail {

inline constexpr std::uint32_t kGhost = 0xffffffffu;

inline std::uint32_t nxt(std::uint32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
inline std::uint32_t prv(std::uint32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }

/// Checks finiteness, the coordinate limit, the count and duplicates (exact
/// equality of doubles; -0 equals +0). The message names the indices.
Status validate_point_set(std::span<const Vec2> points);

class DelaunayMesh {
 public:
  /// Builds the Delaunay triangulation of validated points (validate first).
  void build(std::span<const Vec2> points);

  bool is_ghost(std::uint32_t t) const { return v[3 * t + 2] == kGhost; }
  std::uint32_t triangle_slots() const { return static_cast<std::uint32_t>(v.size() / 3); }

  /// Flips the edge of half-edge h (both triangles finite, quad convex):
  /// (a, b, c) + (b, a, d) -> t1 = (c, a, d), t2 = (d, b, c), reusing the
  /// two triangle slots, carrying the per-half-edge constraint ids.
  void flip(std::uint32_t h);

  /// Some half-edge from a to b, or kNoIndex (walks a's fan).
  std::uint32_t find_half_edge(std::uint32_t a, std::uint32_t b) const;

  /// Copies the finite part into the public form.
  void export_to(Triangulation* out) const;

  std::span<const Vec2> pts;
  std::vector<std::uint32_t> v;    ///< origin vertex per half-edge (kGhost = G)
  std::vector<std::uint32_t> tw;   ///< twin per half-edge
  std::vector<std::uint32_t> vhe;  ///< an outgoing half-edge per vertex
  /// Constraint phase only (else empty): per half-edge the constraint id or
  /// kNoIndex, and the even-odd parity of ring edges lying on it.
  std::vector<std::uint32_t> con;
  std::vector<std::uint8_t> ring_parity;
  /// All points collinear (or fewer than 3): no triangles; `line` holds the
  /// points in order along their line.
  bool collinear = false;
  std::vector<std::uint32_t> line;

 private:
  std::uint32_t new_triangle();
  void set_triangle(std::uint32_t t, std::uint32_t a, std::uint32_t b, std::uint32_t c);
  void link(std::uint32_t h, std::uint32_t g) {
    tw[h] = g;
    tw[g] = h;
  }
  void insert(std::uint32_t p);
  void split_triangle(std::uint32_t t, std::uint32_t p);
  void split_edge(std::uint32_t h, std::uint32_t p);
  void insert_outside(std::uint32_t ghost, std::uint32_t p);
  void legalize();

  std::vector<std::uint32_t> stack_;
  std::uint32_t last_ = 0;  ///< a finite triangle at the last insertion: the walk's start
  std::uint64_t rng_ = 0x9e3779b97f4a7c15ull;
};

/// Deterministic 64-bit generator (splitmix64): the same sequence on every
/// platform, unlike std::shuffle's distributions.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace navcore::detail
