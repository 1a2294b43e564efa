// Parameter block layout against the equivalent C structs (offsetof/sizeof/alignof of the same
// x86-64 compiler), and blocks filled from .mi calls read back through those structs.
#include "engine/host/param_layout.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <iostream>
#include <map>

#include "parser/reader.h"

namespace mirage {
namespace {

// ---------------------------------------------------------------- the C side, in plain types

struct CVector { float x, y, z; };
struct CColor { float r, g, b, a; };

struct CAll {
    int b; int i; float s; CVector v; CColor c; float m[16];
    unsigned str, sh, ct, st, vt, l, mat, g, d, lp, sp;
};

struct CInner { CColor c; int f; };
struct COuter { float k; CInner inner; CVector v; };
struct CNest { int on; COuter outer; int after; };

struct CUv { unsigned name; int a; CColor tint; };
struct CArrs {
    int mode;
    int i_lights; int n_lights; unsigned lights[1];
    int i_cols; int n_cols; CColor cols[1];
    int flag;
    int i_uvs; int n_uvs; CUv uvs[1];
    int i_w; int n_w; float w[1];
};

struct CMixed { int a; CColor c; int b; float m[16]; int on; CVector v; };

struct CLayer { float weight; int i_cols; int n_cols; CColor cols[1]; unsigned l; };
struct CDeep { int i_layers; int n_layers; CLayer layers[1]; int tail; };

struct CHolder { int k; int i_pts; int n_pts; CVector pts[1]; };
struct CInStruct { CHolder s; CColor after; };

struct CPad { int i_c; int n_c; CColor c[1]; int z; };

// ---------------------------------------------------------------- helpers

struct Scene {
    SourceFiles files;
    Diagnostics diags{files};
    Database db;
    bool ok = false;
    explicit Scene(std::string text) {
        diags.set_stream(&std::cerr);
        ReaderOptions opt;
        opt.use_env_include_path = false;
        Reader r(db, files, diags, opt);
        ok = r.read_string("t.mi", std::move(text));
    }
    const Declaration& decl(const char* name) const {
        const Declaration* d = db.declaration(name);
        EXPECT_NE(d, nullptr) << name;
        return *d;
    }
    const ShaderCall& call(const char* name) const {
        const NamedShader* s = db.find_as<NamedShader>(name, ElementKind::shader);
        EXPECT_NE(s, nullptr) << name;
        return s->calls.at(0);
    }
};

#define EXPECT_FIELD(layout, path, Struct, member)                                                 \
    do {                                                                                           \
        const FieldLayout* f_ = (layout).find(path);                                               \
        ASSERT_NE(f_, nullptr) << path;                                                            \
        EXPECT_EQ((layout).offset_of(path), offsetof(Struct, member)) << path;                     \
        EXPECT_EQ(f_->size, sizeof(static_cast<Struct*>(nullptr)->member)) << path;                \
        EXPECT_EQ(f_->align, alignof(decltype(static_cast<Struct*>(nullptr)->member))) << path;    \
    } while (0)

// An array member `x`: i_x, n_x, x[0] and the element stride.
#define EXPECT_ARRAY(field, base, Struct, ix, nx, x)                                               \
    do {                                                                                           \
        ASSERT_TRUE((field).is_array());                                                           \
        EXPECT_EQ((base) + (field).index_offset, offsetof(Struct, ix));                            \
        EXPECT_EQ((base) + (field).count_offset, offsetof(Struct, nx));                            \
        EXPECT_EQ((base) + (field).value_offset, offsetof(Struct, x));                             \
        EXPECT_EQ((base) + (field).offset, offsetof(Struct, ix));                                  \
        EXPECT_EQ((field).offset + (field).size, offsetof(Struct, x) - (base) + sizeof(Struct::x)) ; \
        EXPECT_EQ((field).element().size, sizeof(Struct::x[0]));                                  \
        EXPECT_EQ((field).element().align, alignof(decltype(Struct::x[0])));                       \
    } while (0)

const char* kAll = R"(
declare shader "all" (boolean "b", integer "i", scalar "s" default 0.5, vector "v", color "c" default 1 0.25 0,
    transform "m", string "str", shader "sh", color texture "ct", scalar texture "st", vector texture "vt",
    light "l", material "mat", geometry "g", data "d", lightprofile "lp", spectrum "sp")
  version 1
end declare
)";

// ---------------------------------------------------------------- layouts

TEST(ParamLayout, EveryTypeMatchesTheCStruct) {
    Scene s(kAll);
    ASSERT_TRUE(s.ok);
    ParamLayout l = compute_layout(s.decl("all"));
    ASSERT_TRUE(l.ok()) << l.error;
    EXPECT_EQ(l.size, sizeof(CAll));
    EXPECT_EQ(l.align, alignof(CAll));
    ASSERT_EQ(l.params.size(), 17u);
    EXPECT_FIELD(l, "b", CAll, b);
    EXPECT_FIELD(l, "i", CAll, i);
    EXPECT_FIELD(l, "s", CAll, s);
    EXPECT_FIELD(l, "v", CAll, v);
    EXPECT_FIELD(l, "c", CAll, c);
    EXPECT_FIELD(l, "m", CAll, m);
    EXPECT_FIELD(l, "str", CAll, str);
    EXPECT_FIELD(l, "sh", CAll, sh);
    EXPECT_FIELD(l, "ct", CAll, ct);
    EXPECT_FIELD(l, "st", CAll, st);
    EXPECT_FIELD(l, "vt", CAll, vt);
    EXPECT_FIELD(l, "l", CAll, l);
    EXPECT_FIELD(l, "mat", CAll, mat);
    EXPECT_FIELD(l, "g", CAll, g);
    EXPECT_FIELD(l, "d", CAll, d);
    EXPECT_FIELD(l, "lp", CAll, lp);
    EXPECT_FIELD(l, "sp", CAll, sp);
    EXPECT_EQ(l.find("ct")->type, ParamType::color_texture);
    EXPECT_EQ(l.find("nope"), nullptr);
    EXPECT_EQ(l.offset_of("nope"), SIZE_MAX);
}

const char* kNest = R"(
declare shader "nest" (boolean "on",
    struct "outer" { scalar "k" default 2, struct "inner" { color "c" default 0.1 0.2 0.3, boolean "f" }, vector "v" },
    integer "after" default 5)
end declare
)";

TEST(ParamLayout, StructInStruct) {
    Scene s(kNest);
    ASSERT_TRUE(s.ok);
    ParamLayout l = compute_layout(s.decl("nest"));
    ASSERT_TRUE(l.ok()) << l.error;
    EXPECT_EQ(l.size, sizeof(CNest));
    EXPECT_EQ(l.align, alignof(CNest));
    EXPECT_FIELD(l, "on", CNest, on);
    EXPECT_FIELD(l, "outer", CNest, outer);
    EXPECT_FIELD(l, "outer.k", CNest, outer.k);
    EXPECT_FIELD(l, "outer.inner", CNest, outer.inner);
    EXPECT_FIELD(l, "outer.inner.c", CNest, outer.inner.c);
    EXPECT_FIELD(l, "outer.inner.f", CNest, outer.inner.f);
    EXPECT_FIELD(l, "outer.v", CNest, outer.v);
    EXPECT_FIELD(l, "after", CNest, after);
    // Member offsets are relative to their struct.
    EXPECT_EQ(l.find("outer.inner")->offset, offsetof(COuter, inner));
    EXPECT_EQ(l.find("outer.inner.f")->offset, offsetof(CInner, f));
    EXPECT_EQ(l.find("outer.k.x"), nullptr);
}

const char* kArrs = R"(
declare shader "arrs" (integer "mode", array light "lights", array color "cols", boolean "flag",
    array struct "uvs" { string "name", integer "a" default 9, color "tint" }, array scalar "w")
end declare
)";

TEST(ParamLayout, SeveralArraysAndAnArrayOfStructs) {
    Scene s(kArrs);
    ASSERT_TRUE(s.ok);
    ParamLayout l = compute_layout(s.decl("arrs"));
    ASSERT_TRUE(l.ok()) << l.error;
    EXPECT_EQ(l.size, sizeof(CArrs));
    EXPECT_EQ(l.align, alignof(CArrs));
    EXPECT_FIELD(l, "mode", CArrs, mode);
    EXPECT_ARRAY(*l.find("lights"), 0u, CArrs, i_lights, n_lights, lights);
    EXPECT_ARRAY(*l.find("cols"), 0u, CArrs, i_cols, n_cols, cols);
    EXPECT_FIELD(l, "flag", CArrs, flag);
    EXPECT_ARRAY(*l.find("uvs"), 0u, CArrs, i_uvs, n_uvs, uvs);
    EXPECT_ARRAY(*l.find("w"), 0u, CArrs, i_w, n_w, w);
    EXPECT_EQ(l.offset_of("lights"), offsetof(CArrs, lights));
    const FieldLayout& uv = l.find("uvs")->element();
    EXPECT_EQ(uv.type, ParamType::structure);
    ASSERT_EQ(uv.members.size(), 3u);
    EXPECT_EQ(uv.members[0].offset, offsetof(CUv, name));
    EXPECT_EQ(uv.members[1].offset, offsetof(CUv, a));
    EXPECT_EQ(uv.members[2].offset, offsetof(CUv, tint));
    EXPECT_EQ(uv.members[2].size, sizeof(CColor));
    EXPECT_EQ(l.find("lights")->element().type, ParamType::light);
}

const char* kMixed = R"(
declare shader "mixed" (boolean "a" default on, color "c", boolean "b", transform "m", boolean "on", vector "v")
end declare
)";

TEST(ParamLayout, BooleansNextToColoursAndATransform) {
    Scene s(kMixed);
    ASSERT_TRUE(s.ok);
    ParamLayout l = compute_layout(s.decl("mixed"));
    ASSERT_TRUE(l.ok()) << l.error;
    EXPECT_EQ(l.size, sizeof(CMixed));
    EXPECT_EQ(l.align, alignof(CMixed));
    EXPECT_FIELD(l, "a", CMixed, a);
    EXPECT_FIELD(l, "c", CMixed, c);
    EXPECT_FIELD(l, "b", CMixed, b);
    EXPECT_FIELD(l, "m", CMixed, m);
    EXPECT_FIELD(l, "on", CMixed, on);
    EXPECT_FIELD(l, "v", CMixed, v);
}

const char* kDeep = R"(
declare shader "deep" (array struct "layers" { scalar "weight", array color "cols", light "l" }, integer "tail")
end declare
declare shader "instruct" (struct "s" { integer "k", array vector "pts" }, color "after")
end declare
declare shader "pad" (array color "c", integer "z") end declare
)";

TEST(ParamLayout, ArraysInsideStructsAndArrayElements) {
    Scene s(kDeep);
    ASSERT_TRUE(s.ok);
    ParamLayout deep = compute_layout(s.decl("deep"));
    ASSERT_TRUE(deep.ok()) << deep.error;
    EXPECT_EQ(deep.size, sizeof(CDeep));
    EXPECT_ARRAY(*deep.find("layers"), 0u, CDeep, i_layers, n_layers, layers);
    EXPECT_FIELD(deep, "tail", CDeep, tail);
    const FieldLayout& layer = deep.find("layers")->element();
    EXPECT_EQ(layer.size, sizeof(CLayer));
    EXPECT_EQ(layer.members[0].offset, offsetof(CLayer, weight));
    EXPECT_ARRAY(layer.members[1], 0u, CLayer, i_cols, n_cols, cols);
    EXPECT_EQ(layer.members[2].offset, offsetof(CLayer, l));

    ParamLayout in = compute_layout(s.decl("instruct"));
    ASSERT_TRUE(in.ok()) << in.error;
    EXPECT_EQ(in.size, sizeof(CInStruct));
    EXPECT_FIELD(in, "s", CInStruct, s);
    EXPECT_FIELD(in, "s.k", CInStruct, s.k);
    EXPECT_ARRAY(*in.find("s.pts"), offsetof(CInStruct, s), CHolder, i_pts, n_pts, pts);
    EXPECT_EQ(in.offset_of("s.pts"), offsetof(CInStruct, s.pts));
    EXPECT_FIELD(in, "after", CInStruct, after);

    ParamLayout pad = compute_layout(s.decl("pad"));
    EXPECT_EQ(pad.size, sizeof(CPad));
    EXPECT_ARRAY(*pad.find("c"), 0u, CPad, i_c, n_c, c);
}

TEST(ParamLayout, ArrayOfArraysIsRefused) {
    Scene s(R"(declare shader "aa" (integer "k", array array integer "x") end declare)");
    ASSERT_TRUE(s.ok);
    ParamLayout l = compute_layout(s.decl("aa"));
    EXPECT_FALSE(l.ok());
    EXPECT_NE(l.error.find("\"x\""), std::string::npos) << l.error;
    EXPECT_NE(l.error.find("unsupported layout"), std::string::npos) << l.error;
    ShaderCall call;
    call.declaration = "aa";
    ParamBlock b = build_block(l, call, s.decl("aa"), {});
    EXPECT_FALSE(b.ok);
    EXPECT_TRUE(b.bytes.empty());
}

TEST(ParamLayout, EmptyDeclaration) {
    Scene s(R"(declare shader "e" () end declare)");
    ASSERT_TRUE(s.ok);
    ParamLayout l = compute_layout(s.decl("e"));
    EXPECT_TRUE(l.ok());
    EXPECT_EQ(l.size, 0u);
    EXPECT_EQ(l.align, 4u);
}

// ---------------------------------------------------------------- blocks

struct Resolver {
    std::map<std::string, Tag> tags;
    std::vector<std::pair<std::string, ParamType>> asked;
    TagResolver fn() {
        return [this](const std::string& name, ParamType t) {
            asked.emplace_back(name, t);
            auto it = tags.find(name);
            return it == tags.end() ? Tag(0) : it->second;
        };
    }
};

// `&x[i]` for a C `T x[1]` member, computed on bytes: the shader idiom `&p->x[p->i_x]` indexes past
// the declared bound, which UBSan (rightly, in C++) reports.
template <class T> const T* element(const T (&x)[1], int i) {
    return reinterpret_cast<const T*>(reinterpret_cast<const std::byte*>(x) + ptrdiff_t(i) * ptrdiff_t(sizeof(T)));
}

template <class T> const T& view(const ParamBlock& b) {
    EXPECT_GE(b.bytes.size(), sizeof(T));
    return *reinterpret_cast<const T*>(b.bytes.data());
}

TEST(ParamBlock, EveryTypeFromValuesAndDefaults) {
    Scene s(std::string(kAll) + R"(
shader "x" "all" ("b" on, "i" -7, "v" 1 2 3.5,
    "m" 1 0 0 0  0 2 0 0  0 0 3 0  5 6 7 1,
    "str" "hello", "sh" "other", "ct" "tex", "st" "tex", "vt" "tex", "l" "light1", "mat" "mtl",
    "g" "geo", "d" "ud", "lp" "prof", "sp" "spec")
shader "y" "all" ("c" 0.5 0.6 0.7 0.8, "s" 3, "b" 0)
)");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("all");
    ParamLayout l = compute_layout(d);
    Resolver r;
    r.tags = {{"hello", 11}, {"other", 12}, {"tex", 13}, {"light1", 14}, {"mtl", 15},
              {"geo", 16}, {"ud", 17}, {"prof", 18}, {"spec", 19}};

    ParamBlock b = build_block(l, s.call("x"), d, r.fn());
    ASSERT_TRUE(b.ok) << b.error;
    EXPECT_TRUE(b.links.empty());
    EXPECT_TRUE(b.warnings.empty());
    ASSERT_EQ(b.bytes.size(), sizeof(CAll));
    const CAll& p = view<CAll>(b);
    EXPECT_EQ(p.b, 1);
    EXPECT_EQ(p.i, -7);
    EXPECT_FLOAT_EQ(p.s, 0.5f);  // default
    EXPECT_FLOAT_EQ(p.v.x, 1);
    EXPECT_FLOAT_EQ(p.v.y, 2);
    EXPECT_FLOAT_EQ(p.v.z, 3.5f);
    // default 1 0.25 0: three numbers, so alpha 1
    EXPECT_FLOAT_EQ(p.c.r, 1);
    EXPECT_FLOAT_EQ(p.c.g, 0.25f);
    EXPECT_FLOAT_EQ(p.c.b, 0);
    EXPECT_FLOAT_EQ(p.c.a, 1);
    const float m[16] = {1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0, 5, 6, 7, 1};
    for (int k = 0; k < 16; ++k) EXPECT_FLOAT_EQ(p.m[k], m[k]) << k;
    EXPECT_EQ(p.str, 11u);
    EXPECT_EQ(p.sh, 12u);
    EXPECT_EQ(p.ct, 13u);
    EXPECT_EQ(p.st, 13u);
    EXPECT_EQ(p.vt, 13u);
    EXPECT_EQ(p.l, 14u);
    EXPECT_EQ(p.mat, 15u);
    EXPECT_EQ(p.g, 16u);
    EXPECT_EQ(p.d, 17u);
    EXPECT_EQ(p.lp, 18u);
    EXPECT_EQ(p.sp, 19u);
    // The resolver hears the declared type of each name.
    ASSERT_EQ(r.asked.size(), 11u);
    EXPECT_EQ(r.asked[0], (std::pair<std::string, ParamType>{"hello", ParamType::string}));
    EXPECT_EQ(r.asked[2].second, ParamType::color_texture);
    EXPECT_EQ(r.asked[3].second, ParamType::scalar_texture);
    EXPECT_EQ(r.asked[5].second, ParamType::light);
    EXPECT_EQ(r.asked[10].second, ParamType::spectrum);

    ParamBlock y = build_block(l, s.call("y"), d, r.fn());
    ASSERT_TRUE(y.ok) << y.error;
    const CAll& q = view<CAll>(y);
    EXPECT_EQ(q.b, 0);
    EXPECT_EQ(q.i, 0);
    EXPECT_FLOAT_EQ(q.s, 3);
    EXPECT_FLOAT_EQ(q.c.r, 0.5f);
    EXPECT_FLOAT_EQ(q.c.a, 0.8f);  // four numbers: alpha as given
    for (float x : q.m) EXPECT_EQ(x, 0);
    EXPECT_EQ(q.l, 0u);
}

TEST(ParamBlock, NestedStructsTakeMemberDefaults) {
    Scene s(std::string(kNest) + R"(
shader "a" "nest" ("on" true, "outer" { "inner" { "f" on }, "v" 4 5 6 })
shader "b" "nest" ()
)");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("nest");
    ParamLayout l = compute_layout(d);
    ParamBlock a = build_block(l, s.call("a"), d, {});
    ASSERT_TRUE(a.ok) << a.error;
    const CNest& p = view<CNest>(a);
    EXPECT_EQ(p.on, 1);
    EXPECT_FLOAT_EQ(p.outer.k, 2);
    EXPECT_FLOAT_EQ(p.outer.inner.c.r, 0.1f);
    EXPECT_FLOAT_EQ(p.outer.inner.c.g, 0.2f);
    EXPECT_FLOAT_EQ(p.outer.inner.c.b, 0.3f);
    EXPECT_FLOAT_EQ(p.outer.inner.c.a, 1);
    EXPECT_EQ(p.outer.inner.f, 1);
    EXPECT_FLOAT_EQ(p.outer.v.z, 6);
    EXPECT_EQ(p.after, 5);

    ParamBlock b = build_block(l, s.call("b"), d, {});
    ASSERT_TRUE(b.ok) << b.error;
    const CNest& q = view<CNest>(b);
    EXPECT_EQ(q.on, 0);
    EXPECT_FLOAT_EQ(q.outer.k, 2);
    EXPECT_FLOAT_EQ(q.outer.inner.c.a, 1);
    EXPECT_EQ(q.outer.inner.f, 0);
    EXPECT_EQ(q.after, 5);
}

TEST(ParamBlock, ArraysAreStoredAfterTheFixedBlock) {
    Scene s(std::string(kArrs) + R"(
shader "x" "arrs" ("mode" 2, "lights" ["l1", "l2", "l3"], "cols" [1 0 0, 0 1 0 0.5], "flag" on,
    "uvs" [{"name" "uvA", "a" 3, "tint" 0.1 0.2 0.3}, {"name" "uvB"}], "w" [])
)");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("arrs");
    ParamLayout l = compute_layout(d);
    Resolver r;
    r.tags = {{"l1", 101}, {"l2", 102}, {"l3", 103}, {"uvA", 201}, {"uvB", 202}};
    ParamBlock b = build_block(l, s.call("x"), d, r.fn());
    ASSERT_TRUE(b.ok) << b.error;
    const CArrs& p = view<CArrs>(b);
    EXPECT_EQ(p.mode, 2);
    EXPECT_EQ(p.flag, 1);

    ASSERT_EQ(p.n_lights, 3);
    const unsigned* lights = element(p.lights, p.i_lights);
    EXPECT_GE(reinterpret_cast<const std::byte*>(lights), b.bytes.data() + sizeof(CArrs));
    EXPECT_EQ(lights[0], 101u);
    EXPECT_EQ(lights[1], 102u);
    EXPECT_EQ(lights[2], 103u);
    EXPECT_EQ(r.asked[0].second, ParamType::light);

    ASSERT_EQ(p.n_cols, 2);
    const CColor* cols = element(p.cols, p.i_cols);
    EXPECT_GE(reinterpret_cast<const std::byte*>(cols), b.bytes.data() + sizeof(CArrs));
    EXPECT_FLOAT_EQ(cols[0].r, 1);
    EXPECT_FLOAT_EQ(cols[0].a, 1);  // alpha 1 for 3 numbers
    EXPECT_FLOAT_EQ(cols[1].g, 1);
    EXPECT_FLOAT_EQ(cols[1].a, 0.5f);

    ASSERT_EQ(p.n_uvs, 2);
    const CUv* uvs = element(p.uvs, p.i_uvs);
    EXPECT_EQ(uvs[0].name, 201u);
    EXPECT_EQ(uvs[0].a, 3);
    EXPECT_FLOAT_EQ(uvs[0].tint.b, 0.3f);
    EXPECT_FLOAT_EQ(uvs[0].tint.a, 1);
    EXPECT_EQ(uvs[1].name, 202u);
    EXPECT_EQ(uvs[1].a, 9);  // member default
    EXPECT_FLOAT_EQ(uvs[1].tint.r, 0);
    EXPECT_FLOAT_EQ(uvs[1].tint.a, 0);  // unset colour: all zero
    EXPECT_EQ(r.asked[3].second, ParamType::string);

    EXPECT_EQ(p.n_w, 0);
    EXPECT_EQ(p.i_w, 0);
    // Everything fits in the block.
    const std::byte* end = b.bytes.data() + b.bytes.size();
    EXPECT_LE(reinterpret_cast<const std::byte*>(lights + 3), end);
    EXPECT_LE(reinterpret_cast<const std::byte*>(cols + 2), end);
    EXPECT_LE(reinterpret_cast<const std::byte*>(uvs + 2), end);
}

TEST(ParamBlock, ElementsStartAWholeNumberOfStridesAfterTheFirst) {
    Scene s(std::string(kDeep) + R"(shader "p" "pad" ("c" [0.5 0.5 0.5], "z" 4))");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("pad");
    ParamLayout l = compute_layout(d);
    ParamBlock b = build_block(l, s.call("p"), d, {});
    ASSERT_TRUE(b.ok) << b.error;
    const CPad& p = view<CPad>(b);
    // c[0] at 8, fixed block 28 bytes: the first stride boundary at or after 28 is 8 + 2*16 = 40.
    EXPECT_EQ(p.i_c, 2);
    EXPECT_EQ(p.n_c, 1);
    EXPECT_EQ(b.bytes.size(), 56u);
    EXPECT_FLOAT_EQ(element(p.c, p.i_c)->g, 0.5f);
    EXPECT_FLOAT_EQ(element(p.c, p.i_c)->a, 1);
    EXPECT_EQ(p.z, 4);
}

TEST(ParamBlock, ArraysInsideArrayElementsAndStructs) {
    Scene s(std::string(kDeep) + R"(
shader "x" "deep" ("layers" [{"weight" 0.25, "cols" [1 1 1, 0 0 1 0], "l" "sun"},
                             {"weight" 0.75},
                             {"cols" [0.5 0.5 0.5]}], "tail" 9)
shader "y" "instruct" ("s" {"k" 3, "pts" [1 2 3, 4 5 6]}, "after" 1 1 1)
)");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("deep");
    ParamLayout l = compute_layout(d);
    Resolver r;
    r.tags = {{"sun", 7}};
    ParamBlock b = build_block(l, s.call("x"), d, r.fn());
    ASSERT_TRUE(b.ok) << b.error;
    const CDeep& p = view<CDeep>(b);
    EXPECT_EQ(p.tail, 9);
    ASSERT_EQ(p.n_layers, 3);
    const CLayer* layers = element(p.layers, p.i_layers);
    EXPECT_FLOAT_EQ(layers[0].weight, 0.25f);
    EXPECT_EQ(layers[0].l, 7u);
    ASSERT_EQ(layers[0].n_cols, 2);
    const CColor* c0 = element(layers[0].cols, layers[0].i_cols);
    EXPECT_FLOAT_EQ(c0[0].r, 1);
    EXPECT_FLOAT_EQ(c0[0].a, 1);
    EXPECT_FLOAT_EQ(c0[1].b, 1);
    EXPECT_FLOAT_EQ(c0[1].a, 0);
    EXPECT_FLOAT_EQ(layers[1].weight, 0.75f);
    EXPECT_EQ(layers[1].n_cols, 0);
    ASSERT_EQ(layers[2].n_cols, 1);
    const CColor* c2 = element(layers[2].cols, layers[2].i_cols);
    EXPECT_FLOAT_EQ(c2[0].g, 0.5f);
    const std::byte* end = b.bytes.data() + b.bytes.size();
    EXPECT_LE(reinterpret_cast<const std::byte*>(c0 + 2), end);
    EXPECT_LE(reinterpret_cast<const std::byte*>(c2 + 1), end);
    EXPECT_GE(reinterpret_cast<const std::byte*>(c0), reinterpret_cast<const std::byte*>(layers + 3));

    const Declaration& di = s.decl("instruct");
    ParamBlock y = build_block(compute_layout(di), s.call("y"), di, {});
    ASSERT_TRUE(y.ok) << y.error;
    const CInStruct& q = view<CInStruct>(y);
    EXPECT_EQ(q.s.k, 3);
    ASSERT_EQ(q.s.n_pts, 2);
    const CVector* pts = element(q.s.pts, q.s.i_pts);
    EXPECT_FLOAT_EQ(pts[0].x, 1);
    EXPECT_FLOAT_EQ(pts[1].z, 6);
    EXPECT_FLOAT_EQ(q.after.a, 1);
}

TEST(ParamBlock, DeeperNestingIsAnUnsupportedLayoutError) {
    Scene s(R"(
declare shader "d3" (integer "k", array struct "a" { array struct "b" { array integer "c" } }) end declare
shader "x" "d3" ("k" 1)
)");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("d3");
    ParamLayout l = compute_layout(d);
    ASSERT_TRUE(l.ok()) << l.error;  // the C struct itself is well defined
    ParamBlock b = build_block(l, s.call("x"), d, {});
    EXPECT_FALSE(b.ok);
    EXPECT_TRUE(b.bytes.empty());
    EXPECT_NE(b.error.find("\"a[].b[].c\""), std::string::npos) << b.error;
    EXPECT_NE(b.error.find("unsupported layout"), std::string::npos) << b.error;
}

TEST(ParamBlock, ConnectionsAndInterfacesAreLeftZeroAndListed) {
    Scene s(std::string(kArrs) + std::string(kMixed) + R"(
declare shader struct { vector "v", scalar "w" } "basis" () end declare
shader "src" "mixed" ()
shader "bs" "basis" ()
shader "x" "mixed" ("c" = "src", "b" on, "v" = "bs.v")
shader "y" "arrs" ("cols" [1 1 1, = "src"], "mode" 1)
)");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("mixed");
    ParamLayout l = compute_layout(d);
    ShaderCall call = s.call("x");
    Parameter iface;
    iface.name = "a";
    iface.value.kind = ValueKind::interface;
    iface.value.text = "outer_param";
    call.params.push_back(iface);
    ParamBlock b = build_block(l, call, d, {});
    ASSERT_TRUE(b.ok) << b.error;
    const CMixed& p = view<CMixed>(b);
    EXPECT_EQ(p.a, 0);  // interface: zero, not the default `on`
    EXPECT_FLOAT_EQ(p.c.r, 0);
    EXPECT_FLOAT_EQ(p.c.a, 0);
    EXPECT_EQ(p.b, 1);
    ASSERT_EQ(b.links.size(), 3u);
    EXPECT_EQ(b.links[0].offset, offsetof(CMixed, a));
    EXPECT_EQ(b.links[0].decl, &d.params[0]);
    EXPECT_EQ(b.links[0].value->kind, ValueKind::interface);
    EXPECT_EQ(b.links[1].offset, offsetof(CMixed, c));
    EXPECT_EQ(b.links[1].value->kind, ValueKind::connection);
    EXPECT_EQ(b.links[1].value->text, "src");
    EXPECT_EQ(b.links[2].offset, offsetof(CMixed, v));
    EXPECT_EQ(b.links[2].value->text, "bs.v");  // as the reader keeps it

    const Declaration& da = s.decl("arrs");
    ParamBlock y = build_block(compute_layout(da), s.call("y"), da, {});
    ASSERT_TRUE(y.ok) << y.error;
    const CArrs& q = view<CArrs>(y);
    ASSERT_EQ(q.n_cols, 2);
    ASSERT_EQ(y.links.size(), 1u);
    const std::byte* second = reinterpret_cast<const std::byte*>(element(q.cols, q.i_cols + 1));
    EXPECT_EQ(y.links[0].offset, size_t(second - y.bytes.data()));
    EXPECT_EQ(y.links[0].decl, &da.params[2].members[0]);
    EXPECT_FLOAT_EQ(element(q.cols, q.i_cols)->a, 1);
    EXPECT_FLOAT_EQ(element(q.cols, q.i_cols + 1)->r, 0);
}

TEST(ParamBlock, BadCallsAndMismatchedValues) {
    Scene s(std::string(kMixed) + std::string(kNest) + R"(shader "src" "mixed" ())");
    ASSERT_TRUE(s.ok);
    const Declaration& d = s.decl("mixed");
    ParamLayout l = compute_layout(d);
    ShaderCall ref;
    ref.reference = "src";
    EXPECT_FALSE(build_block(l, ref, d, {}).ok);
    ShaderCall other;
    other.declaration = "nest";
    EXPECT_FALSE(build_block(l, other, s.decl("nest"), {}).ok);  // layout of another declaration

    ShaderCall bad;
    bad.declaration = "mixed";
    Parameter p;
    p.name = "c";
    p.value.kind = ValueKind::string;
    p.value.text = "red";
    bad.params.push_back(p);
    p.name = "unknown";
    bad.params.push_back(p);
    ParamBlock b = build_block(l, bad, d, {});
    ASSERT_TRUE(b.ok) << b.error;
    EXPECT_EQ(b.warnings.size(), 2u);
    EXPECT_FLOAT_EQ(view<CMixed>(b).c.r, 0);
    EXPECT_EQ(view<CMixed>(b).a, 1);  // default on
}

}  // namespace
}  // namespace mirage
