// The mirage command, run as a program: --samples, --frame, several render jobs and -o, the
// end-of-render summary, exit codes, the safety of earlier outputs, --help and --version.
// (Interrupts, exit 130: render_interrupt_test.cpp.)
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../test_support.h"

namespace mirage::test {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(MIRAGE_TESTS_DIR) + "/render/scenes/";
const std::string kCli = std::string(MIRAGE_TESTS_DIR) + "/cli/";

// A fresh, empty folder for one test.
fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "mirage_command_tests" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Runs mirage in `dir` (the scenes' relative output names land there), 20 s at most.
RunResult run_in(const fs::path& dir, const std::vector<std::string>& args) { return run_mirage(args, dir.string()); }

// The colour at the centre of an image (the squares of the two-job scenes cover it); alpha -1
// when the image cannot be read.
struct Rgba {
    float r = 0, g = 0, b = 0, a = -1;
};
Rgba centre(const fs::path& file) {
    OIIO::ImageBuf img(file.string());
    if (!img.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return {};
    const int x = img.spec().width / 2, y = img.spec().height / 2;
    return {img.getchannel(x, y, 0, 0), img.getchannel(x, y, 0, 1), img.getchannel(x, y, 0, 2),
            img.getchannel(x, y, 0, 3)};
}

// "rendered 64x64, S samples/pixel (at most M)": S, or -1 when the line is missing.
double samples_per_pixel(const std::string& log, int* at_most) {
    const size_t at = log.find("mirage: rendered ");
    if (at == std::string::npos) return -1;
    const size_t comma = log.find(", ", at);
    const size_t most = log.find("(at most ", at);
    if (comma == std::string::npos || most == std::string::npos) return -1;
    *at_most = std::stoi(log.substr(most + 9));
    return std::stod(log.substr(comma + 2));
}

// ---------------------------------------------------------------- --samples

TEST(Command, SamplesMinMaxOverrideTheOptions) {
    const fs::path dir = fresh_dir("samples");
    const std::string scene = kScenes + "lambert_adaptive.mi";  // options: samples 0 2, contrast 0.05
    int at_most = 0;
    // One number: MIN = MAX = N, 4^N samples everywhere.
    RunResult r = run_in(dir, {scene, "-o", "a.exr", "--samples", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(samples_per_pixel(r.output, &at_most), 4.0) << r.output;
    EXPECT_EQ(at_most, 4);
    r = run_in(dir, {scene, "-o", "a.exr", "--samples", "2", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(samples_per_pixel(r.output, &at_most), 16.0) << r.output;
    EXPECT_EQ(at_most, 16);
    // MIN 2: at least 16 everywhere, up to 64 on the shadow's edges.
    r = run_in(dir, {scene, "-o", "a.exr", "--samples", "2", "3"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double spp_23 = samples_per_pixel(r.output, &at_most);
    EXPECT_GT(spp_23, 16.0) << r.output;
    EXPECT_LT(spp_23, 64.0) << r.output;
    EXPECT_EQ(at_most, 64);
    // MIN 0, MAX 3: the flat areas stop early, so far fewer than 16 on average.
    r = run_in(dir, {scene, "-o", "a.exr", "--samples", "0", "3"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_LT(samples_per_pixel(r.output, &at_most), 16.0) << r.output;
    EXPECT_EQ(at_most, 64);
    // Negative levels (fewer than one sample a pixel in mental ray) are taken as 0.
    r = run_in(dir, {scene, "-o", "a.exr", "--samples", "-2", "0"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(samples_per_pixel(r.output, &at_most), 1.0) << r.output;
    EXPECT_EQ(at_most, 1);
}

// Options that take several numbers stop at the scene file after them, whatever comes before.
TEST(Command, NumberListOptionsLeaveTheSceneFileAfterThem) {
    const fs::path dir = fresh_dir("number_lists");
    const std::string scene = kScenes + "lambert_adaptive.mi";
    int at_most = 0;
    RunResult r = run_in(dir, {"-o", "a.exr", "--samples", "1", scene});  // one number: MIN = MAX = 1
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(samples_per_pixel(r.output, &at_most), 4.0) << r.output;
    EXPECT_EQ(at_most, 4);
    r = run_in(dir, {"-v", "4", "-o", "a.exr", "--samples", "2", "2", scene});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(samples_per_pixel(r.output, &at_most), 16.0) << r.output;
    r = run_in(dir, {"-o", "a.exr", "--samples=1", scene});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(samples_per_pixel(r.output, &at_most), 4.0) << r.output;
    for (const std::vector<std::string>& option :
         {std::vector<std::string>{"--region", "0", "0", "8", "8"}, {"--resolution", "16", "16"}}) {
        std::vector<std::string> args = {"-v", "4", "-o", "a.exr"};
        args.insert(args.end(), option.begin(), option.end());
        args.push_back(scene);
        r = run_in(dir, args);
        EXPECT_EQ(r.exit_code, 0) << option[0] << "\n" << r.output;
    }
}

TEST(Command, SamplesUsageErrorsExit2) {
    const fs::path dir = fresh_dir("samples_usage");
    const std::string scene = kScenes + "lambert_infinite.mi";
    RunResult r = run_in(dir, {scene, "-o", "a.exr", "--samples", "3", "1"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("MIN is greater than MAX"), std::string::npos) << r.output;
    EXPECT_EQ(run_in(dir, {scene, "-o", "a.exr", "--samples", "1025"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "-o", "a.exr", "--samples", "-6", "0"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "-o", "a.exr", "--samples", "two"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "-o", "a.exr", "--samples", "1.5"}).exit_code, 2);
    EXPECT_FALSE(fs::exists(dir / "a.exr"));  // nothing rendered
}

// ---------------------------------------------------------------- several jobs, --frame, -o

TEST(Command, EachMi1FrameWritesItsOwnOutput) {
    const fs::path dir = fresh_dir("mi1_frames");
    RunResult r = run_in(dir, {kCli + "two_frames_mi1.mi"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Rgba f7 = centre(dir / "two_frames_7.exr"), f8 = centre(dir / "two_frames_8.exr");
    EXPECT_EQ(f7.a, 1);
    EXPECT_EQ(f7.r, 1);  // frame 7: red
    EXPECT_EQ(f7.g, 0);
    EXPECT_EQ(f8.a, 1);
    EXPECT_EQ(f8.r, 0);  // frame 8: green
    EXPECT_EQ(f8.g, 1);
}

TEST(Command, EachMi3RenderWritesItsOwnOutput) {
    const fs::path dir = fresh_dir("mi3_renders");
    RunResult r = run_in(dir, {kCli + "two_renders_mi3.mi"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Rgba one = centre(dir / "two_renders_1.exr"), two = centre(dir / "two_renders_2.exr");
    EXPECT_EQ(one.a, 1);
    EXPECT_EQ(one.r, 1);  // before the incremental change: red
    EXPECT_EQ(two.a, 1);
    EXPECT_EQ(two.g, 1);  // after: green
    EXPECT_EQ(two.r, 0);
}

TEST(Command, FrameRendersOnlyThatFrame) {
    const fs::path dir = fresh_dir("frame");
    RunResult r = run_in(dir, {kCli + "two_frames_mi1.mi", "--frame", "8"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(fs::exists(dir / "two_frames_7.exr"));
    EXPECT_EQ(centre(dir / "two_frames_8.exr").g, 1);
    // mi3: the camera's `frame` (1, then 2 after the incremental change).
    r = run_in(dir, {kCli + "two_renders_mi3.mi", "--frame", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(centre(dir / "two_renders_1.exr").r, 1);
    EXPECT_FALSE(fs::exists(dir / "two_renders_2.exr"));
}

TEST(Command, FrameThatNoJobHasIsAnErrorNamingTheFrames) {
    const fs::path dir = fresh_dir("frame_missing");
    RunResult r = run_in(dir, {kCli + "two_frames_mi1.mi", "--frame", "5"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("--frame 5: no render job has that frame; the scene's frames: 7, 8"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "two_frames_7.exr"));
    EXPECT_FALSE(fs::exists(dir / "two_frames_8.exr"));
    EXPECT_EQ(run_in(dir, {kCli + "two_frames_mi1.mi", "--frame", "seven"}).exit_code, 2);
    // An mi3 camera without `frame` is frame 0.
    r = run_in(dir, {kScenes + "face_culling.mi", "-o", "f.exr", "--frame", "1"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("the scene's frames: 0\n"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "f.exr"));
    EXPECT_EQ(run_in(dir, {kScenes + "face_culling.mi", "-o", "f.exr", "--frame", "0"}).exit_code, 0);
    EXPECT_TRUE(fs::exists(dir / "f.exr"));
}

TEST(Command, OutputWithHashesGetsTheFrameNumber) {
    const fs::path dir = fresh_dir("hashes");
    RunResult r = run_in(dir, {kCli + "two_frames_mi1.mi", "-o", "out.####.exr"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(centre(dir / "out.0007.exr").r, 1);
    EXPECT_EQ(centre(dir / "out.0008.exr").g, 1);
    // -o replaces the view's output: the scene's own files are not written.
    EXPECT_FALSE(fs::exists(dir / "two_frames_7.exr"));
    EXPECT_FALSE(fs::exists(dir / "two_frames_8.exr"));
    // One # and the mi3 file: frames 1 and 2.
    r = run_in(dir, {kCli + "two_renders_mi3.mi", "-o", "r#.exr"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(centre(dir / "r1.exr").r, 1);
    EXPECT_EQ(centre(dir / "r2.exr").g, 1);
}

TEST(Command, OutputWithoutHashesAndSeveralJobsIsAnError) {
    const fs::path dir = fresh_dir("no_hashes");
    RunResult r = run_in(dir, {kCli + "two_frames_mi1.mi", "-o", "single.exr"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("[output-override]"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("two_frames_mi1.mi:24:1: error:"), std::string::npos) << r.output;  // `frame 8`
    // The first job's image stays; the second was not rendered over it.
    EXPECT_EQ(centre(dir / "single.exr").r, 1);
    // One job chosen with --frame: no conflict.
    r = run_in(dir, {kCli + "two_frames_mi1.mi", "-o", "single.exr", "--frame", "8"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(centre(dir / "single.exr").g, 1);
}

// ---------------------------------------------------------------- the summary

TEST(Command, SummaryReportsTimeRaysAndMemory) {
    const fs::path dir = fresh_dir("summary");
    RunResult r = run_in(dir, {kScenes + "lambert_infinite.mi", "-o", "a.exr", "--samples", "0", "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string& log = r.output;
    EXPECT_NE(log.find("mirage: rendered 64x64, 1 samples/pixel (at most 1)\n"), std::string::npos) << log;
    EXPECT_NE(log.find("s cpu on 2 thread(s)\n"), std::string::npos) << log;
    // One sample per pixel: 64 * 64 = 4096 eye rays.
    EXPECT_NE(log.find("mirage:   rays      4096 eye, "), std::string::npos) << log;
    EXPECT_NE(log.find("mirage:   geometry  4 triangles in 2 instance(s)\n"), std::string::npos) << log;
    // Frame buffers: 64 * 64 pixels * (16 colour + 4 depth + 12 normal + 4 label + 4 coverage
    // bytes) = 163840 bytes = 160.0 KB.
    EXPECT_NE(log.find(", 160.0 KB frame buffers\n"), std::string::npos) << log;
    // Resident memory and Embree's BVH: present and non-zero.
    const size_t mem = log.find("mirage:   memory    ");
    ASSERT_NE(mem, std::string::npos) << log;
    const double resident = std::stod(log.substr(mem + 20));
    EXPECT_GT(resident, 0.0) << log;
    EXPECT_NE(log.find(" MB peak resident, ", mem), std::string::npos) << log;  // a process is over 1 MB
    const size_t bvh = log.find(" peak resident, ", mem) + 16;
    EXPECT_GT(std::stod(log.substr(bvh)), 0.0) << log;
    EXPECT_NE(log.find("Embree BVH (peak ", bvh), std::string::npos) << log;
    // Below -v 4 there is no summary.
    r = run_in(dir, {kScenes + "lambert_infinite.mi", "-o", "a.exr", "-v", "3"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("mirage: rendered"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("memory"), std::string::npos) << r.output;
}

// ---------------------------------------------------------------- exit codes and safety

TEST(Command, UsageErrorsExit2) {
    const fs::path dir = fresh_dir("usage");
    const std::string scene = kScenes + "lambert_infinite.mi";  // 64 x 64
    EXPECT_EQ(run_in(dir, {scene, "--no-such-option"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "--threads", "0"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "--threads", "many"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "--resolution", "0", "64"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "--resolution", "64"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "-v", "8"}).exit_code, 2);
    EXPECT_EQ(run_in(dir, {scene, "--region", "10", "0", "5", "5"}).exit_code, 2);  // x0 >= x1
    // A region outside the image is found once the camera is read: still a usage error.
    RunResult r = run_in(dir, {scene, "-o", "a.exr", "--region", "0", "0", "65", "64"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--region 0 0 65 64 lies outside the 64x64 image"), std::string::npos) << r.output;
    r = run_in(dir, {scene, "-o", "a.exr", "--resolution", "32", "32", "--region", "0", "0", "64", "64"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_FALSE(fs::exists(dir / "a.exr"));
    // The whole image is a valid region.
    EXPECT_EQ(run_in(dir, {scene, "-o", "a.exr", "--region", "0", "0", "64", "64"}).exit_code, 0);
}

TEST(Command, SceneErrorsExit1AndLeaveAnEarlierImageByteForByte) {
    const fs::path dir = fresh_dir("scene_error");
    RunResult r = run_in(dir, {kScenes + "lambert_infinite.mi", "-o", "keep.exr"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string before = read_text((dir / "keep.exr").string());
    ASSERT_GT(before.size(), 100u);
    // A missing shader library: reported, nothing rendered, the earlier file untouched.
    r = run_in(dir, {kCli + "missing_library.mi", "-o", "keep.exr", "-L", "/nonexistent"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("[missing-library]"), std::string::npos) << r.output;
    EXPECT_EQ(read_text((dir / "keep.exr").string()), before);
    // A file that does not exist.
    r = run_in(dir, {"/nonexistent/scene.mi", "-o", "keep.exr"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(read_text((dir / "keep.exr").string()), before);
}

TEST(Command, ACrashingShaderIsARenderErrorExit1) {
    const fs::path dir = fresh_dir("crash");
    RunResult r = run_in(dir, {kScenes + "lambert_infinite.mi", "-o", "out.exr", "--resolution", "16", "16"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string earlier = read_text((dir / "out.exr").string());
    r = run_in(dir, {kCli + "crash.mi", "-L", MIRAGE_CLI_SHADER_DIR, "-o", "out.exr"});
    EXPECT_EQ(r.exit_code, 1) << r.output;  // not killed by the signal (that would be -1)
    EXPECT_NE(r.output.find("crash_material"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("the render stopped"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no output written (earlier files are kept)"), std::string::npos) << r.output;
    // A failed render writes nothing: the earlier image stays byte for byte, no temporary file
    // is left behind.
    EXPECT_EQ(read_text((dir / "out.exr").string()), earlier);
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string(), "out.exr");
}

// ---------------------------------------------------------------- --help, --version

TEST(Command, HelpNamesEveryOptionAndExits0) {
    RunResult r = run_mirage({"--help"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    for (const char* option :
         {"--help", "--version", "--parse-only", "--dump", "--check-shaders", "-L,--library-dir", "--fallback-shaders",
          "-o,--output", "--threads", "--samples", "--frame", "-v,--verbose", "--resolution", "--region",
          "-I,--include-dir", "--max-errors", "--allow-undeclared", "--unset-flags-on", "-T,--texture-dir",
          "--texture-cache", "--texture-fallback", "--make-tx", "--texture-stats"})
        EXPECT_NE(r.output.find(option), std::string::npos) << option << "\n" << r.output;
    // What --samples means in each sampling mode, and the # rule of -o.
    EXPECT_NE(r.output.find("4^N samples per pixel"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"samples quality\""), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("out.####.exr"), std::string::npos) << r.output;
    // The exit codes.
    EXPECT_NE(r.output.find("Exit codes: 0 success; 1 scene or render errors"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("2 usage errors; 130 interrupted"), std::string::npos) << r.output;
    EXPECT_EQ(run_mirage({"-h"}).exit_code, 0);
}

TEST(Command, VersionExits0) {
    RunResult r = run_mirage({"--version"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.rfind("mirage ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("Embree"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mirage::test
