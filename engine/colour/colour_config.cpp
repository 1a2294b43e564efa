#include "engine/colour/colour_config.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/core/install_layout.h"

namespace mirage {

extern const char* const kMirageBuiltinOcioConfig;  // builtin_config.cpp, generated from config.ocio

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace {

// The kinds of cached transform (part of the cache key).
enum TransformKind { kToWorking, kFromWorking, kToDisplay, kGamma };

std::string builtin_config_path() {
    const std::string bin = executable_dir();
    if (bin.empty()) return {};
    return (fs::path(bin) / "../share/mirage/ocio/config.ocio").lexically_normal().string();
}

}  // namespace

struct ColourTransform::Impl {
    OCIO::ConstCPUProcessorRcPtr cpu;
};

ColourTransform::ColourTransform(std::unique_ptr<Impl> impl, std::string source, std::string target, bool identity)
    : impl_(std::move(impl)), source_(std::move(source)), target_(std::move(target)), identity_(identity) {}

ColourTransform::~ColourTransform() = default;

void ColourTransform::apply_rgb(float* rgb) const {
    if (!identity_) impl_->cpu->applyRGB(rgb);
}

void ColourTransform::apply(float* pixels, size_t count, int channels) const {
    if (identity_ || count == 0) return;
    if (channels == 3) {
        OCIO::PackedImageDesc desc(pixels, long(count), 1, 3);
        impl_->cpu->apply(desc);
        return;
    }
    // RGBA rows: OpenColorIO's processors leave alpha as it is for these transforms; applying
    // per pixel keeps it so whatever the config holds.
    for (size_t i = 0; i < count; ++i) impl_->cpu->applyRGB(pixels + i * size_t(channels));
}

struct ColourConfig::Impl {
    OCIO::ConstConfigRcPtr config;
};

ColourConfig::ColourConfig() : impl_(std::make_unique<Impl>()) {}
ColourConfig::~ColourConfig() = default;

const char* ColourConfig::builtin_text() {
    return kMirageBuiltinOcioConfig;
}

std::unique_ptr<ColourConfig> ColourConfig::load(const ColourSettings& s, Diagnostics& diags) {
    auto cfg = std::unique_ptr<ColourConfig>(new ColourConfig());
    std::string path, from;
    if (!s.config_file.empty()) {
        path = s.config_file;
        from = "--ocio-config";
    } else if (const char* env = s.use_environment ? std::getenv("OCIO") : nullptr; env && *env) {
        path = env;
        from = "$OCIO";
    }
    try {
        if (!path.empty()) {
            std::error_code ec;
            if (!fs::is_regular_file(path, ec)) {
                diags.error({}, "colour-config",
                            "cannot read the OpenColorIO config '" + path + "' (" + from + "): no such file");
                return nullptr;
            }
            cfg->impl_->config = OCIO::Config::CreateFromFile(path.c_str());
            cfg->origin_ = path + ", " + from;
        } else {
            const std::string own = builtin_config_path();
            std::error_code ec;
            if (!own.empty() && fs::is_regular_file(own, ec)) {
                path = own;
                from = "mirage's own";
                cfg->impl_->config = OCIO::Config::CreateFromFile(own.c_str());
                cfg->origin_ = own + ", mirage's own";
            } else {
                from = "mirage's own, compiled in";
                std::istringstream text(builtin_text());
                cfg->impl_->config = OCIO::Config::CreateFromStream(text);
                cfg->origin_ = "mirage's own, compiled in";
            }
        }
        cfg->impl_->config->validate();
    } catch (const OCIO::Exception& e) {
        diags.error({}, "colour-config",
                    "cannot use the OpenColorIO config " + (path.empty() ? std::string("(") + from + ")" : "'" + path + "' (" + from + ")") +
                        ": " + e.what());
        return nullptr;
    }
    const OCIO::ConstConfigRcPtr& c = cfg->impl_->config;
    cfg->name_ = c->getName() && *c->getName() ? c->getName() : fs::path(path).filename().string();
    if (cfg->name_.empty()) cfg->name_ = "unnamed";

    cfg->linear_ = cfg->resolve(OCIO::ROLE_SCENE_LINEAR);
    if (s.working_space.empty()) {
        if (cfg->linear_.empty()) {
            diags.error({}, "colour-config",
                        "the OpenColorIO config " + cfg->origin_ +
                            " has no scene_linear role; name the working space with --working-space (it has: " +
                            cfg->space_list() + ")");
            return nullptr;
        }
        cfg->working_ = cfg->linear_;
    } else {
        cfg->working_ = cfg->resolve(s.working_space);
        if (cfg->working_.empty()) {
            diags.error({}, "colour-space",
                        "working space '" + s.working_space + "' (" + s.working_origin + "): the OpenColorIO config '" + cfg->name_ +
                            "' has no such colour space (it has: " + cfg->space_list() + ")");
            return nullptr;
        }
    }
    if (cfg->linear_.empty()) cfg->linear_ = cfg->working_;
    for (const char* n : {"sRGB", "sRGB - Texture", "srgb_tx", "srgb_texture"}) {
        cfg->srgb_ = cfg->resolve(n);
        if (!cfg->srgb_.empty()) break;
    }

    cfg->display_ = s.display.empty() ? std::string(c->getDefaultDisplay()) : s.display;
    bool display_found = false;
    for (int i = 0; i < c->getNumDisplays(); ++i)
        if (cfg->display_ == c->getDisplay(i)) display_found = true;
    if (!display_found) {
        diags.error({}, "colour-space",
                    "display '" + cfg->display_ + "': the OpenColorIO config '" + cfg->name_ +
                        "' has no such display (displays and views: " + cfg->display_list() + ")");
        return nullptr;
    }
    cfg->view_ = s.view.empty() ? std::string(c->getDefaultView(cfg->display_.c_str())) : s.view;
    const char* dvs = c->getDisplayViewColorSpaceName(cfg->display_.c_str(), cfg->view_.c_str());
    if (!dvs || !*dvs) {
        diags.error({}, "colour-space",
                    "view '" + cfg->view_ + "' of display '" + cfg->display_ + "': the OpenColorIO config '" +
                        cfg->name_ + "' has no such view (displays and views: " + cfg->display_list() + ")");
        return nullptr;
    }
    cfg->display_space_ = cfg->resolve(dvs);
    if (cfg->display_space_.empty()) cfg->display_space_ = dvs;  // a named display colour space
    return cfg;
}

const ColourConfig& ColourConfig::builtin() {
    static const std::unique_ptr<ColourConfig> config = [] {
        SourceFiles files;
        Diagnostics diags(files);
        ColourSettings s;
        s.use_environment = false;
        auto c = load(s, diags);
        if (!c) std::abort();  // the compiled-in config is tested: it always loads
        return c;
    }();
    return *config;
}

std::string ColourConfig::resolve(std::string_view name) const {
    if (name.empty()) return {};
    const std::string n(name);
    // Roles (scene_linear, data, ...), names and aliases; OpenColorIO compares them without
    // regard to case.
    OCIO::ConstColorSpaceRcPtr cs = impl_->config->getColorSpace(n.c_str());
    return cs ? cs->getName() : std::string();
}

bool ColourConfig::is_data(const std::string& space) const {
    OCIO::ConstColorSpaceRcPtr cs = impl_->config->getColorSpace(space.c_str());
    return cs && cs->isData();
}

std::string ColourConfig::space_list() const {
    std::string s;
    const OCIO::ConstConfigRcPtr& c = impl_->config;
    const int n = c->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL);
    for (int i = 0; i < n; ++i)
        s += (i ? ", " : "") + std::string(c->getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL,
                                                                         OCIO::COLORSPACE_ALL, i));
    return s;
}

std::string ColourConfig::display_list() const {
    std::string s;
    const OCIO::ConstConfigRcPtr& c = impl_->config;
    for (int i = 0; i < c->getNumDisplays(); ++i) {
        const char* d = c->getDisplay(i);
        s += (i ? ", " : "") + std::string(d) + " (";
        for (int v = 0; v < c->getNumViews(d); ++v) s += (v ? ", " : "") + std::string(c->getView(d, v));
        s += ")";
    }
    return s;
}

const ColourTransform* ColourConfig::cached(const std::string& key, const std::string& source,
                                            const std::string& target, int kind, double value,
                                            std::string* error) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [k, t] : transforms_)
        if (k == key) return t.get();
    try {
        const OCIO::ConstConfigRcPtr& c = impl_->config;
        OCIO::ConstProcessorRcPtr p;
        switch (kind) {
            case kToWorking: p = c->getProcessor(source.c_str(), working_.c_str()); break;
            case kFromWorking: p = c->getProcessor(working_.c_str(), target.c_str()); break;
            case kToDisplay: {
                const size_t bar = key.find('\n', 2);
                const std::string display = key.substr(2, bar - 2), view = key.substr(bar + 1);
                p = c->getProcessor(working_.c_str(), display.c_str(), view.c_str(), OCIO::TRANSFORM_DIR_FORWARD);
                break;
            }
            default: {
                OCIO::ExponentTransformRcPtr e = OCIO::ExponentTransform::Create();
                const double v[4] = {value, value, value, 1.0};
                e->setValue(v);
                e->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
                // Negative values pass through unchanged (mental ray's gamma has no meaning there).
                e->setNegativeStyle(OCIO::NEGATIVE_PASS_THRU);
                p = c->getProcessor(e);
                break;
            }
        }
        OCIO::ConstCPUProcessorRcPtr cpu = p->getOptimizedCPUProcessor(OCIO::OPTIMIZATION_DEFAULT);
        auto impl = std::make_unique<ColourTransform::Impl>();
        impl->cpu = cpu;
        const bool identity = cpu->isIdentity();
        transforms_.emplace_back(
            key, std::unique_ptr<ColourTransform>(new ColourTransform(std::move(impl), source, target, identity)));
        return transforms_.back().second.get();
    } catch (const OCIO::Exception& e) {
        if (error) *error = e.what();
        return nullptr;
    }
}

const ColourTransform* ColourConfig::to_working(const std::string& space, std::string* error) const {
    return cached("i\n" + space, space, working_, kToWorking, 0, error);
}

const ColourTransform* ColourConfig::from_working(const std::string& space, std::string* error) const {
    return cached("o\n" + space, working_, space, kFromWorking, 0, error);
}

const ColourTransform* ColourConfig::to_display(const std::string& display, const std::string& view,
                                                std::string* error) const {
    const std::string d = display.empty() ? display_ : display, v = view.empty() ? view_ : view;
    const char* space = impl_->config->getDisplayViewColorSpaceName(d.c_str(), v.c_str());
    return cached("d\n" + d + "\n" + v, working_, space ? space : d + "/" + v, kToDisplay, 0, error);
}

const ColourTransform* ColourConfig::gamma(double g, std::string* error) const {
    std::ostringstream name;
    name << "Gamma" << g;
    return cached("g\n" + name.str(), working_, name.str(), kGamma, g, error);
}

}  // namespace mirage
