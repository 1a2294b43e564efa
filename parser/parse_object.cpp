// Objects: the header flags and polygon groups (vector table, vertex table, polygons). This is the
// hot path of reading a large scene, so the loops here avoid allocation per token.
#include <algorithm>
#include <cstring>

#include "parser/fast_scan.h"
#include "parser/parser.h"

namespace mirage {

bool Parser::object_flag(Object& o) {
    const Token t = peek();
    if (t.kind != Tok::symbol) return false;
    std::string_view w = t.text();
    auto mode = [&](std::optional<uint8_t>& f, uint8_t on, uint8_t off) {
        if (at(Tok::integer)) {
            Token m = peek();
            int64_t v = integer("a mode (0..3)");
            if (v < 0 || v > 3) diags_.error(m.loc, "bad-value", "mode must be 0..3 (1 cast, 2 receive, 3 both), found " + describe(m));
            f = static_cast<uint8_t>(v & 3);
        } else {
            f = optional_boolean(true) ? on : off;
        }
    };
    if (w == "visible") { take(); o.flags.visible = optional_boolean(true); }
    else if (w == "shadow") { take(); mode(o.flags.shadow, 3, 2); }
    else if (w == "shadowmap") { take(); o.flags.shadowmap = optional_boolean(true); }
    else if (w == "trace") {
        take();
        uint8_t v = optional_boolean(true) ? 3 : 2;
        o.flags.reflection = o.flags.refraction = o.flags.finalgather = v;
    } else if (w == "reflection") { take(); mode(o.flags.reflection, 3, 2); }
    else if (w == "refraction") { take(); mode(o.flags.refraction, 3, 2); }
    else if (w == "transparency") { take(); mode(o.flags.transparency, 3, 2); }
    else if (w == "caustic") {
        take();
        if (accept_symbol("file")) fail_here("'caustic file' is not an object statement");
        mode(o.flags.caustic, 3, 0);
    } else if (w == "globillum") { take(); mode(o.flags.globillum, 3, 0); }
    else if (w == "finalgather") {
        take();
        if (accept_symbol("file")) {
            Setting s = setting_of("finalgather file", t.loc);
            if (at(Tok::lbracket)) {
                Value v;
                value_into(v);
                s.args.push_back(std::move(v));
            } else {
                setting_args(s, {"off"});
            }
            o.extra_flags.push_back(std::move(s));
        } else {
            mode(o.flags.finalgather, 3, 2);
        }
    } else if (w == "photonmap") {
        take();
        expect_symbol("file");
        Setting s = setting_of("photonmap file", t.loc);
        setting_args(s, {"off"});
        o.extra_flags.push_back(std::move(s));
    } else if (w == "face") {
        take();
        if (accept_symbol("front")) o.flags.face = 'f';
        else if (accept_symbol("back")) o.flags.face = 'b';
        else if (accept_symbol("both")) o.flags.face = 'a';
        else fail_here("front, back or both");
    } else if (w == "select") { take(); o.flags.select = optional_boolean(true); }
    else if (w == "hardware") { take(); o.flags.hardware = optional_boolean(true); }
    else if (w == "tagged") { take(); o.tagged = optional_boolean(true); }
    else if (w == "tag") { take(); o.label = integer("a label number"); }
    else if (w == "data") {
        take();
        if (accept_symbol("null")) o.data.clear();
        else o.data = ref(name("a data name"));
    } else if (w == "transform") { take(); o.transform = matrix("16 numbers of the object matrix"); }
    else if (w == "max") { take(); expect_symbol("displace"); o.max_displace = number("a displacement bound"); }
    else if (w == "ray") { take(); expect_symbol("offset"); o.ray_offset = number("a ray offset"); }
    else if (w == "box") { take(); if (at_number()) o.box = box6(); else o.box.reset(); }
    else if (w == "motion") {
        take();
        expect_symbol("box");
        if (at_number()) o.motion_box = box6();
        else o.motion_box.reset();
    } else if (w == "samples") {
        take();
        o.samples.clear();
        o.samples.push_back(integer("a sample count"));
        if (at(Tok::integer)) o.samples.push_back(integer("a sample count"));
    } else if (w == "shading") { take(); expect_symbol("samples"); o.shading_samples = number("a shading sample count"); }
    else if (w == "volume") { take(); expect_symbol("group"); o.volume_group = integer("a volume group"); }
    else if (w == "attribute") { take(); o.attributes.push_back(attribute()); }
    else return false;
    return true;
}

void Parser::object(bool incremental) {
    std::unique_ptr<Object> o;
    if (ts_.peek2().kind == Tok::symbol && !incremental) {
        // `object [name]`: an anonymous object starts with a flag or its body.
        const Token& n = ts_.peek2();
        static const char* starts[] = {"visible", "shadow", "shadowmap", "trace", "reflection", "refraction",
                                       "transparency", "caustic", "globillum", "finalgather", "photonmap", "face",
                                       "select", "hardware", "tagged", "tag", "data", "transform", "max", "ray",
                                       "box", "motion", "samples", "shading", "volume", "attribute", "group",
                                       "basis", "trilist", "hair", "file", "intersection", "end"};
        bool anonymous = false;
        for (const char* k : starts) anonymous = anonymous || n.is_symbol(k);
        if (anonymous) {
            Token kw = take();
            current_block_ = "object";
            o = std::make_unique<Object>();
            o->name = "<anonymous object " + std::to_string(++anonymous_objects_) + ">";
            o->loc = kw.loc;
        }
    }
    SourceLocation keyword_loc = peek().loc;
    if (!o) o = start<Object>(ElementKind::object, incremental, "an object name");
    if (frame_.active && !frame_.has_view) {
        diags_.error(o->name.front() == '<' ? o->loc : keyword_loc, "syntax", "object \"" + o->name + "\" comes before the view of frame " +
                                           std::to_string(frame_.number) + "; in a mi1 frame the view must come first");
        throw ParseError{};
    }
    if (incremental) {
        // An incremental object gets its geometry anew; flags keep their values.
        o->groups.clear();
        o->bases.clear();
        o->trilists.clear();
        o->hair.clear();
        o->material_names.clear();
    }
    current_object_ = o.get();
    material_index_.clear();
    while (!at_symbol("end")) {
        if (object_flag(*o)) continue;
        const Token t = peek();
        if (t.is_symbol("group")) group(*o);
        else if (t.is_symbol("basis")) basis(*o);
        else if (t.is_symbol("trilist")) trilist(*o);
        else if (t.is_symbol("hair")) hair(*o);
        else if (t.is_symbol("file")) {
            take();
            o->file = name("a geometry file name");
        } else if (t.is_symbol("intersection")) {
            take();
            o->intersection = function_list();
        } else {
            fail_here("an object flag, 'group', 'basis', 'trilist', 'hair' or 'end object'");
        }
    }
    expect_end("object");
    current_block_.clear();
    current_object_ = nullptr;
    insert(std::move(o));
}

void Parser::vectors(Group& g) {
    for (;;) {
        const Token& t = peek();
        if (t.kind == Tok::binary) {
            if (t.length != 12) fail_here("a binary vector of 12 bytes");
            Vec3f v;
            std::memcpy(&v, t.begin, 12);
            g.vectors.push_back(v);
            take();
            continue;
        }
        if (!t.is_number()) return;
        if (ts_.fast_ready()) {
            // Whole triples straight from the buffer into the table, 4096 vectors at a time;
            // anything the fast path will not take (a partial vector, an odd number) is left to
            // the token path below, which reports it.
            constexpr size_t kChunk = 4096;
            const size_t old = g.vectors.size();
            g.vectors.resize(old + kChunk);
            size_t n = ts_.fast([&](Lexer& lx, const Token& start) {
                return FastScanner::vectors(lx, start, g.vectors.data() + old, kChunk);
            });
            g.vectors.resize(old + n);
            if (n) continue;
        }
        Vec3f v;
        v.x = static_cast<float>(number("a vector component"));
        v.y = static_cast<float>(number("the vector's y component"));
        v.z = static_cast<float>(number("the vector's z component"));
        g.vectors.push_back(v);
    }
}

uint32_t Parser::vertex_index(const Group& g, const char* what) {
    const Token& t = peek();
    if (t.kind != Tok::integer) fail_here(what);
    int64_t v = 0;
    if (!token_to_int(t, v) || v < 0 || static_cast<uint64_t>(v) >= g.vectors.size()) {
        diags_.error(t.loc, "index-range",
                     std::string(what) + " " + describe(t) + " is out of range; the group has " +
                         std::to_string(g.vectors.size()) + " vectors (0.." +
                         std::to_string(g.vectors.empty() ? 0 : g.vectors.size() - 1) + ")");
        take();
        return 0;
    }
    take();
    return static_cast<uint32_t>(v);
}

void Parser::vertices(Group& g) {
    bool first = true;
    uint32_t slots[96];  // the most a vertex can carry: 1 + 1 + 5 + 16 * 3 + 15 + 15 = 85
    while (at_symbol("v")) {
        if (!first && ts_.fast_ready()) {
            const uint32_t limit = static_cast<uint32_t>(std::min<size_t>(g.vectors.size(), UINT32_MAX));
            if (ts_.fast([&](Lexer& lx, const Token& s) { return FastScanner::vertices(lx, s, limit, g.layout, g.vertices); }))
                continue;
        }
        Token vt = take();
        VertexLayout lay;
        uint32_t n = 0;
        slots[n++] = vertex_index(g, "vertex position index");
        if (accept_symbol("n")) {
            lay.normal = 1;
            slots[n++] = vertex_index(g, "normal vector index");
        }
        if (at_symbol("d")) {
            Token d = take();
            uint32_t k = 0;
            while (at(Tok::integer) && k < 5) {
                slots[n++] = vertex_index(g, "derivative vector index");
                ++k;
            }
            if (k != 2 && k != 3 && k != 5)
                diags_.error(d.loc, "syntax", "'d' takes 2, 3 or 5 vector indices, found " + std::to_string(k));
            lay.deriv = static_cast<uint8_t>(k);
        }
        while (at_symbol("t")) {
            if (lay.tex >= 16) fail_here("at most 16 texture references per vertex");
            take();
            slots[n++] = vertex_index(g, "texture vector index");
            bool bump = at(Tok::integer);
            if (bump) {
                slots[n++] = vertex_index(g, "bump vector index");
                slots[n++] = vertex_index(g, "bump vector index");
            }
            if (lay.tex == 0) lay.tex_bump = bump;
            else if (bump != static_cast<bool>(lay.tex_bump))
                diags_.error(vt.loc, "vertex-layout", "texture references of one vertex must all have bump vectors or none");
            ++lay.tex;
        }
        while (at_symbol("m")) {
            if (lay.motion >= 15) fail_here("at most 15 motion vectors per vertex");
            take();
            slots[n++] = vertex_index(g, "motion vector index");
            ++lay.motion;
        }
        while (at_symbol("u")) {
            if (lay.user >= 15) fail_here("at most 15 user vectors per vertex");
            take();
            slots[n++] = vertex_index(g, "user vector index");
            ++lay.user;
        }
        uint32_t vertex = first ? 0 : g.vertex_count();
        const Token& f = peek();
        if (f.is_symbol("cusp") || f.is_symbol("conic") || f.is_symbol("corner") || f.is_symbol("dart")) {
            VertexFlagEntry e;
            e.vertex = vertex;
            e.flag = f.is_symbol("cusp") ? VertexFlag::cusp : f.is_symbol("conic") ? VertexFlag::conic
                     : f.is_symbol("corner") ? VertexFlag::corner : VertexFlag::dart;
            take();
            if (e.flag != VertexFlag::dart && accept_symbol("level")) e.level = static_cast<int32_t>(integer("a level"));
            g.vertex_flags.push_back(e);
        }
        if (first) {
            g.layout = lay;
            first = false;
            // A lower bound on the vertex table: one vertex per position vector. Reserving it
            // saves the first reallocations (each one copies and faults in the whole table).
            size_t per_position = 1u + lay.normal + lay.tex * (lay.tex_bump ? 3u : 1u) + lay.motion + lay.user;
            g.vertices.reserve(g.vectors.size() / per_position * lay.stride());
        } else if (!(lay == g.layout)) {
            diags_.error(vt.loc, "vertex-layout",
                         "vertex " + std::to_string(vertex) + " has references (" + std::to_string(lay.stride()) +
                             ") unlike the group's first vertex (" + std::to_string(g.layout.stride()) +
                             "); every vertex of a group must carry the same kinds of references");
            continue;
        }
        g.vertices.insert(g.vertices.end(), slots, slots + n);
    }
}

uint32_t Parser::polygon_material(Object& o) {
    if (o.tagged) {
        if (!at(Tok::integer)) fail_here("a material label (the object is 'tagged')");
        Token t = peek();
        int64_t v = integer("a label");
        if (v < 0 || v > UINT32_MAX - 1) diags_.error(t.loc, "bad-value", "material label out of range: " + describe(t));
        return static_cast<uint32_t>(v);
    }
    if (!at(Tok::string)) return kNoMaterial;  // the previous polygon's material
    // Most polygons repeat the previous polygon's material: compare before building strings.
    if (last_material_ != kNoMaterial && !peek().escaped && namespaces_.empty() &&
        peek().text() == o.material_names[last_material_]) {
        ts_.advance();
        return last_material_;
    }
    Token t = take();
    std::string n = ref(unescape(t));
    auto it = material_index_.find(n);
    if (it != material_index_.end()) return it->second;
    uint32_t i = static_cast<uint32_t>(o.material_names.size());
    o.material_names.push_back(n);
    material_index_.emplace(std::move(n), i);
    return i;
}

void Parser::polygon(Object& o, Group& g, PolygonKind kind) {
    Token kw = take();
    Polygon p;
    p.kind = kind;
    p.material = polygon_material(o);
    if (p.material == kNoMaterial) p.material = last_material_;
    last_material_ = p.material;
    p.first_loop = static_cast<uint32_t>(g.loop_ends.size());
    p.loop_count = 0;
    const uint32_t nverts = g.vertex_count();
    auto loop = [&](const Token& at_tok, const char* what) {
        size_t start = g.indices.size();
        while (at(Tok::integer)) {
            if (ts_.fast_ready() &&
                ts_.fast([&](Lexer& lx, const Token& s) { return FastScanner::indices(lx, s, nverts, g.indices); }))
                continue;
            const Token& t = peek();
            int64_t v = 0;
            if (!token_to_int(t, v) || v < 0 || static_cast<uint64_t>(v) >= nverts) {
                diags_.error(t.loc, "index-range",
                             "polygon vertex index " + describe(t) + " is out of range; the group has " +
                                 std::to_string(nverts) + " vertices" +
                                 (nverts ? " (0.." + std::to_string(nverts - 1) + ")" : ""));
                v = 0;
            }
            g.indices.push_back(static_cast<uint32_t>(v));
            take();
        }
        size_t n = g.indices.size() - start;
        size_t min = kind == PolygonKind::convex || kind == PolygonKind::concave ? 3 : 3;
        if (n < min)
            diags_.error(at_tok.loc, "bad-polygon",
                         std::string(what) + " has " + std::to_string(n) + " vertices; at least 3 are needed");
        g.loop_ends.push_back(static_cast<uint32_t>(g.indices.size()));
        ++p.loop_count;
    };
    loop(kw, "polygon");
    if (kind == PolygonKind::concave) {
        while (at_symbol("hole")) {
            Token h = take();
            loop(h, "hole");
        }
    } else if (at_symbol("hole")) {
        diags_.error(peek().loc, "syntax", "only 'p' polygons may have holes; use 'p' instead of 'c'");
        throw ParseError{};
    }
    g.polygons.push_back(p);
}

void Parser::group(Object& o) {
    Token kw = take();
    Group g;
    g.loc = kw.loc;
    if (at(Tok::string)) g.name = unescape(take());
    if (accept_symbol("merge")) {
        g.has_merge = true;
        g.merge = number("a merge distance");
    }
    last_material_ = kNoMaterial;
    vectors(g);
    vertices(g);
    // Lower bounds for a mesh: about one polygon and three indices per vertex.
    if (at_symbol("c") || at_symbol("p") || at_symbol("cp")) {
        const size_t v = g.vertex_count();
        g.polygons.reserve(v);
        g.loop_ends.reserve(v);
        g.indices.reserve(3 * v);
    }
    while (!at_symbol("end")) {
        const Token& t = peek();
        if (t.kind != Tok::symbol) {
            if (t.is_number()) fail_here("a polygon or 'end group' (vectors must come before the vertices)");
            fail_here("a polygon (c, p, strip, fan), a curve, a surface or 'end group'");
        }
        std::string_view w = t.text();
        if (!o.tagged && last_material_ != kNoMaterial && namespaces_.empty() && ts_.fast_ready() &&
            (w == "c" || w == "cp" || w == "p")) {
            const uint32_t nverts = g.vertex_count();
            const std::string& mtl = o.material_names[last_material_];
            if (mtl.find_first_of("\\\"") == std::string::npos &&
                ts_.fast([&](Lexer& lx, const Token& s) { return FastScanner::polygons(lx, s, mtl, last_material_, nverts, g); }))
                continue;
        }
        if (w == "c" || w == "cp") polygon(o, g, PolygonKind::convex);
        else if (w == "p") polygon(o, g, PolygonKind::concave);
        else if (w == "strip") polygon(o, g, PolygonKind::strip);
        else if (w == "fan") polygon(o, g, PolygonKind::fan);
        else if (w == "v") fail_here("a polygon or 'end group' (vertices must come before polygons)");
        else if (w == "curve") curve(o, g);
        else if (w == "space") space_curve(g);
        else if (w == "surface") surface(o, g);
        else if (w == "subdivision") subdivision_surface(o, g);
        else if (w == "ccmesh") ccmesh(o, g);
        else if (w == "connect") connection(g);
        else if (w == "approximate" || w == "visible" || w == "trace" || w == "shadow" || w == "caustic" ||
                 w == "globillum")
            g.approximations.push_back(approximation(false));
        else fail_here("a polygon (c, p, strip, fan), curve, space curve, surface, subdivision surface, ccmesh, "
                       "connect, approximate or 'end group'");
    }
    expect_end("group");
    o.groups.push_back(std::move(g));
}

}  // namespace mirage
