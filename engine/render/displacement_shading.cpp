#include "engine/render/displacement_shading.h"

#include <algorithm>
#include <vector>

#include "engine/host/state_data.h"
#include "engine/scene/elements.h"

namespace mirage {

namespace {

class ShaderDisplacer final : public Displacer {
public:
    ShaderDisplacer(const ShaderRuntime& runtime, ThreadContext& ctx, const Object& o, const Placement& p)
        : runtime_(runtime), ctx_(ctx), object_(o), placement_(p) {
        if (!p.materials.empty()) placement_material_ = runtime.tag_of(p.materials.front());
    }

    // The displacement shader of a material, and the material's tag.
    const miFunction* shader_of(const MaterialRef& m, miTag& tag) const {
        tag = placement_material_;
        if (m.name) {
            if (const miTag t = runtime_.tag_of(*m.name)) tag = t;
        } else if (m.label >= 0 && placement_.material_array && object_.tagged &&
                   size_t(m.label) < placement_.materials.size()) {
            if (const miTag t = runtime_.tag_of(placement_.materials[size_t(m.label)])) tag = t;
        }
        const MaterialShaders* shaders = runtime_.material(tag);
        return shaders ? shaders->slot(MaterialSlot::displace) : nullptr;
    }

    bool displaces(const MaterialRef& m) const override {
        miTag tag = 0;
        return shader_of(m, tag) != nullptr;
    }

    bool displace(const MaterialRef& m, const DisplacementInput& in, double out[3]) override {
        miTag tag = 0;
        const miFunction* f = shader_of(m, tag);
        if (!f) return false;
        const Arena::Mark mark = ctx_.arena.mark();
        ctx_.par_random_counter = 0;
        miState state;
        runtime_.prepare_state(state, ctx_);
        state.type = miRAY_DISPLACE;
        state.point = {float(in.point[0]), float(in.point[1]), float(in.point[2])};
        state.normal = {float(in.normal[0]), float(in.normal[1]), float(in.normal[2])};
        state.normal_geom = state.normal;
        state.org = state.point;
        state.dir = {-state.normal.x, -state.normal.y, -state.normal.z};
        state.dot_nd = -1;
        state.dist = 0;
        state.material = tag;
        state.instance = placement_.instance ? placement_.instance->tag : 0;
        state.label = object_.label ? static_cast<miUint>(*object_.label) : 0u;
        const int spaces = std::min(in.tex_count, MAX_TEX);
        const float* t = in.tex;
        for (int i = 0; i < spaces; ++i) {
            float v[3] = {0, 0, 0};
            for (int c = 0; c < in.tex_dims[i] && c < 3; ++c) v[c] = t[c];
            tex_[i] = {v[0], v[1], v[2]};
            t += in.tex_dims[i];
        }
        state.tex_list = tex_;
        if (StateData* d = state_data(&state)) d->num_textures = spaces;  // miQ_NUM_TEXTURES
        // The result buffer fits whatever the shader is declared to return (a colour shader in
        // the displace slot, such as mib_color_intensity, writes a miColor): its first scalar is
        // the offset.
        if (result_.size() * sizeof(float) < f->result_size) result_.resize(f->result_size / sizeof(float) + 1);
        std::fill(result_.begin(), result_.end(), 0.0f);
        const miBoolean ok = runtime_.call(f, result_.data(), &state, miSHADER_DISPLACE);
        const double offset = result_[0];
        ctx_.arena.release(mark);
        if (!ok) return false;
        out[0] = double(state.point.x) + double(offset) * in.normal[0];
        out[1] = double(state.point.y) + double(offset) * in.normal[1];
        out[2] = double(state.point.z) + double(offset) * in.normal[2];
        return true;
    }

private:
    const ShaderRuntime& runtime_;
    ThreadContext& ctx_;
    const Object& object_;
    const Placement& placement_;
    miTag placement_material_ = 0;
    miVector tex_[MAX_TEX]{};
    std::vector<float> result_ = std::vector<float>(16);  // 64 bytes, grown for larger results
};

}  // namespace

std::unique_ptr<Displacer> make_shader_displacer(const ShaderRuntime& runtime, ThreadContext& ctx, const Object& o,
                                                 const Placement& placement) {
    auto d = std::make_unique<ShaderDisplacer>(runtime, ctx, o, placement);
    // Worth refining only if some material the placement can give has a displacement shader.
    MaterialRef none;
    bool any = d->displaces(none);
    for (const std::string& name : o.material_names) {
        MaterialRef r;
        r.name = &name;
        any = any || d->displaces(r);
    }
    for (size_t l = 0; !any && l < placement.materials.size(); ++l) {
        MaterialRef r;
        r.label = int64_t(l);
        any = d->displaces(r);
    }
    if (!any) return nullptr;
    return d;
}

}  // namespace mirage
