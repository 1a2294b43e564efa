// Golden tests: each tests/golden/NAME.mi is read and its database dump (plus diagnostics, plus
// the placements of each render job) must equal tests/golden/NAME.dump exactly.
// MIRAGE_UPDATE_GOLDEN=1 rewrites the .dump files; review the diff before committing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "test_support.h"

namespace mirage::test {
namespace {

const std::string kDir = std::string(MIRAGE_TESTS_DIR) + "/golden";

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, DumpMatches) {
    const std::string mi = kDir + "/" + GetParam() + ".mi";
    ReadResult r = read_scene(mi, {kDir + "/include"}, std::string(MIRAGE_TESTS_DIR) + "/");
    std::string text = r.dump;
    if (!r.diagnostics.empty()) text += "diagnostics\n" + r.diagnostics;
    const std::string expected_path = kDir + "/" + GetParam() + ".dump";
    if (std::getenv("MIRAGE_UPDATE_GOLDEN")) {
        write_text(expected_path, text);
        GTEST_SKIP() << "updated " << expected_path;
    }
    ASSERT_TRUE(std::filesystem::exists(expected_path)) << "missing " << expected_path;
    EXPECT_EQ(read_text(expected_path), text) << "dump of " << mi << " differs from " << expected_path;
}

std::vector<std::string> golden_names() { return scene_names(kDir); }

INSTANTIATE_TEST_SUITE_P(Scenes, Golden, ::testing::ValuesIn(golden_names()),
                         [](const auto& param_info) { return test_name(param_info.param); });

TEST(GoldenSuite, HasOneCasePerStatementFamily) { EXPECT_GE(golden_names().size(), 20u); }

}  // namespace
}  // namespace mirage::test
