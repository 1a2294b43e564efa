// The frame buffers of a render job and how shader-written samples become their pixels.
//
// Layout. The standard buffers (rgba, z, n, m, tag, coverage: FrameImage's own channels) are
// always there. User buffers come from
//   - the options' old `frame buffer n "type"` (n = 0..kMaxUserBuffers-1, the mi_fb_put index;
//     written with camera `output "fb<n>" ...`), and
//   - the camera's mi3.6+ `framebuffer "name" datatype "type" [filename ... filetype ...]
//     [filtering on|off] [user on|off] [primary on|off]`. A buffer is a user buffer unless it is
//     `primary on` (it then names the standard colour buffer) or `user off` with a standard
//     datatype (it then names that standard buffer). Named user buffers take the indices after
//     the highest old-style one, in statement order [mirage's choice: mental ray gives them
//     through mi::shader::Access_fb, which mirage does not declare].
// A `+` or `-` before a type (`"+rgba_fp"`) and `filtering on|off` say whether the buffer is
// filtered. Default: colour and scalar types filtered, z n m tag coverage not (mental ray's
// "frontmost sample" buffers). Tag buffers are never filtered (an average label means nothing).
// Errors: [framebuffer-type] an unknown datatype, [framebuffer-index] an index out of range;
// warning [framebuffer-unsupported] for mental ray types mirage lacks (bit, vta, vts, rgbe).
//
// Samples. Shaders store the current eye sample's value with mi_fb_put into the thread's
// FramebufferStore (engine/host/framebuffer_store.h). FramebufferPixels folds each sample into
// the pixel when the sampler ends it: a filtered buffer averages the samples that wrote it,
// weighted by the sampler's weight; an unfiltered one keeps the value of the written sample
// nearest the pixel centre (ties: the first). A pixel no sample wrote keeps 0. No allocation
// after construction. The pixel sampler calls, per render thread:
//     FramebufferPixels fb(layout);                  // once per thread
//     fb.begin_pixel(ctx, x, y);                     // before the first sample of pixel (x, y)
//     ... eye sample ...;  fb.end_sample(ctx, weight, raster_x, raster_y);  // after each sample
//     fb.end_pixel(ctx, x, y, image);                // writes the pixel of every user buffer
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/host/framebuffer_store.h"
#include "engine/scene/elements.h"
#include "engine/render/image.h"

struct miFunction;

namespace mirage {

struct ThreadContext;
class ShaderRuntime;

constexpr int kMaxUserBuffers = 64;

struct FramebufferSpec {
    std::string name;  // standard: "rgba", "z", ...; user: "fb<n>" or the statement's name
    SourceLocation loc;
    FbType type;
    bool filtered = false;
    bool user = false;  // filled by mi_fb_put (index valid)
    int index = -1;     // mi_fb_put index of a user buffer
    miUint rc_index = 0;  // mi_output_image_open index (miRC_IMAGE_*)
};

struct FramebufferLayout {
    std::vector<FramebufferSpec> standard;  // rgba z n m tag coverage, in miRC_IMAGE_* order
    std::vector<FramebufferSpec> user;      // by index
    const FramebufferSpec* find(std::string_view name) const;  // standard or user, by name
    const FramebufferSpec* user_index(int index) const;
    // mi_fb_put words per index 0 .. max index (0 for unused indices): FramebufferStore::configure.
    std::vector<uint32_t> sample_words() const;
    // Lists the user buffers in `image` (call before image.resize).
    void add_user_buffers(FrameImage& image) const;
};

// Values mi_fb_put copies for a buffer type: colours a miColor (4 floats), n and m a miVector,
// the others one float (tag: one miUint).
int fb_sample_words(FbData d);

// The layout of a job from its camera and options. False if an error was reported (the layout
// then holds the buffers that were valid).
bool framebuffer_layout(const Camera& camera, const Options* options, FramebufferLayout& out, Diagnostics& diags);

class FramebufferPixels {
public:
    explicit FramebufferPixels(const FramebufferLayout& layout);
    FramebufferPixels(const FramebufferPixels&) = delete;
    FramebufferPixels& operator=(const FramebufferPixels&) = delete;

    // Points ctx.framebuffers at this thread's store and starts pixel (x, y) (its centre is
    // x + 0.5, y + 0.5 in raster space).
    void begin_pixel(ThreadContext& ctx, int x, int y);
    // Folds the sample the shaders just stored (at raster position raster_x, raster_y) into the
    // pixel, then empties the store for the next sample.
    void end_sample(ThreadContext& ctx, float weight, float raster_x, float raster_y);
    // Writes pixel (x, y) of every user buffer of `image` (listed by add_user_buffers).
    void end_pixel(ThreadContext& ctx, int x, int y, FrameImage& image);

    FramebufferStore& store() { return store_; }

private:
    struct Accumulator {
        float sum[4] = {0, 0, 0, 0};
        float weight = 0;
        uint32_t nearest[4] = {0, 0, 0, 0};
        float nearest_d2 = 0;
        uint32_t samples = 0;  // samples that wrote the buffer
    };
    struct Slot {
        int index = -1;
        FbData data = FbData::rgba;
        bool filtered = false;
        int words = 0;
    };
    std::vector<Slot> slots_;
    std::vector<Accumulator> acc_;  // by slot
    FramebufferStore store_;
    float centre_x_ = 0.5f, centre_y_ = 0.5f;
};

// Runs output shader `f` (a camera `output` shader) on the finished frame: a fresh state of
// type miRAY_OUTPUT called as miSHADER_OUTPUT on `ctx`'s thread, with mi_output_image_open
// giving the frame's buffers (miRC_IMAGE_RGBA .. COVERAGE, miRC_IMAGE_USER + n). Returns the
// shader's result (false also if it crashed: the fault is reported by the host).
bool run_output_shader(const ShaderRuntime& runtime, const miFunction* f, FrameImage& image, ThreadContext& ctx);

}  // namespace mirage
