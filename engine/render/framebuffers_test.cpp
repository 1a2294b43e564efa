#include "engine/render/framebuffers.h"

#include <gtest/gtest.h>

#include "engine/host/thread_context.h"
#include "parser/reader.h"

using namespace mirage;

namespace {

Value text_value(std::string t, uint32_t col = 1) {
    Value v;
    v.kind = ValueKind::string;
    v.text = std::move(t);
    v.loc = {1, 3, col, 0};
    return v;
}
Value bool_value(bool b) {
    Value v;
    v.kind = ValueKind::boolean;
    v.boolean = b;
    return v;
}

Setting old_buffer(double n, std::string type, uint32_t line) {
    Setting s;
    s.key = "frame buffer";
    s.loc = {1, line, 5, 0};
    s.args.push_back(number_value(n, {1, line, 18, 0}, true));
    if (!type.empty()) s.args.push_back(text_value(type, 20));
    return s;
}

Framebuffer named(std::string name, std::vector<std::pair<std::string, Value>> attrs) {
    Framebuffer fb;
    fb.name = std::move(name);
    fb.loc = {1, 9, 5, 0};
    for (auto& [k, v] : attrs) {
        Setting s;
        s.key = k;
        s.args.push_back(v);
        fb.attributes.push_back(std::move(s));
    }
    return fb;
}

struct LayoutTest : ::testing::Test {
    SourceFiles files;
    Diagnostics diags{files};
    std::vector<std::string> ids() const {
        std::vector<std::string> r;
        for (const Diagnostic& d : diags.all()) r.push_back(d.id);
        return r;
    }
};

}  // namespace

TEST(FbType, Parse) {
    FbType t;
    ASSERT_TRUE(parse_fb_type("RGBA_FP", t));
    EXPECT_EQ(t.data, FbData::rgba);
    EXPECT_EQ(t.depth, FbDepth::f32);
    ASSERT_TRUE(parse_fb_type("rgb_16", t));
    EXPECT_EQ(t.depth, FbDepth::u16);
    ASSERT_TRUE(parse_fb_type("a_h", t));
    EXPECT_EQ(t.data, FbData::alpha);
    EXPECT_EQ(t.depth, FbDepth::half);
    ASSERT_TRUE(parse_fb_type("s", t));
    EXPECT_EQ(t.data, FbData::scalar);
    for (const char* ok : {"z", "n", "m", "tag", "coverage"}) EXPECT_TRUE(parse_fb_type(ok, t)) << ok;
    for (const char* bad : {"z_fp", "rgba_", "rgba_32", "bit", "vta", "", "fb0", "rgbe"}) EXPECT_FALSE(parse_fb_type(bad, t)) << bad;
    EXPECT_EQ(fb_components(FbData::rgba), 4);
    EXPECT_EQ(fb_components(FbData::m), 3);
    EXPECT_EQ(fb_components(FbData::tag), 1);
    EXPECT_EQ(fb_sample_words(FbData::alpha), 4);  // shaders pass a miColor
}

TEST_F(LayoutTest, StandardBuffersAndOldStyleUserBuffers) {
    Camera cam;
    Options opt;
    opt.settings.push_back(old_buffer(0, "+rgba_fp", 2));
    opt.settings.push_back(old_buffer(3, "-z", 3));
    opt.settings.push_back(old_buffer(1, "", 4));  // no type: rgba
    Output o;
    o.type = "z";
    o.filter = '+';  // 3.5 style: interpolate depth
    cam.outputs.push_back(o);
    FramebufferLayout l;
    ASSERT_TRUE(framebuffer_layout(cam, &opt, l, diags));
    ASSERT_EQ(l.standard.size(), 6u);
    EXPECT_EQ(l.standard[0].name, "rgba");
    EXPECT_TRUE(l.standard[0].filtered);
    EXPECT_EQ(l.standard[1].rc_index, miUint(miRC_IMAGE_Z));
    EXPECT_TRUE(l.standard[1].filtered);  // the '+' of the output
    EXPECT_FALSE(l.standard[2].filtered);  // n: frontmost sample
    EXPECT_EQ(l.standard[5].rc_index, miUint(miRC_IMAGE_COVERAGE));
    ASSERT_EQ(l.user.size(), 3u);
    EXPECT_EQ(l.user[0].name, "fb0");
    EXPECT_EQ(l.user[0].type.depth, FbDepth::f32);
    EXPECT_TRUE(l.user[0].filtered);
    EXPECT_EQ(l.user[1].name, "fb1");
    EXPECT_TRUE(l.user[1].filtered);  // colour default
    EXPECT_EQ(l.user[2].index, 3);
    EXPECT_EQ(l.user[2].type.data, FbData::z);
    EXPECT_FALSE(l.user[2].filtered);
    EXPECT_EQ(l.user[2].rc_index, miUint(miRC_IMAGE_USER + 3));
    EXPECT_EQ(l.sample_words(), (std::vector<uint32_t>{4, 4, 0, 1}));
    EXPECT_EQ(l.find("fb3"), &l.user[2]);
    EXPECT_EQ(l.find("n"), &l.standard[2]);
}

TEST_F(LayoutTest, NamedFramebuffersFollowTheOldIndices) {
    Camera cam;
    Options opt;
    opt.settings.push_back(old_buffer(2, "rgb", 2));
    cam.framebuffers.push_back(named("diffuse", {{"datatype", text_value("rgba_h")}, {"filtering", bool_value(false)}}));
    cam.framebuffers.push_back(named("ids", {{"datatype", text_value("tag")}, {"filtering", bool_value(true)}}));
    cam.framebuffers.push_back(named("main", {{"datatype", text_value("rgba_fp")}, {"primary", bool_value(true)},
                                              {"filtering", bool_value(false)}}));
    cam.framebuffers.push_back(named("depth", {{"datatype", text_value("z")}, {"user", bool_value(false)},
                                               {"filtering", bool_value(true)}}));
    cam.framebuffers.push_back(named("spec", {}));  // no datatype: rgba
    FramebufferLayout l;
    ASSERT_TRUE(framebuffer_layout(cam, &opt, l, diags));
    ASSERT_EQ(l.user.size(), 4u);
    EXPECT_EQ(l.user[0].name, "fb2");
    EXPECT_EQ(l.user[1].name, "diffuse");
    EXPECT_EQ(l.user[1].index, 3);
    EXPECT_FALSE(l.user[1].filtered);
    EXPECT_EQ(l.user[2].name, "ids");
    EXPECT_EQ(l.user[2].index, 4);
    EXPECT_FALSE(l.user[2].filtered);  // tags are never averaged
    EXPECT_EQ(l.user[3].name, "spec");
    EXPECT_EQ(l.user[3].index, 5);
    EXPECT_FALSE(l.standard[0].filtered);  // `primary on` set the standard colour's filtering
    EXPECT_TRUE(l.standard[1].filtered);   // `user off` z: the standard depth
    FrameImage img;
    l.add_user_buffers(img);
    img.resize(3, 2);
    ASSERT_EQ(img.user.size(), 4u);
    EXPECT_EQ(img.user[1].data.size(), 3u * 2 * 4);
    EXPECT_EQ(img.user[2].labels.size(), 6u);
    EXPECT_EQ(img.user_by_index(3), &img.user[1]);
    EXPECT_EQ(img.find_user("ids"), &img.user[2]);
}

TEST_F(LayoutTest, UnknownDatatypeIsLocated) {
    Camera cam;
    cam.framebuffers.push_back(named("x", {{"datatype", text_value("rgba_32", 27)}}));
    Options opt;
    opt.settings.push_back(old_buffer(0, "vector", 4));
    FramebufferLayout l;
    EXPECT_FALSE(framebuffer_layout(cam, &opt, l, diags));
    ASSERT_EQ(ids(), (std::vector<std::string>{"framebuffer-type", "framebuffer-type"}));
    EXPECT_EQ(diags.all()[0].location.line, 3u);  // the options' type string
    EXPECT_EQ(diags.all()[0].location.column, 20u);
    EXPECT_NE(diags.all()[0].message.find("'vector'"), std::string::npos);
    EXPECT_EQ(diags.all()[1].location.column, 27u);
    EXPECT_NE(diags.all()[1].message.find("framebuffer 'x': unknown frame buffer type 'rgba_32'"), std::string::npos);
    EXPECT_TRUE(l.user.empty());
}

TEST_F(LayoutTest, MentalRayTypesMirageLacksAreWarnings) {
    Camera cam;
    cam.framebuffers.push_back(named("v", {{"datatype", text_value("vta", 27)}}));
    cam.framebuffers.push_back(named("ok", {{"datatype", text_value("rgba")}}));
    Options opt;
    opt.settings.push_back(old_buffer(0, "+rgbe", 4));
    FramebufferLayout l;
    EXPECT_TRUE(framebuffer_layout(cam, &opt, l, diags));
    EXPECT_EQ(ids(), (std::vector<std::string>{"framebuffer-unsupported", "framebuffer-unsupported"}));
    EXPECT_EQ(diags.all()[0].severity, Severity::warning);
    EXPECT_NE(diags.all()[1].message.find("'vta'"), std::string::npos);
    ASSERT_EQ(l.user.size(), 1u);
    EXPECT_EQ(l.user[0].name, "ok");
    EXPECT_EQ(l.user[0].index, 0);
}

TEST_F(LayoutTest, IndexOutOfRange) {
    Camera cam;
    Options opt;
    opt.settings.push_back(old_buffer(64, "rgba", 2));
    opt.settings.push_back(old_buffer(-1, "rgba", 3));
    opt.settings.push_back(old_buffer(1e12, "rgba", 4));  // never allocates by the number
    FramebufferLayout l;
    EXPECT_FALSE(framebuffer_layout(cam, &opt, l, diags));
    EXPECT_EQ(ids(), (std::vector<std::string>{"framebuffer-index", "framebuffer-index", "framebuffer-index"}));
    EXPECT_EQ(diags.all()[0].location.column, 18u);
}

// ---------------------------------------------------------------- samples into pixels

namespace {

struct PixelsTest : ::testing::Test {
    void SetUp() override {
        Options opt;
        opt.settings.push_back(old_buffer(0, "+rgba_fp", 2));  // filtered colour
        opt.settings.push_back(old_buffer(1, "-rgba_fp", 3));  // unfiltered colour
        opt.settings.push_back(old_buffer(2, "+s", 4));        // filtered scalar
        opt.settings.push_back(old_buffer(3, "tag", 5));
        opt.settings.push_back(old_buffer(4, "+n", 6));         // filtered vector
        ASSERT_TRUE(framebuffer_layout(Camera{}, &opt, layout, diags));
        layout.add_user_buffers(img);
        img.resize(4, 4);
    }
    void put_colour(FramebufferPixels& fb, int index, miColor c) { EXPECT_TRUE(fb.store().put(index, &c)); }
    const float* px(int index, int x, int y) const {
        const UserBuffer* u = img.user_by_index(index);
        return u->data.data() + img.index(x, y) * size_t(u->components);
    }
    SourceFiles files;
    Diagnostics diags{files};
    FramebufferLayout layout;
    FrameImage img;
    ThreadContext ctx;
};

}  // namespace

TEST_F(PixelsTest, FilteredIsTheWeightedMeanUnfilteredTheSampleNearestTheCentre) {
    FramebufferPixels fb(layout);
    fb.begin_pixel(ctx, 2, 1);  // centre (2.5, 1.5)
    EXPECT_EQ(ctx.framebuffers, &fb.store());
    // Sample A at (2.1, 1.1), weight 1: colour (1, 0, 0, 1); s = 2; tag 7.
    put_colour(fb, 0, {1, 0, 0, 1});
    put_colour(fb, 1, {1, 0, 0, 1});
    float s = 2;
    EXPECT_TRUE(fb.store().put(2, &s));
    miUint tag = 7;
    EXPECT_TRUE(fb.store().put(3, &tag));
    fb.end_sample(ctx, 1.0f, 2.1f, 1.1f);
    EXPECT_FALSE(fb.store().written(0));  // emptied for the next sample
    // Sample B at (2.6, 1.4), weight 3: colour (0, 1, 0, 0.5); s = 6; tag 9. Nearer the centre.
    put_colour(fb, 0, {0, 1, 0, 0.5f});
    put_colour(fb, 1, {0, 1, 0, 0.5f});
    s = 6;
    fb.store().put(2, &s);
    tag = 9;
    fb.store().put(3, &tag);
    fb.end_sample(ctx, 3.0f, 2.6f, 1.4f);
    // Sample C at (2.9, 1.9), weight 2: writes nothing (it does not count in the means).
    fb.end_sample(ctx, 2.0f, 2.9f, 1.9f);
    fb.end_pixel(ctx, 2, 1, img);
    // Filtered: (1 * A + 3 * B) / 4 = (0.25, 0.75, 0, 0.625); s = (2 + 18) / 4 = 5.
    const float* f = px(0, 2, 1);
    EXPECT_FLOAT_EQ(f[0], 0.25f);
    EXPECT_FLOAT_EQ(f[1], 0.75f);
    EXPECT_FLOAT_EQ(f[2], 0.0f);
    EXPECT_FLOAT_EQ(f[3], 0.625f);
    EXPECT_FLOAT_EQ(px(2, 2, 1)[0], 5.0f);
    // Unfiltered: B (distance^2 0.02) beats A (0.32).
    const float* u = px(1, 2, 1);
    EXPECT_EQ(u[1], 1.0f);
    EXPECT_EQ(u[3], 0.5f);
    EXPECT_EQ(img.user_by_index(3)->labels[img.index(2, 1)], 9u);
    // No sample wrote the normal buffer; other pixels are untouched.
    EXPECT_EQ(px(4, 2, 1)[0], 0.0f);
    EXPECT_EQ(px(0, 1, 1)[0], 0.0f);
}

TEST_F(PixelsTest, EveryPixelStartsEmpty) {
    FramebufferPixels fb(layout);
    fb.begin_pixel(ctx, 0, 0);
    put_colour(fb, 0, {1, 1, 1, 1});
    miVector n{0, 0, 1};
    fb.store().put(4, &n);
    fb.end_sample(ctx, 1, 0.5f, 0.5f);
    fb.end_pixel(ctx, 0, 0, img);
    fb.begin_pixel(ctx, 1, 0);
    n = {1, 0, 0};
    fb.store().put(4, &n);
    fb.end_sample(ctx, 0.5f, 1.5f, 0.5f);
    fb.end_pixel(ctx, 1, 0, img);
    EXPECT_EQ(px(0, 0, 0)[0], 1.0f);
    EXPECT_EQ(px(0, 1, 0)[0], 0.0f);  // the previous pixel's colour does not leak
    EXPECT_EQ(px(4, 0, 0)[2], 1.0f);
    EXPECT_EQ(px(4, 1, 0)[0], 1.0f);  // a single sample's value, whatever its weight
    EXPECT_EQ(px(4, 1, 0)[2], 0.0f);
}

TEST_F(PixelsTest, ZeroWeightsFallBackToTheNearestSample) {
    FramebufferPixels fb(layout);
    fb.begin_pixel(ctx, 3, 3);
    put_colour(fb, 0, {0.5f, 0, 0, 1});
    fb.end_sample(ctx, 0.0f, 3.0f, 3.0f);
    put_colour(fb, 0, {0.25f, 0, 0, 1});
    fb.end_sample(ctx, 0.0f, 3.5f, 3.4f);
    fb.end_pixel(ctx, 3, 3, img);
    EXPECT_EQ(px(0, 3, 3)[0], 0.25f);
}

TEST_F(PixelsTest, StoreRejectsUnknownIndices) {
    FramebufferPixels fb(layout);
    miColor c{1, 1, 1, 1};
    EXPECT_FALSE(fb.store().put(5, &c));
    EXPECT_FALSE(fb.store().put(-1, &c));
    EXPECT_FALSE(fb.store().put(0, nullptr));
    miColor back{9, 9, 9, 9};
    EXPECT_FALSE(fb.store().get(0, &back));  // nothing written this sample
    EXPECT_EQ(back.r, 9.0f);
    EXPECT_TRUE(fb.store().put(0, &c));
    EXPECT_TRUE(fb.store().get(0, &back));
    EXPECT_EQ(back.r, 1.0f);
}

// ---------------------------------------------------------------- from .mi text

TEST_F(LayoutTest, FromSceneText) {
    Database db;
    ReaderOptions ro;
    ro.use_env_include_path = false;
    Reader reader(db, files, diags, ro);
    const std::string text =
        "options \"opt\" frame buffer 0 \"rgba\" frame buffer 2 \"+s_fp\" end options\n"
        "camera \"cam\"\n"
        "    framebuffer \"spec\" datatype \"rgb_h\" filtering off filename \"spec.exr\" filetype \"exr\"\n"
        "    framebuffer \"bad\" datatype \"quaternion\"\n"
        "    output \"-fb2\" \"exr\" \"s.exr\"\n"
        "end camera\n";
    ASSERT_TRUE(reader.read_string("fb.mi", text));
    const Options* opt = db.find_as<Options>("opt", ElementKind::options);
    const Camera* cam = db.find_as<Camera>("cam", ElementKind::camera);
    ASSERT_TRUE(opt && cam);
    FramebufferLayout l;
    EXPECT_FALSE(framebuffer_layout(*cam, opt, l, diags));
    ASSERT_EQ(ids(), std::vector<std::string>{"framebuffer-type"});
    EXPECT_EQ(diags.all()[0].location.line, 4u);
    EXPECT_EQ(diags.all()[0].location.column, 32u);  // the datatype string
    ASSERT_EQ(l.user.size(), 3u);  // both `frame buffer` statements are kept
    EXPECT_EQ(l.user[0].name, "fb0");
    EXPECT_EQ(l.user[1].name, "fb2");
    EXPECT_EQ(l.user[1].type.data, FbData::scalar);
    EXPECT_FALSE(l.user[1].filtered);  // the output's '-' overrides the '+' of the declaration
    EXPECT_EQ(l.user[2].name, "spec");
    EXPECT_EQ(l.user[2].index, 3);
    EXPECT_EQ(l.user[2].type.depth, FbDepth::half);
    EXPECT_FALSE(l.user[2].filtered);
}
