// Bulk scanning for the geometry loops, the hot path of reading a large scene. Each function
// starts at a token the Lexer produced, reads as many well-formed items as it can straight from
// the buffer, and stops *before* the first item it would have to reject or that needs the
// general grammar (a sign '+', a 'd' exponent, an out-of-range index, a hole, a vertex flag, a
// different material, a comment is fine). The parser then lexes on normally, so every error is
// still reported by the ordinary path with its exact location, and both paths give identical
// results (numbers are rounded decimal -> double -> float in both).
#pragma once
#include <cstdint>
#include <string_view>

#include "engine/scene/geometry.h"
#include "parser/lexer.h"

namespace mirage {

class FastScanner {
public:
    // Up to `max` numbers, in whole groups of `group`.
    static size_t floats(Lexer& lx, const Token& start, float* out, size_t max, size_t group);
    // Up to `max` whole vectors (three numbers each).
    static size_t vectors(Lexer& lx, const Token& start, Vec3f* out, size_t max);
    // Integers in [0, limit).
    static size_t indices(Lexer& lx, const Token& start, uint32_t limit, BulkVector<uint32_t>& out);
    // Whole vertices `v i [n j] [d a b [c [d e]]] {t k [b1 b2]} {m x} {u y}` whose layout equals
    // `layout` and whose indices are below `limit`; their slots are appended to `out`.
    static size_t vertices(Lexer& lx, const Token& start, uint32_t limit, const VertexLayout& layout,
                           BulkVector<uint32_t>& out);
    // Whole `c`/`cp`/`p` polygons without holes, each either naming `material_text` or no
    // material, with at least 3 vertex indices below `limit`; appended to `g` with `material`.
    static size_t polygons(Lexer& lx, const Token& start, std::string_view material_text, uint32_t material,
                           uint32_t limit, Group& g);

private:
    struct Mark {
        const char* p;
        const char* line_start;
        uint32_t line;
    };
    static Mark mark(const Lexer& lx) { return {lx.p_, lx.line_start_, lx.line_}; }
    static void reset(Lexer& lx, const Mark& m) {
        lx.p_ = m.p;
        lx.line_start_ = m.line_start;
        lx.line_ = m.line;
    }
    static void rewind(Lexer& lx, const Token& t);
    template <class Put> static size_t numbers(Lexer& lx, const Token& start, size_t max, size_t group, Put&& put);
    static void skip_blank(Lexer& lx);
    [[gnu::always_inline]] static inline bool index(Lexer& lx, uint32_t limit, uint32_t& out);
    static bool keyword(Lexer& lx, std::string_view w);
};

}  // namespace mirage
