// Loading shader libraries and resolving shaders, against the real C plugins in testdata/.
#include "engine/host/shader_library.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace mirage {
namespace {

const std::string kPluginDir = MIRAGE_TEST_PLUGIN_DIR;
const std::string kOrderA = MIRAGE_TEST_ORDER_A_DIR;
const std::string kOrderB = MIRAGE_TEST_ORDER_B_DIR;
const std::string kSuffix = MIRAGE_TEST_PLUGIN_SUFFIX;

std::string lib(const std::string& stem) { return stem + kSuffix; }

template <class Fn>
Fn symbol(void* handle, const char* name) {
    void* p = dlsym(handle, name);
    return reinterpret_cast<Fn>(reinterpret_cast<uintptr_t>(p));
}

// Sets (or unsets) MI_LIBRARY_PATH for one scope and restores the previous value.
class EnvGuard {
public:
    explicit EnvGuard(const char* value) {
        if (const char* old = std::getenv("MI_LIBRARY_PATH")) old_ = old;
        if (value)
            setenv("MI_LIBRARY_PATH", value, 1);
        else
            unsetenv("MI_LIBRARY_PATH");
    }
    ~EnvGuard() {
        if (old_)
            setenv("MI_LIBRARY_PATH", old_->c_str(), 1);
        else
            unsetenv("MI_LIBRARY_PATH");
    }
    EnvGuard(const EnvGuard&) = delete;
    EnvGuard& operator=(const EnvGuard&) = delete;

private:
    std::optional<std::string> old_;
};

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

class ShaderLibrary : public ::testing::Test {
protected:
    void SetUp() override {
        file_ = files_.add("scene.mi", {}, SourceBuffer::from_string("link \"x.so\"\ndeclare shader\nuse\n"));
        link_loc_ = SourceLocation{file_, 1, 1, 0};
        decl_loc_ = SourceLocation{file_, 2, 1, 12};
        use_loc_ = SourceLocation{file_, 3, 1, 27};
    }

    // Only the given -L folders: no scene folder, no environment, no built-in folder.
    static SearchPath only(std::vector<std::string> dirs) {
        SearchPath s;
        s.dirs = std::move(dirs);
        s.use_environment = false;
        s.shader_dir.clear();
        return s;
    }

    LinkRequest link(const std::string& name) const { return LinkRequest{name, link_loc_}; }

    Declaration decl(const std::string& name, int64_t version) const {
        Declaration d;
        d.name = name;
        d.version = version;
        d.loc = decl_loc_;
        return d;
    }

    const Diagnostic& only_diagnostic(Severity severity) {
        // Exactly one error or warning (plus any notes attached to it).
        size_t n = 0;
        const Diagnostic* found = nullptr;
        for (const Diagnostic& d : diags_.all()) {
            if (d.severity == Severity::note) continue;
            ++n;
            found = &d;
        }
        EXPECT_EQ(n, 1u);
        if (!found) {
            static const Diagnostic none;
            return none;
        }
        EXPECT_EQ(found->severity, severity);
        return *found;
    }

    SourceFiles files_;
    Diagnostics diags_{files_};
    uint32_t file_ = 0;
    SourceLocation link_loc_, decl_loc_, use_loc_;
};

void expect_at(const SourceLocation& got, const SourceLocation& want) {
    EXPECT_EQ(got.file, want.file);
    EXPECT_EQ(got.line, want.line);
    EXPECT_EQ(got.column, want.column);
}

TEST_F(ShaderLibrary, LoadsAndResolvesAllFourEntryPoints) {
    ShaderLibraries libs;
    ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
    ASSERT_EQ(libs.libraries().size(), 1u);
    EXPECT_EQ(libs.libraries()[0].path, kPluginDir + "/" + lib("t_ok"));
    EXPECT_EQ(libs.libraries()[0].request, lib("t_ok"));

    ResolvedShader r = libs.resolve(decl("t_ok", 2), diags_, use_loc_);
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(static_cast<bool>(r));
    EXPECT_EQ(r.name, "t_ok");
    EXPECT_EQ(r.library, kPluginDir + "/" + lib("t_ok"));
    ASSERT_NE(r.version_fn, nullptr);
    ASSERT_NE(r.init, nullptr);
    ASSERT_NE(r.exit, nullptr);
    EXPECT_TRUE(r.has_version);
    EXPECT_EQ(r.version, 2);
    EXPECT_EQ(r.version_fn(), 2);
    EXPECT_TRUE(diags_.all().empty());

    miColor c{};
    EXPECT_EQ(r.shader(&c, nullptr, nullptr), miTRUE);
    EXPECT_FLOAT_EQ(c.r, 0.25f);
    EXPECT_FLOAT_EQ(c.g, 0.5f);
    EXPECT_FLOAT_EQ(c.b, 0.75f);
    EXPECT_FLOAT_EQ(c.a, 1.0f);

    // init and exit are the library's: its counters see the calls.
    void* h = libs.libraries()[0].handle;
    auto init_calls = symbol<int (*)(void)>(h, "t_ok_init_calls");
    auto exit_calls = symbol<int (*)(void)>(h, "t_ok_exit_calls");
    ASSERT_NE(init_calls, nullptr);
    ASSERT_NE(exit_calls, nullptr);
    miBoolean inst_req = miFALSE;
    r.init(nullptr, nullptr, &inst_req);
    EXPECT_EQ(inst_req, miTRUE);
    EXPECT_EQ(init_calls(), 1);
    r.exit(nullptr, nullptr);
    EXPECT_EQ(exit_calls(), 1);
}

TEST_F(ShaderLibrary, AbsolutePathIsUsedAsIs) {
    ShaderLibraries libs;
    std::string path = kPluginDir + "/" + lib("t_ok");
    ASSERT_TRUE(libs.load(link(path), only({}), diags_));
    EXPECT_EQ(libs.libraries().at(0).path, path);
    EXPECT_TRUE(libs.resolve(decl("t_ok", 2), diags_, use_loc_).ok());
    EXPECT_TRUE(diags_.all().empty());
}

TEST_F(ShaderLibrary, MissingVersionFunctionIsAWarningOnce) {
    ShaderLibraries libs;
    ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
    ResolvedShader r = libs.resolve(decl("t_nover", 0), diags_, use_loc_);
    ASSERT_TRUE(r.ok());
    EXPECT_FALSE(r.has_version);
    EXPECT_EQ(r.version_fn, nullptr);
    EXPECT_EQ(r.init, nullptr);
    EXPECT_EQ(r.exit, nullptr);
    miColor c{};
    EXPECT_EQ(r.shader(&c, nullptr, nullptr), miTRUE);
    EXPECT_FLOAT_EQ(c.r, 1.0f);

    const Diagnostic& d = only_diagnostic(Severity::warning);
    EXPECT_EQ(d.id, "no-version");
    EXPECT_TRUE(contains(d.message, "\"t_nover\"")) << d.message;
    EXPECT_TRUE(contains(d.message, "t_nover_version")) << d.message;
    EXPECT_TRUE(contains(d.message, kPluginDir + "/" + lib("t_ok"))) << d.message;
    expect_at(d.location, use_loc_);
    EXPECT_EQ(diags_.error_count(), 0u);
    EXPECT_EQ(diags_.warning_count(), 1u);

    // Resolving again uses the first result: no second warning, the same pointers.
    ResolvedShader again = libs.resolve(decl("t_nover", 0), diags_, use_loc_);
    EXPECT_EQ(again.shader, r.shader);
    EXPECT_EQ(diags_.warning_count(), 1u);
}

TEST_F(ShaderLibrary, VersionMismatchNamesShaderLibraryAndBothVersions) {
    ShaderLibraries libs;
    ASSERT_TRUE(libs.load(link(lib("t_v3")), only({kPluginDir}), diags_));
    ResolvedShader r = libs.resolve(decl("t_v3", 2), diags_, use_loc_);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.shader, nullptr);
    EXPECT_TRUE(r.has_version);
    EXPECT_EQ(r.version, 3);

    const Diagnostic& d = only_diagnostic(Severity::error);
    EXPECT_EQ(d.id, "shader-version");
    EXPECT_TRUE(contains(d.message, "\"t_v3\"")) << d.message;
    EXPECT_TRUE(contains(d.message, kPluginDir + "/" + lib("t_v3"))) << d.message;
    EXPECT_TRUE(contains(d.message, "has version 3")) << d.message;
    EXPECT_TRUE(contains(d.message, "declared with version 2")) << d.message;
    expect_at(d.location, use_loc_);
    // A note points at the declaration.
    ASSERT_EQ(diags_.all().size(), 2u);
    EXPECT_EQ(diags_.all()[1].severity, Severity::note);
    expect_at(diags_.all()[1].location, decl_loc_);

    // The matching declaration resolves.
    Diagnostics fresh{files_};
    EXPECT_TRUE(libs.resolve(decl("t_v3", 3), fresh, use_loc_).ok());
    EXPECT_TRUE(fresh.all().empty());
}

TEST_F(ShaderLibrary, FirstLibraryInLinkOrderThatHasTheShaderWins) {
    {
        // t_v3.so also exports a t_ok (version 3, writes 33).
        ShaderLibraries libs;
        ASSERT_TRUE(libs.load(link(lib("t_v3")), only({kPluginDir}), diags_));
        ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
        ResolvedShader r = libs.resolve(decl("t_ok", 3), diags_, use_loc_);
        ASSERT_TRUE(r.ok());
        EXPECT_EQ(r.library, kPluginDir + "/" + lib("t_v3"));
        EXPECT_EQ(r.init, nullptr);  // _init/_exit come from the same library, which has none
        miColor c{};
        r.shader(&c, nullptr, nullptr);
        EXPECT_FLOAT_EQ(c.r, 33.0f);
        // A shader only the second library has is found there.
        ResolvedShader nover = libs.resolve(decl("t_nover", 0), diags_, use_loc_);
        ASSERT_TRUE(nover.ok());
        EXPECT_EQ(nover.library, kPluginDir + "/" + lib("t_ok"));
    }
    {
        ShaderLibraries libs;
        ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
        ASSERT_TRUE(libs.load(link(lib("t_v3")), only({kPluginDir}), diags_));
        ResolvedShader r = libs.resolve(decl("t_ok", 2), diags_, use_loc_);
        ASSERT_TRUE(r.ok());
        EXPECT_EQ(r.library, kPluginDir + "/" + lib("t_ok"));
        miColor c{};
        r.shader(&c, nullptr, nullptr);
        EXPECT_FLOAT_EQ(c.r, 0.25f);
    }
    EXPECT_EQ(diags_.error_count(), 0u);
}

TEST_F(ShaderLibrary, MissingShaderNamesShaderAndLibrariesSearched) {
    ShaderLibraries libs;
    ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
    ASSERT_TRUE(libs.load(link(lib("t_v3")), only({kPluginDir}), diags_));
    ResolvedShader r = libs.resolve(decl("t_absent", 0), diags_, use_loc_);
    EXPECT_FALSE(r.ok());
    const Diagnostic& d = only_diagnostic(Severity::error);
    EXPECT_EQ(d.id, "missing-shader");
    EXPECT_TRUE(contains(d.message, "\"t_absent\"")) << d.message;
    EXPECT_TRUE(contains(d.message, kPluginDir + "/" + lib("t_ok"))) << d.message;
    EXPECT_TRUE(contains(d.message, kPluginDir + "/" + lib("t_v3"))) << d.message;
    expect_at(d.location, use_loc_);

    // Once: asking again reports nothing new.
    EXPECT_FALSE(libs.resolve(decl("t_absent", 0), diags_, use_loc_).ok());
    EXPECT_EQ(diags_.error_count(), 1u);
}

TEST_F(ShaderLibrary, MissingShaderWithNoLibrariesSaysSo) {
    ShaderLibraries libs;
    EXPECT_FALSE(libs.resolve(decl("t_ok", 2), diags_, use_loc_).ok());
    const Diagnostic& d = only_diagnostic(Severity::error);
    EXPECT_EQ(d.id, "missing-shader");
    EXPECT_TRUE(contains(d.message, "\"t_ok\"")) << d.message;
    EXPECT_TRUE(contains(d.message, "no shader libraries are loaded")) << d.message;
}

TEST_F(ShaderLibrary, SymbolsOfTheHostsGlobalScopeAreNotShaders) {
    // dlsym on a library handle also searches its dependencies (libc); "malloc" is not a shader.
    ShaderLibraries libs;
    ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
    EXPECT_FALSE(libs.resolve(decl("malloc", 0), diags_, use_loc_).ok());
    EXPECT_EQ(only_diagnostic(Severity::error).id, "missing-shader");
}

TEST_F(ShaderLibrary, MissingLibraryNamesEveryPathTried) {
    EnvGuard env("/nonexistent/env1:/nonexistent/env2");
    SearchPath s;
    s.scene_dir = "/nonexistent/scene";
    s.dirs = {"/nonexistent/L1", "/nonexistent/L2/"};
    s.shader_dir = "/nonexistent/shaders";
    const std::vector<std::string> want = {
        "/nonexistent/scene/nope.so", "/nonexistent/L1/nope.so",   "/nonexistent/L2/nope.so",
        "/nonexistent/env1/nope.so",  "/nonexistent/env2/nope.so", "/nonexistent/shaders/nope.so",
    };
    EXPECT_EQ(ShaderLibraries::candidates("nope.so", s), want);

    ShaderLibraries libs;
    EXPECT_FALSE(libs.load(link("nope.so"), s, diags_));
    EXPECT_TRUE(libs.libraries().empty());
    const Diagnostic& d = only_diagnostic(Severity::error);
    EXPECT_EQ(d.id, "missing-library");
    EXPECT_TRUE(contains(d.message, "\"nope.so\"")) << d.message;
    for (const std::string& p : want) EXPECT_TRUE(contains(d.message, p)) << p << " in " << d.message;
    expect_at(d.location, link_loc_);
}

TEST_F(ShaderLibrary, MissingLibraryWithTwoLinkFolders) {
    ShaderLibraries libs;
    EXPECT_FALSE(libs.load(link("nope.so"), only({"/nonexistent/a", "/nonexistent/b"}), diags_));
    const Diagnostic& d = only_diagnostic(Severity::error);
    EXPECT_EQ(d.id, "missing-library");
    EXPECT_EQ(d.message, "shader library \"nope.so\" not found (tried /nonexistent/a/nope.so, "
                         "/nonexistent/b/nope.so)");
    expect_at(d.location, link_loc_);
    EXPECT_EQ(diags_.format_head(d),
              "scene.mi:1:1: error: shader library \"nope.so\" not found (tried "
              "/nonexistent/a/nope.so, /nonexistent/b/nope.so) [missing-library]");
}

TEST_F(ShaderLibrary, AbsolutePathFallsBackToItsFileNameInTheSearchFolders) {
    EXPECT_EQ(ShaderLibraries::candidates("/elsewhere/t_ok.so", only({"/x"})),
              (std::vector<std::string>{"/elsewhere/t_ok.so", "/x/t_ok.so"}));
    ShaderLibraries libs;
    ASSERT_TRUE(libs.load(link("/nonexistent/machine/" + lib("t_ok")), only({kPluginDir}), diags_));
    EXPECT_EQ(libs.libraries().at(0).path, kPluginDir + "/" + lib("t_ok"));
    EXPECT_TRUE(diags_.all().empty());
}

TEST_F(ShaderLibrary, LoadFailureQuotesDlerror) {
    ShaderLibraries libs;
    EXPECT_FALSE(libs.load(link(lib("t_undef")), only({"/nonexistent/first", kPluginDir}), diags_));
    EXPECT_TRUE(libs.libraries().empty());
    const Diagnostic& d = only_diagnostic(Severity::error);
    EXPECT_EQ(d.id, "library-load-failed");
    EXPECT_TRUE(contains(d.message, "\"" + lib("t_undef") + "\"")) << d.message;
    EXPECT_TRUE(contains(d.message, kPluginDir + "/" + lib("t_undef"))) << d.message;
    EXPECT_TRUE(contains(d.message, "mirage_no_such_symbol")) << d.message;
    EXPECT_TRUE(contains(d.message, "undefined symbol")) << d.message;  // dlerror()'s words
    EXPECT_TRUE(contains(d.message, "/nonexistent/first/" + lib("t_undef"))) << d.message;
    expect_at(d.location, link_loc_);
}

TEST_F(ShaderLibrary, SearchOrderEarlierFolderWins) {
    auto found_in = [&](const SearchPath& s, const std::string& name = "t_order.so") {
        ShaderLibraries libs;
        EXPECT_TRUE(libs.load(link(name), s, diags_));
        if (libs.libraries().empty()) return std::string();
        // The library found is the one whose shader runs.
        ResolvedShader r = libs.resolve(decl("t_order", libs.libraries()[0].path.find("order_a") !=
                                                                 std::string::npos ? 1 : 2),
                                        diags_, use_loc_);
        EXPECT_TRUE(r.ok());
        miColor c{};
        if (r.ok()) r.shader(&c, nullptr, nullptr);
        return libs.libraries()[0].path + "=" + std::to_string(static_cast<int>(c.r));
    };
    const std::string a = kOrderA + "/t_order.so=1";
    const std::string b = kOrderB + "/t_order.so=2";
    EnvGuard no_env(nullptr);

    // -L folders in order.
    EXPECT_EQ(found_in(only({kOrderA, kOrderB})), a);
    EXPECT_EQ(found_in(only({kOrderB, kOrderA})), b);
    // A missing folder earlier on is skipped.
    EXPECT_EQ(found_in(only({"/nonexistent", kOrderB, kOrderA})), b);
    // The scene folder before -L.
    SearchPath s = only({kOrderA});
    s.scene_dir = kOrderB;
    EXPECT_EQ(found_in(s), b);
    // -L before MI_LIBRARY_PATH.
    {
        EnvGuard env(kOrderA.c_str());
        SearchPath t = only({kOrderB});
        t.use_environment = true;
        EXPECT_EQ(found_in(t), b);
    }
    // MI_LIBRARY_PATH before mirage's own shader folder.
    {
        EnvGuard env(kOrderB.c_str());
        SearchPath t = only({});
        t.use_environment = true;
        t.shader_dir = kOrderA;
        EXPECT_EQ(found_in(t), b);
        t.use_environment = false;
        EXPECT_EQ(found_in(t), a);
    }
    // An absolute path before everything.
    EXPECT_EQ(found_in(only({kOrderB}), kOrderA + "/t_order.so"), a);
    EXPECT_EQ(diags_.error_count(), 0u);
    EXPECT_EQ(diags_.warning_count(), 0u);
}

TEST_F(ShaderLibrary, MiLibraryPathIsSearched) {
    std::string value = "/nonexistent/one::" + kPluginDir;
    EnvGuard env(value.c_str());
    SearchPath s = only({});
    s.use_environment = true;
    {
        ShaderLibraries libs;
        ASSERT_TRUE(libs.load(link(lib("t_ok")), s, diags_));
        EXPECT_EQ(libs.libraries().at(0).path, kPluginDir + "/" + lib("t_ok"));
        EXPECT_TRUE(libs.resolve(decl("t_ok", 2), diags_, use_loc_).ok());
        EXPECT_TRUE(diags_.all().empty());
    }
    // Not searched when disabled (and nothing else is left to search).
    s.use_environment = false;
    {
        ShaderLibraries libs;
        EXPECT_FALSE(libs.load(link(lib("t_ok")), s, diags_));
        EXPECT_EQ(only_diagnostic(Severity::error).id, "missing-library");
    }
}

TEST_F(ShaderLibrary, LoadingTwiceIsANoOp) {
    const std::string path = kPluginDir + "/" + lib("t_ok");
    {
        ShaderLibraries libs;
        ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
        void* handle = libs.libraries().at(0).handle;
        ResolvedShader r = libs.resolve(decl("t_ok", 2), diags_, use_loc_);
        ASSERT_TRUE(r.ok());
        miBoolean req = miFALSE;
        r.init(nullptr, nullptr, &req);

        // The same name again, then another spelling of the same file.
        EXPECT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
        EXPECT_TRUE(libs.load(link(path), only({}), diags_));
        EXPECT_TRUE(libs.load(link(kPluginDir + "/./" + lib("t_ok")), only({}), diags_));
        ASSERT_EQ(libs.libraries().size(), 1u);
        EXPECT_EQ(libs.libraries()[0].handle, handle);
        EXPECT_TRUE(diags_.all().empty());
        // The library was not re-initialised: its static state is the same.
        EXPECT_EQ(symbol<int (*)(void)>(handle, "t_ok_init_calls")(), 1);
        EXPECT_EQ(libs.resolve(decl("t_ok", 2), diags_, use_loc_).shader, r.shader);
    }
    // The destructor unloaded it completely (the repeated loads took no extra references).
    void* still = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
    EXPECT_EQ(still, nullptr);
    if (still) dlclose(still);
}

std::vector<std::string> g_unloaded;
void record_unload(const char* name) { g_unloaded.emplace_back(name); }

TEST_F(ShaderLibrary, UnloadsInReverseOrder) {
    g_unloaded.clear();
    {
        ShaderLibraries libs;
        ASSERT_TRUE(libs.load(link(lib("t_ok")), only({kPluginDir}), diags_));
        ASSERT_TRUE(libs.load(link(lib("t_v3")), only({kPluginDir}), diags_));
        ASSERT_EQ(libs.libraries().size(), 2u);
        auto set_ok = symbol<void (*)(void (*)(const char*))>(libs.libraries()[0].handle,
                                                               "t_ok_set_unload_hook");
        auto set_v3 = symbol<void (*)(void (*)(const char*))>(libs.libraries()[1].handle,
                                                               "t_v3_set_unload_hook");
        ASSERT_NE(set_ok, nullptr);
        ASSERT_NE(set_v3, nullptr);
        set_ok(record_unload);
        set_v3(record_unload);

        // Moving keeps ownership in one place: the moved-from object unloads nothing.
        ShaderLibraries moved = std::move(libs);
        EXPECT_TRUE(libs.libraries().empty());  // NOLINT(bugprone-use-after-move)
        ASSERT_EQ(moved.libraries().size(), 2u);
        EXPECT_TRUE(g_unloaded.empty());
    }
    EXPECT_EQ(g_unloaded, (std::vector<std::string>{"t_v3", "t_ok"}));
}

}  // namespace
}  // namespace mirage
