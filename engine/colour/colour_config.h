// Colour management: the OpenColorIO config of a render job, its working space and the CPU
// transforms mirage applies (texture colour space -> working space; working space -> the
// encoding of an output file).
//
// The config comes from --ocio-config FILE, else $OCIO, else mirage's own config
// (<bin>/../share/mirage/ocio/config.ocio, the same file compiled in when it is not there:
// engine/colour/config.ocio). The working space is --working-space (or the options'
// `colorprofile`), else the config's scene_linear role. Integer outputs get a display and view
// (--display, --view; else the config's default display and its default view).
//
// Transforms are made once (OpenColorIO CPU processors, cached by the config) and are
// thread-safe; applying one to a pixel neither allocates nor locks. This header exposes no
// OpenColorIO type: engine/colour is the only folder that includes OpenColorIO.
//
// Diagnostic ids (docs/diagnostics.md): colour-config (a config that cannot be read or is
// invalid, or lacks what mirage needs), colour-space (a colour space, display or view name the
// config does not have; the message lists what it has).
#pragma once
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"

namespace mirage {

struct ColourSettings {
    std::string config_file;      // --ocio-config FILE; empty: $OCIO, then mirage's own
    bool use_environment = true;  // read $OCIO
    std::string working_space;    // --working-space NAME; empty: the config's scene_linear role
    std::string working_origin = "--working-space";  // who named it, for messages
    std::string display, view;    // --display, --view; empty: the config's defaults
};

// One colour transform (an OpenColorIO CPU processor).
class ColourTransform {
public:
    ~ColourTransform();
    ColourTransform(const ColourTransform&) = delete;
    ColourTransform& operator=(const ColourTransform&) = delete;

    // True when it changes nothing (mirage then skips it).
    bool identity() const { return identity_; }
    // One pixel in place: R, G, B (alpha, if any, is left as it is).
    void apply_rgb(float* rgb) const;
    // `count` packed pixels of `channels` (3 or 4) floats in place; alpha is left as it is.
    void apply(float* pixels, size_t count, int channels) const;
    const std::string& source() const { return source_; }
    const std::string& target() const { return target_; }

private:
    friend class ColourConfig;
    struct Impl;
    ColourTransform(std::unique_ptr<Impl> impl, std::string source, std::string target, bool identity);
    std::unique_ptr<Impl> impl_;
    std::string source_, target_;
    bool identity_ = false;
};

class ColourConfig {
public:
    // Loads the config the settings name and checks the working space, display and view. Null
    // after an error (reported, without a location: these come from the command line).
    static std::unique_ptr<ColourConfig> load(const ColourSettings& settings, Diagnostics& diags);
    // mirage's own config with its defaults (linear Rec.709 working space, sRGB display), made
    // once per process: for callers that set no config (tests, tools).
    static const ColourConfig& builtin();
    // The text of mirage's own config, as compiled in.
    static const char* builtin_text();
    ~ColourConfig();
    ColourConfig(const ColourConfig&) = delete;
    ColourConfig& operator=(const ColourConfig&) = delete;

    const std::string& name() const { return name_; }      // the config's own name
    const std::string& origin() const { return origin_; }  // where it came from, for the summary
    const std::string& working_space() const { return working_; }
    const std::string& display() const { return display_; }
    const std::string& view() const { return view_; }
    // The colour space the display and view encode into (the name integer outputs carry).
    const std::string& display_space() const { return display_space_; }

    // The canonical name of a colour space, alias or role; empty when the config has none.
    std::string resolve(std::string_view name) const;
    // True for a data space (`isdata`): never converted.
    bool is_data(const std::string& space) const;
    // The space 8-bit textures are read in: "sRGB" (or the ACES studio config's "sRGB - Texture",
    // "srgb_tx"); empty when the config has none.
    const std::string& srgb_space() const { return srgb_; }
    // The space float textures without metadata are read in: the scene_linear role.
    const std::string& linear_space() const { return linear_; }
    // "a, b, c": the config's colour spaces, for messages.
    std::string space_list() const;
    // "sRGB (Standard, Raw), Rec.709 (Standard, Raw)": its displays and views, for messages.
    std::string display_list() const;

    // Cached transforms, owned by the config (the pointers stay valid while it lives). `space`
    // is a canonical name (resolve()); null with `error` set when OpenColorIO refuses.
    const ColourTransform* to_working(const std::string& space, std::string* error) const;
    const ColourTransform* from_working(const std::string& space, std::string* error) const;
    // Working space -> `display`/`view` (empty: this config's display and view).
    const ColourTransform* to_display(const std::string& display, const std::string& view, std::string* error) const;
    // Working space values raised to 1 / `gamma` (the options' `gamma` for integer outputs).
    const ColourTransform* gamma(double gamma, std::string* error) const;

private:
    struct Impl;
    ColourConfig();
    const ColourTransform* cached(const std::string& key, const std::string& source, const std::string& target,
                                  int kind, double value, std::string* error) const;

    std::unique_ptr<Impl> impl_;
    std::string name_, origin_, working_, display_, view_, display_space_, srgb_, linear_;
    mutable std::mutex mutex_;  // only while a transform is made
    mutable std::vector<std::pair<std::string, std::unique_ptr<ColourTransform>>> transforms_;
};

}  // namespace mirage
