// mirage_gen_polygon_scene OUT.mi SIZE_MB
//
// Writes a self-contained, valid mi3 scene of about SIZE_MB MiB (2^20 bytes) of polygon geometry,
// for benchmarking the .mi reader: a shader declaration block, options, a camera and its instance,
// a point light and its instance, one material, then as many polygon objects as it takes (each a
// wavy height-field grid of 20k-60k vectors: positions, then normals), each with an instance, and
// finally the root instgroup and the render statement.
//
// Every vector is written with 6 significant digits; vertices are `v i n j`; the faces mix
// triangles (`c "m" a b c`) and quads (`p "m" a b c d`), counter-clockwise seen from +Y. The
// output is deterministic: a fixed-seed LCG drives every choice, so the same SIZE_MB always gives
// byte-identical files.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

constexpr double kMiB = 1024.0 * 1024.0;

// Knuth's MMIX LCG; the high bits are the good ones.
class Lcg {
public:
    explicit Lcg(uint64_t seed) : state_(seed) {}
    uint32_t next() {
        state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<uint32_t>(state_ >> 32);
    }
    // Uniform in [0, 1).
    float unit() { return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f); }
    float range(float lo, float hi) { return lo + (hi - lo) * unit(); }
    uint32_t below(uint32_t n) { return static_cast<uint32_t>((static_cast<uint64_t>(next()) * n) >> 32); }

private:
    uint64_t state_;
};

// Buffered writer: text is formatted straight into a large buffer that is written out in blocks.
class Writer {
public:
    explicit Writer(std::FILE* f) : file_(f), buf_(kCapacity) {}
    ~Writer() { flush(); }
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    void put(std::string_view s) {
        reserve(s.size());
        std::memcpy(buf_.data() + used_, s.data(), s.size());
        used_ += s.size();
    }
    void put(char c) {
        reserve(1);
        buf_[used_++] = c;
    }
    void put_uint(uint64_t v) {
        reserve(24);
        auto r = std::to_chars(buf_.data() + used_, buf_.data() + buf_.size(), v);
        used_ = static_cast<size_t>(r.ptr - buf_.data());
    }
    void put_int(int64_t v) {
        reserve(24);
        auto r = std::to_chars(buf_.data() + used_, buf_.data() + buf_.size(), v);
        used_ = static_cast<size_t>(r.ptr - buf_.data());
    }
    // 6 significant digits, %g style ("0.123457", "-12.5", "3.8147e-06"); -0 is written as 0.
    void put_float(float v) {
        reserve(32);
        if (v == 0.0f) v = 0.0f;
        auto r = std::to_chars(buf_.data() + used_, buf_.data() + buf_.size(), v,
                               std::chars_format::general, 6);
        used_ = static_cast<size_t>(r.ptr - buf_.data());
    }
    void put_vec(float x, float y, float z) {
        put_float(x);
        put(' ');
        put_float(y);
        put(' ');
        put_float(z);
        put('\n');
    }
    void put_quoted(std::string_view s) {
        put('"');
        put(s);
        put('"');
    }
    void flush() {
        if (used_ == 0) return;
        if (std::fwrite(buf_.data(), 1, used_, file_) != used_) failed_ = true;
        written_ += used_;
        used_ = 0;
    }
    // Bytes handed to the file so far, including what is still buffered.
    uint64_t size() const { return written_ + used_; }
    bool failed() const { return failed_; }

private:
    static constexpr size_t kCapacity = 16u << 20;
    void reserve(size_t n) {
        if (used_ + n > buf_.size()) flush();
    }
    std::FILE* file_;
    std::vector<char> buf_;
    size_t used_ = 0;
    uint64_t written_ = 0;
    bool failed_ = false;
};

void write_header(Writer& w, double size_mib) {
    w.put("# mi3 polygon benchmark scene written by mirage_gen_polygon_scene (target ");
    w.put_uint(static_cast<uint64_t>(size_mib));
    w.put(" MiB).\n# Deterministic; regenerate rather than edit.\n\n");

    // Self-contained: the two shaders used are declared here instead of $include "base.mi".
    w.put(
        "declare shader color \"mib_illum_lambert\" (color \"ambient\", color \"diffuse\", "
        "array light \"lights\") version 2 end declare\n"
        "declare shader color \"mib_light_point\" (color \"color\", boolean \"shadow\", "
        "scalar \"factor\", boolean \"atten\", scalar \"start\", scalar \"stop\") version 1 end declare\n\n");

    w.put(
        "options \"opt\"\n"
        "    object space\n"
        "    samples 0 2\n"
        "    contrast 0.1 0.1 0.1\n"
        "    trace depth 2 2 4\n"
        "    shadow on\n"
        "end options\n\n");

    // Camera at world (0, 40, 160) looking down -Z; the instance carries world -> camera.
    w.put(
        "camera \"cam\"\n"
        "    output \"rgba\" \"exr\" \"polygons.exr\"\n"
        "    focal 1\n"
        "    aperture 1\n"
        "    aspect 1.33333\n"
        "    resolution 640 480\n"
        "    clip 0.1 10000\n"
        "end camera\n\n"
        "instance \"cam_i\" \"cam\"\n"
        "    transform 1 0 0 0  0 1 0 0  0 0 1 0  0 -40 -160 1\n"
        "end instance\n\n");

    w.put(
        "light \"light\"\n"
        "    \"mib_light_point\" (\"color\" 1 1 1, \"shadow\" on, \"factor\" 1)\n"
        "    origin 0 0 0\n"
        "end light\n\n"
        "instance \"light_i\" \"light\"\n"
        "    transform 1 0 0 0  0 1 0 0  0 0 1 0  -50 -200 -100 1\n"
        "end instance\n\n");

    w.put(
        "material \"m\"\n"
        "    \"mib_illum_lambert\" (\"ambient\" 0.05 0.05 0.05, \"diffuse\" 0.7 0.7 0.7, "
        "\"lights\" [\"light_i\"])\n"
        "end material\n\n");
}

// One object: a (nx+1) x (nz+1) grid height field y = f(x, z), its analytic normals, and faces
// that are quads or triangle pairs per cell. 2 (nx+1)(nz+1) vectors in [20k, 60k].
void write_object(Writer& w, Lcg& rng, uint64_t index) {
    const uint32_t nx = 99 + rng.below(74);  // 100..173 points per row
    const uint32_t nz = 99 + rng.below(74);
    const uint32_t px = nx + 1, pz = nz + 1;
    const uint32_t points = px * pz;

    const float size = rng.range(6.0f, 10.0f);
    const float amp = rng.range(0.2f, 1.5f);
    const float fx = rng.range(0.3f, 2.0f), fz = rng.range(0.3f, 2.0f);
    const float phx = rng.range(0.0f, 6.2831853f), phz = rng.range(0.0f, 6.2831853f);
    const float jitter = 0.15f * size / static_cast<float>(std::max(nx, nz));
    const uint32_t quad_percent = 20 + rng.below(61);  // 20%..80% of the cells are quads

    const std::string name = "o" + std::to_string(index);
    w.put("object ");
    w.put_quoted(name);
    w.put("\n    visible on\n    shadow on\n    trace on\n    group\n");

    // Positions, then normals. Grid point (i, k) is vector i + k*px; its normal is that + points.
    std::vector<float> grad_x(points), grad_z(points);
    for (uint32_t k = 0; k < pz; ++k) {
        for (uint32_t i = 0; i < px; ++i) {
            float x = (static_cast<float>(i) / static_cast<float>(nx) - 0.5f) * size;
            float z = (static_cast<float>(k) / static_cast<float>(nz) - 0.5f) * size;
            x += rng.range(-jitter, jitter);
            z += rng.range(-jitter, jitter);
            const float sx = std::sin(fx * x + phx), cx = std::cos(fx * x + phx);
            const float sz = std::sin(fz * z + phz), cz = std::cos(fz * z + phz);
            const float y = amp * sx * cz;
            grad_x[i + k * px] = amp * fx * cx * cz;    // dy/dx
            grad_z[i + k * px] = -amp * fz * sx * sz;   // dy/dz
            w.put_vec(x, y, z);
        }
    }
    for (uint32_t p = 0; p < points; ++p) {
        const float gx = grad_x[p], gz = grad_z[p];
        const float inv = 1.0f / std::sqrt(gx * gx + 1.0f + gz * gz);
        w.put_vec(-gx * inv, inv, -gz * inv);
    }

    // Vertices: vertex p = position p with normal p + points.
    for (uint32_t p = 0; p < points; ++p) {
        w.put("v ");
        w.put_uint(p);
        w.put(" n ");
        w.put_uint(p + points);
        w.put('\n');
    }

    // Faces. Cell corners a=(i,k) b=(i+1,k) c=(i+1,k+1) d=(i,k+1); a d c b is counter-clockwise
    // seen from +Y (the side the normals face).
    for (uint32_t k = 0; k < nz; ++k) {
        for (uint32_t i = 0; i < nx; ++i) {
            const uint32_t a = i + k * px, b = a + 1, d = a + px, c = d + 1;
            if (rng.below(100) < quad_percent) {
                w.put("p \"m\" ");
                w.put_uint(a);
                w.put(' ');
                w.put_uint(d);
                w.put(' ');
                w.put_uint(c);
                w.put(' ');
                w.put_uint(b);
                w.put('\n');
            } else {
                w.put("c \"m\" ");
                w.put_uint(a);
                w.put(' ');
                w.put_uint(d);
                w.put(' ');
                w.put_uint(c);
                w.put("\nc \"m\" ");
                w.put_uint(a);
                w.put(' ');
                w.put_uint(c);
                w.put(' ');
                w.put_uint(b);
                w.put('\n');
            }
        }
    }
    w.put("    end group\nend object\n\n");

    // Objects are laid out on a 16-wide grid in the XZ plane. The instance transform maps world
    // to object space, so it holds the inverse (negated) translation.
    const int64_t col = static_cast<int64_t>(index % 16), row = static_cast<int64_t>(index / 16);
    w.put("instance ");
    w.put_quoted(name + "_i");
    w.put(' ');
    w.put_quoted(name);
    w.put("\n    material \"m\"\n    transform 1 0 0 0  0 1 0 0  0 0 1 0  ");
    w.put_int(-(col * 12 - 90));
    w.put(" 0 ");
    w.put_int(row * 12);
    w.put(" 1\nend instance\n\n");
}

void write_footer(Writer& w, uint64_t objects) {
    w.put("instgroup \"root\"\n    \"cam_i\"\n    \"light_i\"\n");
    for (uint64_t i = 0; i < objects; ++i) {
        w.put("    \"o");
        w.put_uint(i);
        w.put("_i\"\n");
    }
    w.put("end instgroup\n\nrender \"root\" \"cam_i\" \"opt\"\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s OUT.mi SIZE_MB\n"
                             "  writes a valid mi3 polygon scene of about SIZE_MB MiB (2^20 bytes)\n",
                     argc > 0 ? argv[0] : "mirage_gen_polygon_scene");
        return 2;
    }
    const char* out_path = argv[1];
    char* end = nullptr;
    const double size_mib = std::strtod(argv[2], &end);
    if (end == argv[2] || *end != '\0' || !(size_mib > 0) || size_mib > 1e6) {
        std::fprintf(stderr, "mirage_gen_polygon_scene: SIZE_MB must be a positive number, got '%s'\n", argv[2]);
        return 2;
    }
    const auto target = static_cast<uint64_t>(size_mib * kMiB);

    std::FILE* f = std::fopen(out_path, "wb");
    if (!f) {
        std::fprintf(stderr, "mirage_gen_polygon_scene: cannot write %s: %s\n", out_path,
                     std::generic_category().message(errno).c_str());
        return 1;
    }
    uint64_t objects = 0;
    uint64_t bytes = 0;
    bool failed = false;
    {
        Writer w(f);
        Lcg rng(0x6d69726167650001ull);  // fixed seed
        write_header(w, size_mib);
        // The footer is about 12 bytes per object; stop once the objects reach the target.
        while (w.size() + 12 * objects < target) {
            write_object(w, rng, objects);
            ++objects;
        }
        write_footer(w, objects);
        w.flush();
        bytes = w.size();
        failed = w.failed();
    }
    if (std::fclose(f) != 0) failed = true;
    if (failed) {
        std::fprintf(stderr, "mirage_gen_polygon_scene: write error on %s\n", out_path);
        return 1;
    }
    std::printf("wrote %s: %llu objects, %.1f MiB\n", out_path, static_cast<unsigned long long>(objects),
                static_cast<double>(bytes) / kMiB);
    return 0;
}
