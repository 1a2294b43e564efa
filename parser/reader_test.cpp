// Reader behaviour that golden dumps show less directly: values bound to the right fields,
// render-time snapshots, the fast geometry paths, limits and hostile input.
#include "parser/reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/scene/dump.h"
#include "engine/scene/flatten.h"

namespace mirage {
namespace {

struct Read {
    SourceFiles files;
    Diagnostics diags{files};
    Database db;
    bool ok = false;
    std::vector<std::string> ids;
    explicit Read(std::string text, ReaderOptions opt = {}) {
        diags.set_max_errors(100);
        opt.use_env_include_path = false;
        Reader r(db, files, diags, opt);
        ok = r.read_string("t.mi", std::move(text));
        for (const auto& d : diags.all())
            if (d.severity == Severity::error) ids.push_back(d.id);
    }
    std::string dump() const {
        std::ostringstream os;
        dump_database(db, os);
        return os.str();
    }
};

TEST(Reader, LightTypeFollowsTheStatementsPresent) {
    Read r(R"(
declare shader "s" () end declare
light "pt" "s" () origin 1 2 3 end light
light "dir" "s" () direction 0 0 -2 end light
light "spot" "s" () origin 0 0 0 direction 0 0 -2 spread 0.9 end light
light "area" "s" () origin 0 0 0 rectangle 1 0 0 0 1 0 4 4 end light
)");
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.db.find_as<Light>("pt", ElementKind::light)->type(), LightType::point);
    const Light* dir = r.db.find_as<Light>("dir", ElementKind::light);
    EXPECT_EQ(dir->type(), LightType::directional);
    EXPECT_DOUBLE_EQ(dir->direction.z, -1);  // normalised
    const Light* spot = r.db.find_as<Light>("spot", ElementKind::light);
    EXPECT_EQ(spot->type(), LightType::spot);
    EXPECT_DOUBLE_EQ(spot->spread, 0.9);
    const Light* area = r.db.find_as<Light>("area", ElementKind::light);
    EXPECT_EQ(area->area, AreaShape::rectangle);
    EXPECT_EQ(area->area_samples, (std::vector<int64_t>{4, 4}));
}

TEST(Reader, OptionShorthandsAreKeptAsWritten) {
    Read r("options \"o\" samples 2 trace depth 3 contrast 0.1 0.2 0.3 \"my option\" 7 end options");
    ASSERT_TRUE(r.ok);
    const Options* o = r.db.find_as<Options>("o", ElementKind::options);
    ASSERT_EQ(o->settings.size(), 3u);
    EXPECT_EQ(o->settings[0].key, "samples");
    EXPECT_EQ(o->settings[1].key, "trace depth");
    EXPECT_EQ(o->settings[2].args.size(), 3u);
    ASSERT_EQ(o->string_options.size(), 1u);
    EXPECT_EQ(o->string_options[0].name, "my option");
}

TEST(Reader, InstanceFlagsUseTheTriStateEncoding) {
    Read r(R"(object "o" end object
instance "i" "o" visible on shadow off caustic 1 trace off end instance)");
    ASSERT_TRUE(r.ok);
    const Instance* i = r.db.find_as<Instance>("i", ElementKind::instance);
    EXPECT_EQ(i->flags.visible, 2);
    EXPECT_EQ(i->flags.shadow, 6);   // force cast off, receive on
    EXPECT_EQ(i->flags.caustic, 1);  // the 4-bit value as written
    EXPECT_EQ(i->flags.trace, 1);
}

TEST(Reader, EachRenderSeesTheSceneAsItWasThen) {
    std::vector<int64_t> widths;
    ReaderOptions opt;
    opt.on_render = [&](const RenderJob& job, Database& db) {
        const auto* inst = db.find_as<Instance>(job.camera_instance, ElementKind::instance);
        widths.push_back(db.find_as<Camera>(inst->item, ElementKind::camera)->xres);
    };
    Read r(R"(options "opt" end options
camera "cam" resolution 320 240 end camera
instance "cam_i" "cam" end instance
instgroup "root" "cam_i" end instgroup
render "root" "cam_i" "opt"
incremental camera "cam" resolution 640 480 end camera
render "root" "cam_i" "opt")", opt);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(widths, (std::vector<int64_t>{320, 640}));
    EXPECT_EQ(r.db.jobs.size(), 2u);
    EXPECT_EQ(r.db.find_as<Camera>("cam", ElementKind::camera)->yres, 480);
}

// The fast geometry scanners must give exactly what the token path gives. A '+' sign is legal
// for the lexer but refused by the scanners, so the second text takes the slow path throughout.
TEST(Reader, FastGeometryPathsMatchTheTokenPath) {
    std::ostringstream fast, slow;
    auto emit = [](std::ostringstream& os, bool plus) {
        const char* s = plus ? "+" : "";
        os << "object \"o\" group\n";
        uint32_t n = 3000;
        for (uint32_t i = 0; i < n; ++i)
            os << s << (i * 0.37) << " " << s << (i % 7) * 1.0e-3 << " -" << (i * 1.5e-7) << "\n";
        for (uint32_t i = 0; i < n; ++i) os << "v " << s << i << " n " << s << (n - 1 - i) << "\n";
        for (uint32_t i = 0; i + 2 < n; ++i) {
            os << (i % 2 ? "c" : "p") << (i % 3 ? " \"m\" " : " ") << s << i << " " << s << i + 1 << " " << s << i + 2 << "\n";
        }
        os << "end group end object\n";
    };
    emit(fast, false);
    emit(slow, true);
    Read a(fast.str()), b(slow.str());
    ASSERT_TRUE(a.ok) << a.ids.size();
    ASSERT_TRUE(b.ok);
    const Object* oa = a.db.find_as<Object>("o", ElementKind::object);
    ASSERT_EQ(oa->groups[0].vectors.size(), 3000u);
    ASSERT_EQ(oa->groups[0].polygons.size(), 2998u);
    EXPECT_EQ(a.dump(), b.dump());
}

TEST(Reader, FastPathsLeaveErrorsToTheTokenPath) {
    Read r("object \"o\" group 0 0 0 1 0 0 0 1 0 v 0 v 1 v 2 c 0 1 5 end group end object");
    ASSERT_EQ(r.ids.size(), 1u);
    EXPECT_EQ(r.ids[0], "index-range");
    EXPECT_EQ(r.diags.all()[0].location.column, 54u);  // the '5'
}

TEST(Reader, AbsurdCountsFailFastWithoutAllocating) {
    auto t0 = std::chrono::steady_clock::now();
    Read r("object \"o\" trilist vertex 4000000000 p triangle 4000000000 [ 0 0 0 ] [ 0 1 2 ] end trilist end object");
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_FALSE(r.ok);
    EXPECT_LT(s, 1.0);
    ASSERT_FALSE(r.ids.empty());
    EXPECT_TRUE(r.ids[0] == "limit" || r.ids[0] == "count-mismatch") << r.ids[0];
}

TEST(Reader, DeepNestingHitsTheLimitNotTheStack) {
    std::string deep = "declare shader \"s\" (array integer \"a\") end declare shader \"x\" \"s\" (\"a\" " +
                       std::string(100000, '[') + std::string(100000, ']') + ")";
    Read r(deep);
    EXPECT_FALSE(r.ok);
    ASSERT_FALSE(r.ids.empty());
    EXPECT_EQ(r.ids[0], "limit");
}

TEST(Reader, StopsAtTheErrorLimit) {
    std::string text;
    for (int i = 0; i < 100; ++i) text += "options \"o\" bogus end options\n";
    SourceFiles files;
    Diagnostics diags(files);
    diags.set_max_errors(5);
    Database db;
    Reader r(db, files, diags, ReaderOptions{});
    EXPECT_FALSE(r.read_string("t.mi", text));
    EXPECT_EQ(diags.error_count(), 5u);
}

TEST(Reader, IncludeSearchOrderAndCycles) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("mirage_include_test_" + std::to_string(::getpid()));
    fs::create_directories(dir / "scene");
    fs::create_directories(dir / "lib");
    std::ofstream(dir / "lib" / "x.mi") << "set \"from\" \"lib\"\n";
    std::ofstream(dir / "scene" / "x.mi") << "set \"from\" \"scene\"\n";
    std::ofstream(dir / "scene" / "cycle.mi") << "$include \"cycle.mi\"\n";
    std::ofstream(dir / "scene" / "main.mi")
        << "$include \"x.mi\"\n$ifeq \"from\" \"scene\"\noptions \"quoted_found_scene_dir\" end options\n$endif\n"
        << "$include <x.mi>\n$ifeq \"from\" \"lib\"\noptions \"angle_found_lib\" end options\n$endif\n";
    {
        SourceFiles files;
        Diagnostics diags(files);
        Database db;
        ReaderOptions opt;
        opt.include_dirs = {(dir / "lib").string()};
        Reader r(db, files, diags, opt);
        EXPECT_TRUE(r.read_file((dir / "scene" / "main.mi").string()));
        EXPECT_NE(db.find("quoted_found_scene_dir"), nullptr);
        EXPECT_NE(db.find("angle_found_lib"), nullptr);
    }
    {
        SourceFiles files;
        Diagnostics diags(files);
        Database db;
        Reader r(db, files, diags, ReaderOptions{});
        EXPECT_FALSE(r.read_file((dir / "scene" / "cycle.mi").string()));
        ASSERT_EQ(diags.error_count(), 1u);
        EXPECT_EQ(diags.all()[0].id, "include-cycle");
    }
    fs::remove_all(dir);
}

TEST(Reader, MessagesInIncludedFilesShowTheIncludeChain) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("mirage_chain_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "inner.mi") << "options \"o\"\n  resolution x\nend options\n";
    std::ofstream(dir / "middle.mi") << "# middle\n$include \"inner.mi\"\n";
    std::ofstream(dir / "top.mi") << "verbose on\n\n$include \"middle.mi\"\n";
    SourceFiles files;
    Diagnostics diags(files);
    std::ostringstream out;
    diags.set_stream(&out);
    Database db;
    Reader r(db, files, diags, ReaderOptions{});
    EXPECT_FALSE(r.read_file((dir / "top.mi").string()));
    std::string d = dir.string();
    std::string expected = "In file included from " + d + "/middle.mi:2:\n"
                           "                 from " + d + "/top.mi:3:\n" +
                           d + "/inner.mi:2:3: error: expected an option statement or 'end options', found 'resolution' [syntax]\n"
                           " 2 |   resolution x\n"
                           "   |   ^\n";
    EXPECT_EQ(out.str(), expected);
    fs::remove_all(dir);
}

TEST(Reader, UndeclaredShadersReadCompletelyAndAreReportedOncePerName) {
    Read r(R"(material "a" "lost_shader" ("x" 1) end material
material "b" "lost_shader" ("y" 2) end material
material "c" "other_lost" () end material)");
    EXPECT_EQ(r.ids, (std::vector<std::string>{"undeclared-shader", "undeclared-shader"}));
    const Material* b = r.db.find_as<Material>("b", ElementKind::material);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->slot(MaterialSlot::material)[0].params[0].name, "y");
    ReaderOptions lenient;
    lenient.undeclared_shader_is_error = false;
    Read w("material \"a\" \"lost_shader\" () end material", lenient);
    EXPECT_TRUE(w.ok);
    EXPECT_EQ(w.diags.warning_count(), 1u);
}

TEST(Reader, ValuesAreTypeCheckedAgainstDeclarations) {
    Read r(R"(declare shader "s" (integer "i", color "c", struct "st" { scalar "x" }, array vector "v") end declare
shader "ok" "s" ("i" 3, "c" 1 0 0, "st" { "x" 1.5 }, "v" [0 0 1, 1 0 0])
shader "bad" "s" ("i" 1.5, "c" 1 0, "st" { "y" 1 }, "v" [1])
)");
    EXPECT_EQ(r.ids, (std::vector<std::string>{"type-mismatch", "type-mismatch", "unknown-parameter", "type-mismatch"}));
}

}  // namespace
}  // namespace mirage
