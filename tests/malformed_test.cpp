// Malformed inputs: each tests/malformed/NAME.mi starts with a line
//   # expect: LINE:COL ID
// naming the first error the reader must report. The mirage program runs on the file and must
// exit with 1 (not crash, not hang), and its first error must be at LINE:COL with id [ID].
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "test_support.h"

namespace mirage::test {
namespace {

const std::string kDir = std::string(MIRAGE_TESTS_DIR) + "/malformed";

struct Expectation {
    int line = 0, col = 0;
    std::string id;
    std::vector<std::string> args;  // extra command-line arguments (# args: ...)
};

Expectation expectation_of(const std::string& path) {
    Expectation e;
    std::string text = read_text(path);
    std::smatch m;
    static const std::regex re(R"(^# expect: (\d+):(\d+) ([a-z-]+))");
    if (std::regex_search(text, m, re)) {
        e.line = std::stoi(m[1]);
        e.col = std::stoi(m[2]);
        e.id = m[3];
    }
    static const std::regex args_re(R"(# args: ([^\n]*))");
    if (std::regex_search(text, m, args_re)) {
        std::string a = m[1];
        size_t i = 0;
        while (i < a.size()) {
            size_t j = a.find(' ', i);
            if (j == std::string::npos) j = a.size();
            if (j > i) e.args.push_back(a.substr(i, j - i));
            i = j + 1;
        }
    }
    return e;
}

class Malformed : public ::testing::TestWithParam<std::string> {};

TEST_P(Malformed, ReportsTheFirstErrorAndExits1) {
    const std::string mi = kDir + "/" + GetParam() + ".mi";
    Expectation e = expectation_of(mi);
    ASSERT_FALSE(e.id.empty()) << mi << " has no '# expect: LINE:COL ID' line";
    std::vector<std::string> args = e.args;
    args.push_back("--parse-only");
    args.push_back(mi);
    RunResult r = run_mirage(args);
    ASSERT_EQ(r.exit_code, 1) << "mirage did not exit with 1 (crash or hang?) on " << mi << ":\n" << r.output;
    // The first error line.
    std::smatch m;
    std::regex re(":(\\d+):(\\d+): error: ([^\\n]*) \\[([a-z-]+)\\]");
    ASSERT_TRUE(std::regex_search(r.output, m, re)) << "no located error in:\n" << r.output;
    EXPECT_EQ(std::stoi(m[1]), e.line) << r.output;
    EXPECT_EQ(std::stoi(m[2]), e.col) << r.output;
    EXPECT_EQ(m[4].str(), e.id) << r.output;
    EXPECT_NE(r.output.find(mi + ":"), std::string::npos) << "the message must name the file:\n" << r.output;
}

std::vector<std::string> malformed_names() { return scene_names(kDir); }

INSTANTIATE_TEST_SUITE_P(Inputs, Malformed, ::testing::ValuesIn(malformed_names()),
                         [](const auto& param_info) { return test_name(param_info.param); });

TEST(MalformedSuite, HasAtLeastSixtyInputs) { EXPECT_GE(malformed_names().size(), 60u); }

}  // namespace
}  // namespace mirage::test
