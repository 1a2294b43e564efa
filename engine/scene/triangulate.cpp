#include "engine/scene/triangulate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mirage {

namespace {

using Node = TriangulateScratch::Node;
constexpr uint32_t kNone = UINT32_MAX;

// Twice the signed area of (a, b, c): positive for a left (counter-clockwise) turn.
double area2(const Node& a, const Node& b, const Node& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool same_point(const Node& a, const Node& b) { return a.x == b.x && a.y == b.y; }

// The rings live in scratch.nodes, linked by index (the vector grows while holes are bridged).
class Clipper {
public:
    Clipper(TriangulateScratch& s, std::vector<uint32_t>& out, double eps, bool flip)
        : n_(s.nodes), out_(out), eps_(eps), flip_(flip) {}

    // Set when the outer ring had to be reversed, so triangles keep the input's winding.
    void set_flip(bool flip) { flip_ = flip; }

    // Appends a ring of points[first, end) (projected with `proj`), oriented counter-clockwise
    // (outer) or clockwise (hole), without consecutive duplicates. Returns a node of the ring,
    // or kNone if fewer than three distinct points or no area remain.
    template <class Proj>
    uint32_t add_ring(std::span<const Vec3f> points, uint32_t first, uint32_t end, bool ccw, Proj proj, bool* reversed) {
        const uint32_t base = static_cast<uint32_t>(n_.size());
        for (uint32_t i = first; i < end; ++i) {
            Node nd{};
            proj(points[i], nd.x, nd.y);
            nd.index = i;
            if (n_.size() > base && same_point(n_.back(), nd)) continue;
            n_.push_back(nd);
        }
        while (n_.size() - base > 1 && same_point(n_.back(), n_[base])) n_.pop_back();
        const uint32_t count = static_cast<uint32_t>(n_.size()) - base;
        if (count < 3) {
            n_.resize(base);
            return kNone;
        }
        double area = 0;
        for (uint32_t i = 0; i < count; ++i) {
            const Node& a = n_[base + i];
            const Node& b = n_[base + (i + 1) % count];
            area += a.x * b.y - b.x * a.y;
        }
        if (!(std::fabs(area) > eps_)) {
            n_.resize(base);
            return kNone;
        }
        const bool reverse = (area > 0) != ccw;
        if (reversed) *reversed = reverse;
        for (uint32_t i = 0; i < count; ++i) {
            const uint32_t next = base + (i + 1) % count, prev = base + (i + count - 1) % count;
            n_[base + i].next = reverse ? prev : next;
            n_[base + i].prev = reverse ? next : prev;
        }
        return base;
    }

    // Strictly convex (every turn left by more than eps, edge directions turning once): a fan is
    // then a valid triangulation. Sign changes of dx and dy along the boundary reject stars.
    bool strictly_convex(uint32_t start) const {
        int x_changes = 0, y_changes = 0;
        double last_dx = 0, last_dy = 0, first_dx = 0, first_dy = 0;
        uint32_t i = start;
        do {
            const Node& a = n_[i];
            const Node& b = n_[a.next];
            if (!(area2(n_[a.prev], a, b) > eps_)) return false;
            const double dx = b.x - a.x, dy = b.y - a.y;
            if (dx != 0) {
                if (last_dx != 0 && (dx > 0) != (last_dx > 0)) ++x_changes;
                if (first_dx == 0) first_dx = dx;
                last_dx = dx;
            }
            if (dy != 0) {
                if (last_dy != 0 && (dy > 0) != (last_dy > 0)) ++y_changes;
                if (first_dy == 0) first_dy = dy;
                last_dy = dy;
            }
            i = a.next;
        } while (i != start);
        if (first_dx != 0 && (first_dx > 0) != (last_dx > 0)) ++x_changes;
        if (first_dy != 0 && (first_dy > 0) != (last_dy > 0)) ++y_changes;
        return x_changes <= 2 && y_changes <= 2;
    }

    void fan(uint32_t start) {
        const uint32_t apex = start;
        for (uint32_t i = n_[apex].next; n_[i].next != apex; i = n_[i].next) emit(apex, i, n_[i].next);
    }

    // Splices the hole ring (at its rightmost node) into the ring of `outer`; false if no
    // visible outer vertex was found (the hole is outside or degenerate), leaving it out.
    bool bridge(uint32_t hole, uint32_t outer) {
        const uint32_t p = bridge_vertex(hole, outer);
        if (p == kNone) return false;
        const uint32_t m = hole;
        const uint32_t p_next = n_[p].next, m_prev = n_[m].prev;
        const uint32_t p2 = static_cast<uint32_t>(n_.size());
        n_.push_back(n_[p]);
        const uint32_t m2 = static_cast<uint32_t>(n_.size());
        n_.push_back(n_[m]);
        // ... p -> m -> (hole) -> m_prev -> m2 -> p2 -> p_next ...
        n_[p].next = m;
        n_[m].prev = p;
        n_[m_prev].next = m2;
        n_[m2].prev = m_prev;
        n_[m2].next = p2;
        n_[p2].prev = m2;
        n_[p2].next = p_next;
        n_[p_next].prev = p2;
        return true;
    }

    // Ear clipping with bounded fallbacks; every step removes one node.
    void clip(uint32_t start) {
        uint32_t remaining = 0;
        double area = 0;  // twice the signed area still to cover
        uint32_t i = start;
        do {
            ++remaining;
            area += n_[i].x * n_[n_[i].next].y - n_[n_[i].next].x * n_[i].y;
            i = n_[i].next;
        } while (i != start);
        uint32_t cur = start, stalled = 0;
        while (remaining > 3) {
            // What is left encloses nothing (an antenna or a doubled path of a self-touching
            // loop): any triangle of it would lie outside the polygon.
            if (!(area > eps_)) return;
            if (is_ear(cur)) {
                const uint32_t next = n_[cur].next;
                area -= area2(n_[n_[cur].prev], n_[cur], n_[next]);
                emit(n_[cur].prev, cur, next);
                unlink(cur);
                --remaining;
                cur = next;
                stalled = 0;
                continue;
            }
            cur = n_[cur].next;
            if (++stalled < remaining) continue;
            // A full cycle without an ear (degenerate or self-intersecting input): drop a flat
            // vertex (no area lost), else force a convex corner, else fan what is left.
            stalled = 0;
            uint32_t flat = kNone, convex = kNone;
            uint32_t j = cur;
            do {
                const double a = area2(n_[n_[j].prev], n_[j], n_[n_[j].next]);
                if (std::fabs(a) <= eps_) {
                    flat = j;
                    break;
                }
                if (a > eps_ && convex == kNone) convex = j;
                j = n_[j].next;
            } while (j != cur);
            const uint32_t victim = flat != kNone ? flat : convex;
            if (victim == kNone) {
                fan(cur);
                return;
            }
            area -= area2(n_[n_[victim].prev], n_[victim], n_[n_[victim].next]);
            if (victim == convex) emit(n_[victim].prev, victim, n_[victim].next);
            cur = n_[victim].next;
            unlink(victim);
            --remaining;
        }
        emit(n_[cur].prev, cur, n_[cur].next);
    }

private:
    void unlink(uint32_t i) {
        n_[n_[i].prev].next = n_[i].next;
        n_[n_[i].next].prev = n_[i].prev;
    }

    void emit(uint32_t a, uint32_t b, uint32_t c) {
        if (!(area2(n_[a], n_[b], n_[c]) > eps_)) return;  // zero-area (or NaN) triangle
        if (flip_) std::swap(b, c);
        out_.push_back(n_[a].index);
        out_.push_back(n_[b].index);
        out_.push_back(n_[c].index);
    }

    static bool in_triangle(const Node& a, const Node& b, const Node& c, const Node& p) {
        return area2(a, b, p) >= 0 && area2(b, c, p) >= 0 && area2(c, a, p) >= 0;
    }

    // b is an ear: a convex corner whose triangle holds no reflex or flat vertex (boundary
    // included), and no other copy of a corner (bridges and self-touching loops repeat points)
    // has an edge leaving into the triangle's interior.
    bool is_ear(uint32_t b) const {
        const Node& nb = n_[b];
        const Node& na = n_[nb.prev];
        const Node& nc = n_[nb.next];
        if (!(area2(na, nb, nc) > eps_)) return false;
        const double x0 = std::min({na.x, nb.x, nc.x}), x1 = std::max({na.x, nb.x, nc.x});
        const double y0 = std::min({na.y, nb.y, nc.y}), y1 = std::max({na.y, nb.y, nc.y});
        // The wedge of the triangle at its corner (from, at, to), open.
        auto enters = [](const Node& from, const Node& at, const Node& to, const Node& q) {
            return area2(from, at, q) > 0 && area2(at, to, q) > 0;
        };
        for (uint32_t p = nc.next; p != nb.prev; p = n_[p].next) {
            const Node& np = n_[p];
            if (np.x < x0 || np.x > x1 || np.y < y0 || np.y > y1) continue;
            const Node& q0 = n_[np.prev];
            const Node& q1 = n_[np.next];
            if (same_point(np, na)) {
                if (enters(nc, na, nb, q0) || enters(nc, na, nb, q1)) return false;
                continue;
            }
            if (same_point(np, nb)) {
                if (enters(na, nb, nc, q0) || enters(na, nb, nc, q1)) return false;
                continue;
            }
            if (same_point(np, nc)) {
                if (enters(nb, nc, na, q0) || enters(nb, nc, na, q1)) return false;
                continue;
            }
            if (area2(q0, np, q1) > eps_) continue;
            if (in_triangle(na, nb, nc, np)) return false;
        }
        return true;
    }

    // The diagonal a-b starts into the polygon's interior at a.
    bool locally_inside(uint32_t a, const Node& b) const {
        const Node& na = n_[a];
        const Node& prev = n_[na.prev];
        const Node& next = n_[na.next];
        if (area2(prev, na, next) >= 0) return area2(na, next, b) > 0 && area2(prev, na, b) > 0;
        return area2(na, next, b) > 0 || area2(prev, na, b) > 0;
    }

    // The outer vertex the hole's rightmost vertex m can see: cast a ray towards +x, take the
    // nearest edge it hits, then the vertex of that edge or, if ring vertices lie in the
    // triangle (m, hit, vertex), the one at the smallest angle to the ray.
    uint32_t bridge_vertex(uint32_t hole, uint32_t outer) const {
        const Node& m = n_[hole];
        double best = std::numeric_limits<double>::infinity();
        uint32_t cand = kNone;
        bool on_vertex = false;
        uint32_t a = outer;
        do {
            const Node& na = n_[a];
            const Node& nb = n_[na.next];
            if (na.y != nb.y && m.y >= std::min(na.y, nb.y) && m.y <= std::max(na.y, nb.y)) {
                const double x = na.x + (m.y - na.y) * (nb.x - na.x) / (nb.y - na.y);
                if (x >= m.x && x < best) {
                    best = x;
                    on_vertex = true;
                    if (x == na.x && m.y == na.y) cand = a;
                    else if (x == nb.x && m.y == nb.y) cand = na.next;
                    else {
                        cand = na.x > nb.x ? a : na.next;
                        on_vertex = false;
                    }
                }
            }
            a = na.next;
        } while (a != outer);
        if (cand == kNone) return kNone;
        if (!on_vertex) {
            const Node hit{best, m.y, 0, 0, 0};
            const Node& c = n_[cand];
            double best_tan = std::numeric_limits<double>::infinity(), best_dist = best_tan;
            uint32_t p = outer;
            do {
                const Node& np = n_[p];
                if (p != cand && np.x > m.x && !same_point(np, c) &&
                    (in_triangle(m, hit, c, np) || in_triangle(m, c, hit, np)) && locally_inside(p, m)) {
                    const double t = std::fabs(np.y - m.y) / (np.x - m.x);
                    const double d = (np.x - m.x) * (np.x - m.x) + (np.y - m.y) * (np.y - m.y);
                    if (t < best_tan || (t == best_tan && d < best_dist)) {
                        best_tan = t;
                        best_dist = d;
                        cand = p;
                    }
                }
                p = np.next;
            } while (p != outer);
        }
        // Earlier bridges duplicate vertices: take the copy whose corner opens towards m.
        const Node target = n_[cand];
        uint32_t p = outer;
        do {
            if (same_point(n_[p], target) && locally_inside(p, m)) return p;
            p = n_[p].next;
        } while (p != outer);
        return cand;
    }

    std::vector<Node>& n_;
    std::vector<uint32_t>& out_;
    double eps_;
    bool flip_;
};

}  // namespace

uint32_t triangulate(std::span<const Vec3f> points, std::span<const uint32_t> loop_ends,
                     TriangulateScratch& scratch, std::vector<uint32_t>& out) {
    if (loop_ends.empty()) return 0;
    const uint32_t used = loop_ends.back();
    if (used > points.size()) return 0;
    for (size_t i = 1; i < loop_ends.size(); ++i)
        if (loop_ends[i] < loop_ends[i - 1]) return 0;
    const uint32_t outer_end = loop_ends[0];
    if (outer_end < 3) return 0;
    for (uint32_t i = 0; i < used; ++i)
        if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z)) return 0;

    // Newell normal of the outer loop: its dominant axis is dropped, its sign orients the
    // projection so the outer loop runs counter-clockwise in 2D.
    double nx = 0, ny = 0, nz = 0;
    for (uint32_t i = 0; i < outer_end; ++i) {
        const Vec3f& a = points[i];
        const Vec3f& b = points[(i + 1) % outer_end];
        nx += (double(a.y) - b.y) * (double(a.z) + b.z);
        ny += (double(a.z) - b.z) * (double(a.x) + b.x);
        nz += (double(a.x) - b.x) * (double(a.y) + b.y);
    }
    const double ax = std::fabs(nx), ay = std::fabs(ny), az = std::fabs(nz);
    if (!(ax + ay + az > 0)) return 0;
    int axis = az >= ax && az >= ay ? 2 : (ax >= ay ? 0 : 1);
    const bool positive = (axis == 0 ? nx : axis == 1 ? ny : nz) > 0;
    // Relative to the first point, so areas of a polygon far from the origin keep their digits.
    const Vec3f o = points[0];
    auto proj = [axis, positive, o](const Vec3f& p, double& x, double& y) {
        const double dx = double(p.x) - o.x, dy = double(p.y) - o.y, dz = double(p.z) - o.z;
        const double u = axis == 0 ? dy : axis == 1 ? dz : dx;
        const double v = axis == 0 ? dz : axis == 1 ? dx : dy;
        x = positive ? u : v;
        y = positive ? v : u;
    };

    // Tolerance for "zero area", relative to the outer loop's projected extent.
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (uint32_t i = 0; i < outer_end; ++i) {
        double x, y;
        proj(points[i], x, y);
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    const double diag2 = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0);
    const double eps = 1e-12 * diag2;

    scratch.nodes.clear();
    scratch.holes.clear();
    const size_t before = out.size();
    Clipper clip(scratch, out, eps, false);
    bool reversed = false;
    const uint32_t outer = clip.add_ring(points, 0, outer_end, true, proj, &reversed);
    if (outer == kNone) return 0;
    clip.set_flip(reversed);
    for (size_t h = 1; h < loop_ends.size(); ++h) {
        const uint32_t ring = clip.add_ring(points, loop_ends[h - 1], loop_ends[h], false, proj, nullptr);
        if (ring == kNone) continue;
        uint32_t right = ring, i = ring;
        do {
            const Node& nd = scratch.nodes[i];
            const Node& r = scratch.nodes[right];
            if (nd.x > r.x || (nd.x == r.x && nd.y > r.y)) right = i;
            i = nd.next;
        } while (i != ring);
        scratch.holes.push_back(right);
    }

    if (scratch.holes.empty() && clip.strictly_convex(outer)) {
        clip.fan(outer);
    } else {
        // Holes further right first, so each bridge sees the holes bridged before it.
        std::sort(scratch.holes.begin(), scratch.holes.end(),
                  [&](uint32_t a, uint32_t b) { return scratch.nodes[a].x > scratch.nodes[b].x; });
        for (uint32_t h : scratch.holes) clip.bridge(h, outer);
        clip.clip(outer);
    }
    return static_cast<uint32_t>((out.size() - before) / 3);
}

bool has_area(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
    const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
    const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double l2 = nx * nx + ny * ny + nz * nz;
    return l2 > 0 && std::isfinite(l2);
}

void GroupTriangulator::triangulate(const Group& g, std::vector<GroupTriangle>& out) {
    const uint32_t nv = g.vertex_count(), s = g.layout.stride();
    if (s == 0) return;
    // Every position reference must name an existing vector (the reader guarantees it for what
    // it reads; a database built otherwise might not).
    for (uint32_t v = 0; v < nv; ++v)
        if (g.vertices[size_t(v) * s] >= g.vectors.size()) return;
    auto position = [&](uint32_t v) { return g.vectors[g.vertices[size_t(v) * s]]; };
    auto add = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t material) {
        if (has_area(position(a), position(b), position(c))) out.push_back(GroupTriangle{{a, b, c}, material});
    };
    for (const Polygon& p : g.polygons) {
        if (p.loop_count == 0 || size_t(p.first_loop) + p.loop_count > g.loop_ends.size()) continue;
        const uint32_t begin = p.first_loop ? g.loop_ends[p.first_loop - 1] : 0;
        const uint32_t end = g.loop_ends[p.first_loop + p.loop_count - 1];
        if (end > g.indices.size() || begin >= end) continue;
        bool ok = true;
        for (uint32_t i = begin; i < end && ok; ++i) ok = g.indices[i] < nv;
        if (!ok) continue;
        const uint32_t* idx = g.indices.data() + begin;
        const uint32_t outer = g.loop_ends[p.first_loop] - begin;
        if (p.kind == PolygonKind::strip) {
            for (uint32_t i = 0; i + 2 < outer; ++i) {
                if (i % 2) add(idx[i + 1], idx[i], idx[i + 2], p.material);
                else add(idx[i], idx[i + 1], idx[i + 2], p.material);
            }
            continue;
        }
        if (p.kind == PolygonKind::fan) {
            for (uint32_t i = 1; i + 1 < outer; ++i) add(idx[0], idx[i], idx[i + 1], p.material);
            continue;
        }
        if (p.loop_count == 1 && outer == 3) {
            add(idx[0], idx[1], idx[2], p.material);
            continue;
        }
        points_.clear();
        for (uint32_t i = begin; i < end; ++i) points_.push_back(position(g.indices[i]));
        loop_ends_.clear();
        for (uint32_t l = 0; l < p.loop_count; ++l) loop_ends_.push_back(g.loop_ends[p.first_loop + l] - begin);
        local_.clear();
        mirage::triangulate(points_, loop_ends_, scratch_, local_);
        for (size_t t = 0; t + 2 < local_.size(); t += 3) add(idx[local_[t]], idx[local_[t + 1]], idx[local_[t + 2]], p.material);
    }
}

}  // namespace mirage
