// The frame being rendered: float RGBA colour plus depth, normal, motion, label, coverage and
// user frame buffers, in raster order (row 0 is the BOTTOM row, as mental ray's raster space;
// writers flip it); and the camera's file outputs written from it.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/colour/colour_config.h"
#include "engine/core/diagnostics.h"
#include "engine/scene/elements.h"
#include "shader.h"

namespace mirage {

// The data type of a frame buffer, as `output "type"`, `frame buffer n "type"` and
// `framebuffer ... datatype "type"` spell it: rgba, rgb, a (alpha), s (scalar) with an optional
// depth suffix _16, _h or _fp; z, n, m, tag and coverage take none.
enum class FbData : uint8_t { rgba, rgb, alpha, scalar, z, n, m, tag, coverage };
enum class FbDepth : uint8_t { byte, u16, half, f32 };  // "", _16, _h, _fp
struct FbType {
    FbData data = FbData::rgba;
    FbDepth depth = FbDepth::byte;
};
// Case-insensitive; false for anything else (bit, vta, vts, rgbe, ... are not produced).
bool parse_fb_type(std::string_view text, FbType& out);
// Values per pixel: rgba 4; rgb, n, m 3; the others 1.
int fb_components(FbData d);
bool fb_is_colour(FbData d);  // rgba, rgb, alpha: display-encoded in integer files

// A user frame buffer of the frame: what shaders stored with mi_fb_put, folded into pixels.
struct UserBuffer {
    std::string name;  // "fb<n>" for `frame buffer n`, else the framebuffer statement's name
    int index = 0;     // mi_fb_put index; mi_output_image_open index miRC_IMAGE_USER + index
    FbType type;
    int components = 1;
    std::vector<float> data;      // width * height * components (all types but tag)
    std::vector<uint32_t> labels;  // width * height (tag)
};

struct FrameImage {
    int width = 0, height = 0;
    std::vector<miColor> color;    // width * height, scene-linear, premultiplied by alpha
    std::vector<float> depth;      // camera-space distance along -z of the first hit (0: none)
    std::vector<miVector> normal;  // world-space shading normal of the first hit
    std::vector<miVector> motion;  // raster-space motion (pixels over the shutter) of the first hit
    std::vector<uint32_t> label;   // label / tag of the first hit object
    std::vector<float> coverage;   // fraction of samples that hit something
    std::vector<UserBuffer> user;  // by index order; sized by resize() once listed

    void resize(int w, int h);  // also sizes (and zeroes) the user buffers already listed
    size_t index(int x, int y) const { return size_t(y) * size_t(width) + size_t(x); }
    const UserBuffer* find_user(std::string_view name) const;
    const UserBuffer* user_by_index(int index) const;
};

struct OutputOptions {
    std::string override_path;  // -o FILE: replaces the file of the first colour output
    // Metadata written into every file whose format has a header for it (EXR, TIFF, PNG, JPEG):
    std::string scene_path;     // mirage:scene
    std::string camera_name;    // mirage:camera
    std::string filter;         // mirage:filter, e.g. "box 1 1"
    std::string samples;        // mirage:samples, e.g. "min 0 max 2"
    double render_seconds = -1; // mirage:render_seconds (omitted when negative)
    std::string date_time;      // DateTime "YYYY:MM:DD HH:MM:SS" (empty: now, UTC)
    // Camera `output` shader entries, called in statement order between the file outputs
    // (`ordinal` counts shader entries from 0); false stops nothing but fails the result. Unset:
    // output shaders are skipped.
    std::function<bool(size_t ordinal)> run_output_shader;
    // Colour: the job's config (null: ColourConfig::builtin()), whose working space the frame is
    // in. `integer_encoding` is what 8- and 16-bit colour outputs get (null: the config's display
    // and view), named `integer_space` in their metadata.
    const ColourConfig* colour = nullptr;
    const ColourTransform* integer_encoding = nullptr;
    std::string integer_space;
    // The colour space an output's `colorprofile` stands for (profile_colour_space()); unset: the
    // profile's name itself.
    std::function<std::string(const std::string& profile)> profile_space;
};

// Runs the camera's output statements in order: file outputs (`output "rgb" "png" "x.png"`;
// any FbType, "fb<n>" or a user frame buffer's name) written through OpenImageIO to a temporary
// file in the same folder renamed into place, so a failed write never touches an earlier image;
// output shaders through `run_output_shader`, so a file after a shader has the changed frame.
// Then the `framebuffer` statements with a `filename` (mental ray writes those after output
// shading). Outputs naming the same EXR file become one multi-layer file, written at the last
// statement naming it: the first colour output keeps R G B (A), the others get layer-prefixed
// channels (Z, N.X N.Y N.Z, M.X M.Y M.Z, tag, coverage, <name>.R ... for user buffers).
// 8- and 16-bit integer files get straight colour (divided by alpha) through the display and
// view transform (OutputOptions::integer_encoding: by default the config's, sRGB) and linear
// alpha; half and float files stay in the working space, premultiplied. An output's
// `colorprofile` (or a framebuffer's) replaces either with the transform to that colour space
// (layered EXR files stay in the working space). oiio:ColorSpace names the space of the colour
// channels (data outputs: the config's data space). Errors are located at the output statement:
// [output-format] for a format mirage cannot write (or that cannot hold the data; mental ray's
// "ct", "pic", "qntpal", ... are rejected so), [output-write] naming the file, [colour-space]
// for a colorprofile the config does not have.
// Types with no data (a misspelt type, an undefined fb<n>) are skipped with a warning
// [output-type]. Returns false if any output could not be written.
bool write_outputs(const Camera& camera, const FrameImage& image, const OutputOptions& options, Diagnostics& diags);

}  // namespace mirage
