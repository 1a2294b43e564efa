// The mirage command: exit codes and the two modes.
#include <gtest/gtest.h>

#include "test_support.h"

namespace mirage::test {
namespace {

const std::string kExample = std::string(MIRAGE_TESTS_DIR) + "/../examples/cornell_mi3.mi";
const std::string kExampleMi1 = std::string(MIRAGE_TESTS_DIR) + "/../examples/cornell_mi1.mi";

TEST(Cli, ParseOnlySucceedsOnTheExamples) {
    EXPECT_EQ(run_mirage({"--parse-only", kExample, kExampleMi1}).exit_code, 0);
}

TEST(Cli, DumpPrintsTheDatabaseAndThePlacements) {
    RunResult r = run_mirage({"--dump", kExample});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("camera \"cam\" tag"), std::string::npos);
    EXPECT_NE(r.output.find("render 1 mi3 root \"root\" camera \"cam_i\" options \"opt\""), std::string::npos);
    // The camera instance carries world->camera translate(0, 0, -3.9): the eye is at z = 3.9.
    EXPECT_NE(r.output.find("camera_to_world 1 0 0 0  0 1 0 0  0 0 1 0  0 0 3.9 1"), std::string::npos) << r.output;
}

// An object's own `transform` (translate 0 0 -5 in this mi1 file) by --object-transform.
TEST(Cli, ObjectTransformModes) {
    const std::string scene = std::string(MIRAGE_TESTS_DIR) + "/golden/mi1_textures_materials.mi";
    const struct {
        const char* mode;
        const char* placement;
    } cases[] = {{nullptr, "local_to_world 1 0 0 0  0 1 0 0  0 0 1 0  0 0 5 1"},
                 {"world-to-object", "local_to_world 1 0 0 0  0 1 0 0  0 0 1 0  0 0 5 1"},
                 {"object-to-world", "local_to_world 1 0 0 0  0 1 0 0  0 0 1 0  0 0 -5 1"},
                 {"ignore", "local_to_world 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1"}};
    for (const auto& c : cases) {
        std::vector<std::string> args{"--dump"};
        if (c.mode) args.insert(args.end(), {"--object-transform", c.mode});
        args.push_back(scene);
        const RunResult r = run_mirage(args);
        ASSERT_EQ(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find(c.placement), std::string::npos) << (c.mode ? c.mode : "default") << "\n" << r.output;
    }
    EXPECT_EQ(run_mirage({"--dump", "--object-transform", "sideways", scene}).exit_code, 2);
}

TEST(Cli, UsageErrorsExit2) {
    EXPECT_EQ(run_mirage({}).exit_code, 2);
    EXPECT_EQ(run_mirage({"--parse-only"}).exit_code, 2);
    EXPECT_EQ(run_mirage({"--dump", kExample, kExampleMi1}).exit_code, 2);
    EXPECT_EQ(run_mirage({"--no-such-option", kExample}).exit_code, 2);
    EXPECT_EQ(run_mirage({"--parse-only", "--max-errors", "x", kExample}).exit_code, 2);
}

TEST(Cli, SceneErrorsExit1AndNameTheFile) {
    RunResult r = run_mirage({"--parse-only", "/nonexistent/scene.mi"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("cannot read '/nonexistent/scene.mi'"), std::string::npos) << r.output;
}

TEST(Cli, VersionNamesTheLibraries) {
    RunResult r = run_mirage({"--version"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.output.find("Embree 3."), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("OpenImageIO 2.4"), std::string::npos) << r.output;
}

TEST(Cli, IncludeFoldersAreRepeatable) {
    const std::string dir = std::string(MIRAGE_TESTS_DIR) + "/golden";
    RunResult r = run_mirage({"--parse-only", "-I", dir + "/include", "-I", "/nonexistent", dir + "/include.mi"});
    EXPECT_NE(r.exit_code, 2) << r.output;
}

TEST(Cli, CheckShadersLoadsTheBaseLibraryWithNoFlags) {
    for (const std::string& scene : {kExample, kExampleMi1}) {
        RunResult r = run_mirage({"--check-shaders", scene});
        EXPECT_EQ(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find("render job 1: 4 shader instance(s), 1 light(s), 1 library loaded"), std::string::npos)
            << r.output;
    }
}

TEST(Cli, CheckShadersReportsAMissingLibraryWithEveryPathTried) {
    const std::string scene = std::string(MIRAGE_TESTS_DIR) + "/cli/missing_library.mi";
    RunResult r = run_mirage({"--check-shaders", "-L", "/nonexistent/shaders", scene});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("missing_library.mi:2:6: error:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[missing-library]"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/shaders/proprietary_shaders.so"), std::string::npos) << r.output;
}

TEST(Cli, FallbackShadersLetAnOldSceneThroughAndListTheStandIns) {
    const std::string scene = std::string(MIRAGE_TESTS_DIR) + "/cli/missing_library.mi";
    RunResult r = run_mirage({"--check-shaders", "--fallback-shaders", scene});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("warning:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[fallback-shader]"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("mirage: fallback: acme_paint (car)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mirage::test
