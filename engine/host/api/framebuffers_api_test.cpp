// mi_fb_put / mi_fb_get and the output-image functions (api_framebuffers.cpp), called as a
// shader calls them.
#include <gtest/gtest.h>

#include <vector>

#include "engine/host/framebuffer_store.h"
#include "engine/host/thread_context.h"
#include "shader.h"

using namespace mirage;

TEST(FramebufferApi, PutAndGetReachTheThreadsStore) {
    FramebufferStore store;
    store.configure({4, 0, 1});  // 0: colour, 1: none, 2: scalar
    ThreadContext ctx;
    ctx.framebuffers = &store;
    miState state{};
    state.ts = reinterpret_cast<miTs*>(&ctx);
    miColor c{0.25f, 0.5f, 0.75f, 1};
    EXPECT_EQ(mi_fb_put(&state, 0, &c), miTRUE);
    float s = 3.5f;
    EXPECT_EQ(mi_fb_put(&state, 2, &s), miTRUE);
    EXPECT_EQ(mi_fb_put(&state, 1, &s), miFALSE);  // no buffer 1
    EXPECT_EQ(mi_fb_put(&state, 7, &s), miFALSE);
    miColor back{};
    EXPECT_EQ(mi_fb_get(&state, 0, &back), miTRUE);
    EXPECT_EQ(back.g, 0.5f);
    EXPECT_EQ(back.a, 1.0f);
    float sb = 0;
    EXPECT_EQ(mi_fb_get(&state, 2, &sb), miTRUE);
    EXPECT_EQ(sb, 3.5f);
    store.clear_sample();
    EXPECT_EQ(mi_fb_get(&state, 2, &sb), miFALSE);  // a new sample starts empty
    // Without a store (outside a render): nothing, no crash.
    ThreadContext bare;
    state.ts = reinterpret_cast<miTs*>(&bare);
    EXPECT_EQ(mi_fb_put(&state, 0, &c), miFALSE);
    EXPECT_EQ(mi_output_image_open(&state, miRC_IMAGE_RGBA), nullptr);
}

TEST(FramebufferApi, OutputImagesByRcIndex) {
    // A 3 x 2 frame: colour (4 floats), depth (1), normal (3), labels.
    std::vector<float> colour(6 * 4, 0.0f), depth(6, 0.0f), normal(6 * 3, 0.0f);
    std::vector<miUint> labels(6, 0u);
    miImg_image rgba{3, 2, 4, colour.data(), nullptr}, z{3, 2, 1, depth.data(), nullptr},
        n{3, 2, 3, normal.data(), nullptr}, tag{3, 2, 1, nullptr, labels.data()};
    FramebufferStore store;
    store.images = {&rgba, &z, &n, nullptr, &tag};
    ThreadContext ctx;
    ctx.framebuffers = &store;
    miState state{};
    state.ts = reinterpret_cast<miTs*>(&ctx);
    EXPECT_EQ(mi_output_image_open(&state, miRC_IMAGE_RGBA), &rgba);
    EXPECT_EQ(mi_output_image_open(&state, miRC_IMAGE_M), nullptr);
    EXPECT_EQ(mi_output_image_open(&state, miRC_IMAGE_USER), nullptr);

    const miColor c{0.1f, 0.2f, 0.3f, 0.4f};
    mi_img_put_color(&rgba, &c, 2, 1);  // pixel index 1 * 3 + 2 = 5
    EXPECT_EQ(colour[5 * 4 + 2], 0.3f);
    miColor g{};
    mi_img_get_color(&rgba, &g, 2, 1);
    EXPECT_EQ(g.a, 0.4f);
    mi_img_put_color(&rgba, &c, 3, 0);  // outside: ignored
    mi_img_put_color(&rgba, &c, -1, 0);
    mi_img_get_color(&rgba, &g, 0, 2);  // outside: zero
    EXPECT_EQ(g.r, 0.0f);
    EXPECT_EQ(g.a, 0.0f);
    mi_img_put_color(nullptr, &c, 0, 0);  // null image: nothing

    mi_img_put_depth(&z, 7.5f, 1, 0);
    float d = 0;
    mi_img_get_depth(&z, &d, 1, 0);
    EXPECT_EQ(d, 7.5f);
    EXPECT_EQ(depth[1], 7.5f);
    mi_img_get_scalar(&z, &d, 0, 0);
    EXPECT_EQ(d, 0.0f);

    const miVector v{1, -2, 3};
    mi_img_put_normal(&n, &v, 0, 1);
    miVector w{};
    mi_img_get_normal(&n, &w, 0, 1);
    EXPECT_EQ(w.y, -2.0f);
    EXPECT_EQ(normal[3 * 3 + 2], 3.0f);

    mi_img_put_label(&tag, 4000000001u, 1, 1);
    miUint l = 0;
    mi_img_get_label(&tag, &l, 1, 1);
    EXPECT_EQ(l, 4000000001u);
    mi_img_get_color(&tag, &g, 0, 0);  // a label image has no colour: zero, no crash
    EXPECT_EQ(g.r, 0.0f);
}
