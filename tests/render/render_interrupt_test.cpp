// The command interrupted: SIGINT stops the render, the pixels done are written as a complete
// image that replaces the earlier one (never a truncated file), and the exit code is 130.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;

TEST(RenderInterrupt, SigintWritesThePartialImageAndExits130) {
    const fs::path dir = fs::temp_directory_path() / "mirage_interrupt_test";
    fs::create_directories(dir);
    const std::string out = (dir / "partial.exr").string();
    {
        std::ofstream earlier(out);
        earlier << "an earlier file";
    }
    const std::string scene = std::string(MIRAGE_TESTS_DIR) + "/../examples/cornell_mi3.mi";
    // 1024 samples per pixel: minutes of work, interrupted after a second.
    std::vector<std::string> args = {MIRAGE_BINARY, scene, "-o", out, "--samples", "5", "--threads", "2"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, MIRAGE_BINARY, nullptr, nullptr, argv.data(), environ), 0);
    // Signal once rendering has begun (the render's second thread exists), however slow the
    // start-up on a loaded machine, and a little into it.
    const auto spawned = std::chrono::steady_clock::now();
    auto threads_of = [&] {
        std::error_code ec;
        size_t n = 0;
        for (auto it = fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec);
             !ec && it != fs::directory_iterator(); it.increment(ec))
            ++n;
        return n;
    };
    while (threads_of() < 2 && std::chrono::steady_clock::now() - spawned < std::chrono::seconds(30))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(pid, SIGINT);
    int status = 0;
    const auto start = std::chrono::steady_clock::now();
    pid_t done = 0;
    while ((done = waitpid(pid, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(30))
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (done == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        FAIL() << "mirage did not stop within 30 s of SIGINT";
    }
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    // A complete, readable image replaced the earlier file.
    OIIO::ImageBuf img(out);
    ASSERT_TRUE(img.read()) << img.geterror();
    EXPECT_EQ(img.spec().width, 512);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

}  // namespace
