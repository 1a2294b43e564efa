// What mi_fb_put / mi_fb_get and the output-image functions reach through the ThreadContext
// (ThreadContext::framebuffers). The host side only: the renderer (engine/render/framebuffers)
// sizes the store from the job's frame-buffer layout, reads it after every eye sample and points
// the output images at the finished frame.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#include "shader.h"

// The image behind a miImg_image* (opaque in shader.h): a view onto one buffer of the frame,
// raster order (row 0 at the bottom). Exactly one of `f` (float components) and `u` (labels)
// is set.
struct miImg_image {
    int width = 0, height = 0;
    int components = 0;  // floats per pixel in `f` (colour 4, vectors 3, scalars 1); `u`: 1
    float* f = nullptr;
    miUint* u = nullptr;
};

namespace mirage {

// The values the shaders of one eye sample stored with mi_fb_put, one slot per user frame
// buffer index. Sized once per render thread; put/get/clear never allocate.
class FramebufferStore {
public:
    // `words[i]`: the 32-bit words of buffer i's value (colour 4, vector 3, scalar and tag 1;
    // 0: no such buffer).
    void configure(const std::vector<uint32_t>& words) {
        offset_.assign(words.size() + 1, 0);
        for (size_t i = 0; i < words.size(); ++i) offset_[i + 1] = offset_[i] + words[i];
        values_.assign(offset_.back(), 0u);
        written_.assign(words.size(), 0);
    }
    int count() const { return int(written_.size()); }
    uint32_t words(int fb) const { return valid(fb) ? offset_[size_t(fb) + 1] - offset_[size_t(fb)] : 0; }

    // mi_fb_put: copies buffer fb's value (words(fb) words) for this sample. False: no such buffer.
    bool put(int fb, const void* data) {
        if (!valid(fb) || !data || words(fb) == 0) return false;
        std::memcpy(&values_[offset_[size_t(fb)]], data, words(fb) * 4u);
        written_[size_t(fb)] = 1;
        return true;
    }
    // mi_fb_get: this sample's value of buffer fb. False (data untouched) if not written yet.
    bool get(int fb, void* data) const {
        if (!valid(fb) || !data || !written_[size_t(fb)]) return false;
        std::memcpy(data, &values_[offset_[size_t(fb)]], words(fb) * 4u);
        return true;
    }
    bool written(int fb) const { return valid(fb) && written_[size_t(fb)]; }
    const uint32_t* value(int fb) const { return &values_[offset_[size_t(fb)]]; }
    // Forgets the sample's values (the next eye sample starts empty).
    void clear_sample() { std::fill(written_.begin(), written_.end(), uint8_t(0)); }

    // Output shaders: the frame's buffers by miRC_IMAGE_* index (null entries: no such buffer).
    std::vector<miImg_image*> images;
    miImg_image* image(miUint idx) const { return idx < images.size() ? images[idx] : nullptr; }

private:
    bool valid(int fb) const { return fb >= 0 && size_t(fb) < written_.size(); }
    std::vector<uint32_t> offset_;
    std::vector<uint32_t> values_;
    std::vector<uint8_t> written_;
};

}  // namespace mirage
