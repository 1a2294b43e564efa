// shader.h 8.20: frame buffers and output images. mi_fb_put / mi_fb_get store and read the
// current eye sample's value of a user frame buffer in the thread's FramebufferStore (the
// renderer folds the samples into pixels); the output-image functions give output shaders the
// finished frame's buffers by miRC_IMAGE_* index. Outside a render (no store): miFALSE / NULL.
// The mi_img_* functions do nothing (get: zero) for a null image or a pixel outside it, as
// mental ray's; images are float, so puts store the value unchanged (no clipping, gamma or
// dithering: that happens when a file is written).
#include "engine/host/framebuffer_store.h"
#include "engine/host/thread_context.h"
#include "shader.h"

namespace {

mirage::FramebufferStore* store_of(const miState* state) {
    const mirage::ThreadContext* ctx = mirage::context_of(state);
    return ctx ? ctx->framebuffers : nullptr;
}

// The first component of pixel (x, y), or null outside the image.
float* pixel(miImg_image* img, int x, int y) {
    if (!img || !img->f || x < 0 || y < 0 || x >= img->width || y >= img->height) return nullptr;
    return img->f + (size_t(y) * size_t(img->width) + size_t(x)) * size_t(img->components);
}
miUint* label_pixel(miImg_image* img, int x, int y) {
    if (!img || !img->u || x < 0 || y < 0 || x >= img->width || y >= img->height) return nullptr;
    return img->u + size_t(y) * size_t(img->width) + size_t(x);
}

float get_scalar(miImg_image* img, int x, int y) {
    if (const float* p = pixel(img, x, y)) return p[0];
    if (const miUint* u = label_pixel(img, x, y)) return float(*u);
    return 0.0f;
}
void put_scalar(miImg_image* img, float v, int x, int y) {
    if (float* p = pixel(img, x, y)) p[0] = v;
}

}  // namespace

extern "C" {

miBoolean mi_fb_put(miState* state, int fb, void* data) {
    mirage::FramebufferStore* s = store_of(state);
    return s && s->put(fb, data) ? miTRUE : miFALSE;
}
miBoolean mi_fb_get(miState* state, int fb, void* data) {
    const mirage::FramebufferStore* s = store_of(state);
    return s && s->get(fb, data) ? miTRUE : miFALSE;
}

miImg_image* mi_output_image_open(miState* state, miUint idx) {
    const mirage::FramebufferStore* s = store_of(state);
    return s ? s->image(idx) : nullptr;
}
void mi_output_image_close(miState*, miUint) {}  // the frame owns its buffers

// Colour: 4 components as stored; 3 (vectors) with alpha 1; 1 (scalars) replicated.
void mi_img_get_color(miImg_image* image, miColor* color, int x, int y) {
    if (!color) return;
    *color = miColor{0, 0, 0, 0};
    const float* p = pixel(image, x, y);
    if (!p) return;
    if (image->components >= 4) *color = miColor{p[0], p[1], p[2], p[3]};
    else if (image->components == 3) *color = miColor{p[0], p[1], p[2], 1.0f};
    else *color = miColor{p[0], p[0], p[0], p[0]};
}
void mi_img_put_color(miImg_image* image, const miColor* color, int x, int y) {
    float* p = color ? pixel(image, x, y) : nullptr;
    if (!p) return;
    if (image->components >= 4) {
        p[0] = color->r, p[1] = color->g, p[2] = color->b, p[3] = color->a;
    } else if (image->components == 3) {
        p[0] = color->r, p[1] = color->g, p[2] = color->b;
    } else {
        p[0] = color->a;  // a one-component colour buffer is an alpha buffer
    }
}
void mi_img_get_scalar(miImg_image* image, float* value, int x, int y) {
    if (value) *value = get_scalar(image, x, y);
}
void mi_img_put_scalar(miImg_image* image, float value, int x, int y) { put_scalar(image, value, x, y); }
void mi_img_get_depth(miImg_image* image, float* depth, int x, int y) {
    if (depth) *depth = get_scalar(image, x, y);
}
void mi_img_put_depth(miImg_image* image, float depth, int x, int y) { put_scalar(image, depth, x, y); }
void mi_img_get_normal(miImg_image* image, miVector* normal, int x, int y) {
    if (!normal) return;
    *normal = miVector{0, 0, 0};
    const float* p = pixel(image, x, y);
    if (p && image->components >= 3) *normal = miVector{p[0], p[1], p[2]};
}
void mi_img_put_normal(miImg_image* image, const miVector* normal, int x, int y) {
    float* p = normal ? pixel(image, x, y) : nullptr;
    if (p && image->components >= 3) p[0] = normal->x, p[1] = normal->y, p[2] = normal->z;
}
void mi_img_get_label(miImg_image* image, miUint* label, int x, int y) {
    if (!label) return;
    const miUint* u = label_pixel(image, x, y);
    *label = u ? *u : 0u;
}
void mi_img_put_label(miImg_image* image, miUint label, int x, int y) {
    if (miUint* u = label_pixel(image, x, y)) *u = label;
}

}  // extern "C"
