// The shared corpus of real third-party .mi files: every one must read with no syntax error.
// (They use shaders whose libraries are absent, so undeclared-shader errors are expected.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "test_support.h"

namespace mirage::test {
namespace {

TEST(Corpus, EveryFileReadsWithoutSyntaxErrors) {
    const std::string dir = MIRAGE_CORPUS_DIR;
    if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no shared corpus at " << dir;
    size_t n = 0;
    for (const auto& sub : std::filesystem::directory_iterator(dir)) {
        if (!sub.is_directory()) continue;
        for (const auto& f : files_in(sub.path().string(), ".mi")) {
            ++n;
            ReadResult r = read_scene(f, {}, dir + "/", /*undeclared_is_error=*/false);
            EXPECT_TRUE(std::none_of(r.ids.begin(), r.ids.end(), [](const std::string& id) { return id == "syntax"; }))
                << f << ":\n" << r.diagnostics;
            EXPECT_TRUE(r.ok) << f << ":\n" << r.diagnostics;
        }
    }
    EXPECT_GE(n, 10u);
}

}  // namespace
}  // namespace mirage::test
