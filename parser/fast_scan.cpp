#include "fast_scan.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace mirage {

namespace {

inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline bool is_ident(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || is_digit(c);
}
// True if what follows a number would not make the lexer call it malformed.
inline bool ends_number(const char* p, const char* end) { return p >= end || !(is_ident(*p) || *p == '.'); }

const double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                         1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

}  // namespace

void FastScanner::rewind(Lexer& lx, const Token& t) {
    lx.p_ = t.begin;
    lx.line_ = t.loc.line;
    lx.line_start_ = t.begin - (t.loc.column - 1);
}

void FastScanner::skip_blank(Lexer& lx) {
    const char* p = lx.p_;
    const char* end = lx.end_;
    while (p < end) {
        char c = *p;
        if (c == ' ' || c == '\t' || c == '\r') {
            ++p;
        } else if (c == '\n') {
            ++p;
            ++lx.line_;
            lx.line_start_ = p;
        } else if (c == '#') {
            const void* nl = std::memchr(p, '\n', static_cast<size_t>(end - p));
            p = nl ? static_cast<const char*>(nl) : end;
        } else {
            break;
        }
    }
    lx.p_ = p;
}

size_t FastScanner::floats(Lexer& lx, const Token& start, float* out, size_t max, size_t group) {
    return numbers(lx, start, max, group, [out](size_t i, float v) { out[i] = v; });
}

size_t FastScanner::vectors(Lexer& lx, const Token& start, Vec3f* out, size_t max) {
    return numbers(lx, start, 3 * max, 3, [out](size_t i, float v) {
        Vec3f& o = out[i / 3];
        (i % 3 == 0 ? o.x : i % 3 == 1 ? o.y : o.z) = v;
    }) / 3;
}

template <class Put>
size_t FastScanner::numbers(Lexer& lx, const Token& start, size_t max, size_t group, Put&& put) {
    rewind(lx, start);
    size_t n = 0;
    Mark committed = mark(lx);
    const char* end = lx.end_;
    while (n < max) {
        skip_blank(lx);
        const char* b = lx.p_;
        const char* q = b;
        bool neg = false;
        if (q < end && *q == '-') {
            neg = true;
            ++q;
        }
        // One pass: the mantissa (up to 15 significant digits, so it is exact in a double) and
        // the decimal scale. Clinger's fast path then converts exactly with one division or
        // multiplication when the power of ten is within 1e22; otherwise from_chars decides.
        uint64_t m = 0;
        int digits = 0, scale = 0;
        bool any = false, exact = true;
        for (; q < end && is_digit(*q); ++q) {
            any = true;
            if (m || *q != '0') ++digits;
            m = m * 10 + static_cast<uint64_t>(*q - '0');
            if (digits > 15) exact = false;
        }
        if (q < end && *q == '.') {
            for (++q; q < end && is_digit(*q); ++q) {
                any = true;
                if (m || *q != '0') ++digits;
                m = m * 10 + static_cast<uint64_t>(*q - '0');
                --scale;
                if (digits > 15) exact = false;
            }
        }
        if (!any) break;
        if (q < end && (*q == 'e' || *q == 'E')) {
            const char* r = q + 1;
            bool eneg = false;
            if (r < end && (*r == '+' || *r == '-')) eneg = *r++ == '-';
            if (r < end && is_digit(*r)) {
                int x = 0;
                for (; r < end && is_digit(*r); ++r)
                    if (x < 10000) x = x * 10 + (*r - '0');
                scale += eneg ? -x : x;
                q = r;
            }
        }
        if (!ends_number(q, end)) break;
        double v;
        if (exact && scale >= -22 && scale <= 22) {
            v = static_cast<double>(m);
            v = scale < 0 ? v / kPow10[-scale] : v * kPow10[scale];
            if (neg) v = -v;
        } else {
            auto r = std::from_chars(b, q, v);
            if (r.ec != std::errc() || r.ptr != q || !std::isfinite(v)) break;
        }
        put(n++, static_cast<float>(v));
        lx.p_ = q;
        if (n % group == 0) committed = mark(lx);
    }
    if (n % group) {
        n -= n % group;
        reset(lx, committed);
    }
    return n;
}

inline bool FastScanner::index(Lexer& lx, uint32_t limit, uint32_t& out) {
    const char* q = lx.p_;
    const char* end = lx.end_;
    uint64_t v = 0;
    const char* b = q;
    while (q < end && is_digit(*q) && v < (1ull << 40)) v = v * 10 + static_cast<uint64_t>(*q++ - '0');
    if (q == b || !ends_number(q, end) || v >= limit) return false;
    out = static_cast<uint32_t>(v);
    lx.p_ = q;
    return true;
}

bool FastScanner::keyword(Lexer& lx, std::string_view w) {
    const char* q = lx.p_;
    if (static_cast<size_t>(lx.end_ - q) < w.size() || std::memcmp(q, w.data(), w.size()) != 0) return false;
    q += w.size();
    if (q < lx.end_ && is_ident(*q)) return false;
    lx.p_ = q;
    return true;
}

size_t FastScanner::indices(Lexer& lx, const Token& start, uint32_t limit, BulkVector<uint32_t>& out) {
    rewind(lx, start);
    size_t n = 0;
    for (;;) {
        skip_blank(lx);
        uint32_t v;
        if (!index(lx, limit, v)) break;
        out.push_back(v);
        ++n;
    }
    return n;
}

size_t FastScanner::vertices(Lexer& lx, const Token& start, uint32_t limit, const VertexLayout& layout,
                             BulkVector<uint32_t>& out) {
    rewind(lx, start);
    const uint32_t stride = layout.stride();
    uint32_t slots[96];  // a layout has at most 85 slots
    size_t n = 0;
    for (;;) {
        skip_blank(lx);
        Mark m = mark(lx);
        if (!keyword(lx, "v")) break;
        uint32_t k = 0;
        bool ok = true;
        auto ref = [&]() {
            skip_blank(lx);
            if (ok && !index(lx, limit, slots[k++])) ok = false;
        };
        auto try_kw = [&](std::string_view w) {
            skip_blank(lx);
            return ok && keyword(lx, w);
        };
        ref();
        if (layout.normal) {
            if (!try_kw("n")) ok = false;
            ref();
        }
        if (layout.deriv) {
            if (!try_kw("d")) ok = false;
            for (int i = 0; i < layout.deriv; ++i) ref();
        }
        for (int t = 0; t < layout.tex; ++t) {
            if (!try_kw("t")) ok = false;
            ref();
            if (layout.tex_bump) {
                ref();
                ref();
            }
        }
        for (int i = 0; i < layout.motion; ++i) {
            if (!try_kw("m")) ok = false;
            ref();
        }
        for (int i = 0; i < layout.user; ++i) {
            if (!try_kw("u")) ok = false;
            ref();
        }
        // The vertex must end here: the next word is another vertex or a polygon, never more
        // references (a different layout) or a flag. Anything else goes to the general path.
        skip_blank(lx);
        if (ok && lx.p_ < lx.end_) {
            const char* q = lx.p_;
            const char* e = q;
            while (e < lx.end_ && is_ident(*e)) ++e;
            std::string_view next(q, static_cast<size_t>(e - q));
            if (next == "n" || next == "d" || next == "t" || next == "m" || next == "u" || next == "cusp" ||
                next == "conic" || next == "corner" || next == "dart" || is_digit(*q) || *q == '-')
                ok = false;
        }
        if (!ok || k != stride) {
            reset(lx, m);
            break;
        }
        out.insert(out.end(), slots, slots + stride);
        ++n;
    }
    return n;
}

size_t FastScanner::polygons(Lexer& lx, const Token& start, std::string_view material_text, uint32_t material,
                             uint32_t limit, Group& g) {
    rewind(lx, start);
    size_t n = 0;
    for (;;) {
        skip_blank(lx);
        Mark m = mark(lx);
        PolygonKind kind;
        if (keyword(lx, "c") || keyword(lx, "cp")) kind = PolygonKind::convex;
        else if (keyword(lx, "p")) kind = PolygonKind::concave;
        else break;
        skip_blank(lx);
        if (lx.p_ < lx.end_ && *lx.p_ == '"') {
            const char* q = lx.p_ + 1;
            if (static_cast<size_t>(lx.end_ - q) <= material_text.size() ||
                std::memcmp(q, material_text.data(), material_text.size()) != 0 || q[material_text.size()] != '"') {
                reset(lx, m);
                break;
            }
            lx.p_ = q + material_text.size() + 1;
        }
        size_t first = g.indices.size();
        for (;;) {
            skip_blank(lx);
            uint32_t v;
            if (!index(lx, limit, v)) break;
            g.indices.push_back(v);
        }
        // A hole, an out-of-range index or too few vertices: the general path handles this one.
        bool ok = g.indices.size() - first >= 3 && (lx.p_ >= lx.end_ || !is_digit(*lx.p_));
        if (ok && lx.p_ < lx.end_ && *lx.p_ != '-') {
            const char* q = lx.p_;
            if (static_cast<size_t>(lx.end_ - q) >= 4 && std::memcmp(q, "hole", 4) == 0) ok = false;
        } else if (ok && lx.p_ < lx.end_) {
            ok = false;
        }
        if (!ok) {
            g.indices.resize(first);
            reset(lx, m);
            break;
        }
        Polygon p;
        p.first_loop = static_cast<uint32_t>(g.loop_ends.size());
        p.loop_count = 1;
        p.material = material;
        p.kind = kind;
        g.loop_ends.push_back(static_cast<uint32_t>(g.indices.size()));
        g.polygons.push_back(p);
        ++n;
    }
    return n;
}

}  // namespace mirage
