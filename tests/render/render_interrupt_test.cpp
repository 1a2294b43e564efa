// The command interrupted: SIGINT or SIGTERM stops the render, the pixels done are written as a
// complete image that replaces the earlier one (never a truncated file), and the exit code is 130.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>
#include <unistd.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;

// True once process `pid` catches `sig` (its SigCgt mask in /proc): mirage installs its handlers
// after parsing the options, and startup (dynamic linking of ~260 libraries) can take more than a
// second on a loaded machine; a signal before that kills it instead.
bool catches(pid_t pid, int sig) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("SigCgt:", 0) == 0) {
            unsigned long long mask = 0;
            std::istringstream(line.substr(7)) >> std::hex >> mask;
            return (mask >> (sig - 1)) & 1u;
        }
    return false;
}

// Starts a long render of the Cornell box to `out`, sends `sig` once mirage handles it and has
// had a second to start rendering; returns the exit status (or fails).
void interrupt_render(int sig, const std::string& out, int* status) {
    const std::string scene = std::string(MIRAGE_TESTS_DIR) + "/../examples/cornell_mi3.mi";
    // 1024 samples per pixel: minutes of work, interrupted after a second.
    std::vector<std::string> args = {MIRAGE_BINARY, scene, "-o", out, "--samples", "5"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, MIRAGE_BINARY, nullptr, nullptr, argv.data(), environ), 0);
    const auto start = std::chrono::steady_clock::now();
    while (!catches(pid, sig) && std::chrono::steady_clock::now() - start < std::chrono::seconds(20))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    kill(pid, sig);
    pid_t done = 0;
    while ((done = waitpid(pid, status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(50))
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (done == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, status, 0);
        FAIL() << "mirage did not stop within 50 s of starting (the signal sent after it started)";
    }
}

void expect_stopped_cleanly(int sig) {
    const fs::path dir = fs::temp_directory_path() / ("mirage_interrupt_test_" + std::to_string(sig));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string out = (dir / "partial.exr").string();
    {
        std::ofstream earlier(out);
        earlier << "an earlier file";
    }
    int status = 0;
    interrupt_render(sig, out, &status);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    // A complete, readable image replaced the earlier file.
    OIIO::ImageBuf img(out);
    ASSERT_TRUE(img.read()) << img.geterror();
    EXPECT_EQ(img.spec().width, 512);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

TEST(RenderInterrupt, SigintWritesThePartialImageAndExits130) { expect_stopped_cleanly(SIGINT); }

TEST(RenderInterrupt, SigtermWritesThePartialImageAndExits130) { expect_stopped_cleanly(SIGTERM); }

}  // namespace
