#include "parser/lexer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mirage {
namespace {

struct Lexed {
    SourceFiles files;
    Diagnostics diags{files};
    std::shared_ptr<SourceBuffer> buf;
    std::vector<Token> tokens;
    explicit Lexed(std::string text) {
        buf = SourceBuffer::from_string(std::move(text));
        uint32_t id = files.add("t.mi", {}, buf);
        Lexer lx(*buf, id, diags, 1 << 20);
        for (;;) {
            Token t = lx.next();
            tokens.push_back(t);
            if (t.kind == Tok::eof) break;
        }
    }
};

TEST(Lexer, NumbersInEveryWrittenForm) {
    Lexed l(".5 2. 1e-3 -2.3e-6 1.e4 1d2 +7 -0 42");
    ASSERT_EQ(l.tokens.size(), 10u);
    EXPECT_EQ(l.tokens[0].kind, Tok::floating);
    EXPECT_DOUBLE_EQ(token_to_double(l.tokens[0]), 0.5);
    EXPECT_DOUBLE_EQ(token_to_double(l.tokens[1]), 2.0);
    EXPECT_DOUBLE_EQ(token_to_double(l.tokens[2]), 1e-3);
    EXPECT_DOUBLE_EQ(token_to_double(l.tokens[3]), -2.3e-6);
    EXPECT_DOUBLE_EQ(token_to_double(l.tokens[4]), 1e4);
    EXPECT_EQ(l.tokens[5].kind, Tok::floating);
    EXPECT_DOUBLE_EQ(token_to_double(l.tokens[5]), 100.0);  // Fortran-style exponent
    int64_t v = 0;
    EXPECT_EQ(l.tokens[6].kind, Tok::integer);
    ASSERT_TRUE(token_to_int(l.tokens[6], v));
    EXPECT_EQ(v, 7);
    EXPECT_EQ(l.tokens[8].kind, Tok::integer);
    EXPECT_EQ(l.diags.error_count(), 0u);
}

TEST(Lexer, OutOfRangeNumbersOverflowToInfinityAndUnderflowToZero) {
    Lexed l("1e400 -1e400 1e-400 1e99999999999999999999 1e-99999999999999999999 " + std::string(400, '9'));
    EXPECT_EQ(token_to_double(l.tokens[0]), HUGE_VAL);
    EXPECT_EQ(token_to_double(l.tokens[1]), -HUGE_VAL);
    EXPECT_EQ(token_to_double(l.tokens[2]), 0.0);
    EXPECT_EQ(token_to_double(l.tokens[3]), HUGE_VAL);  // a saturating exponent must not overflow
    EXPECT_EQ(token_to_double(l.tokens[4]), 0.0);
    EXPECT_EQ(token_to_double(l.tokens[5]), HUGE_VAL);
}

TEST(Lexer, LocationsAreLineAndByteColumn) {
    Lexed l("object \"a\"\r\n\tvisible on # comment\n  end object");
    EXPECT_EQ(l.tokens[0].loc.line, 1u);
    EXPECT_EQ(l.tokens[1].loc.column, 8u);
    EXPECT_EQ(l.tokens[2].loc.line, 2u);
    EXPECT_EQ(l.tokens[2].loc.column, 2u);  // a tab is one byte
    EXPECT_EQ(l.tokens[4].loc.line, 3u);
    EXPECT_EQ(l.tokens[4].loc.column, 3u);
}

TEST(Lexer, StringsWithEscapes) {
    Lexed l(R"("a \"quoted\" name" "plain")");
    ASSERT_EQ(l.tokens[0].kind, Tok::string);
    EXPECT_TRUE(l.tokens[0].escaped);
    EXPECT_EQ(unescape(l.tokens[0]), "a \"quoted\" name");
    EXPECT_EQ(unescape(l.tokens[1]), "plain");
}

TEST(Lexer, ByteStringsAndBinaryVectors) {
    std::string text = "'00ff10' `";
    text += std::string(12, '\x01');
    text += "`";
    Lexed l(text);
    EXPECT_EQ(l.tokens[0].kind, Tok::bytes);
    EXPECT_EQ(l.tokens[0].text(), "00ff10");
    EXPECT_EQ(l.tokens[1].kind, Tok::binary);
    EXPECT_EQ(l.tokens[1].length, 12u);
}

TEST(Lexer, MayaHintsAreComments) {
    Lexed l("color #: shortname \"oc\"\n \"out\"");
    ASSERT_EQ(l.tokens.size(), 3u);
    EXPECT_TRUE(l.tokens[0].is_symbol("color"));
    EXPECT_EQ(l.tokens[1].kind, Tok::string);
}

TEST(Lexer, ErrorsAreLocated) {
    Lexed a("  \"unterminated\n");
    ASSERT_EQ(a.diags.error_count(), 1u);
    EXPECT_EQ(a.diags.all()[0].location.column, 3u);
    EXPECT_EQ(a.diags.all()[0].id, "syntax");
    Lexed b("1.2.3");
    ASSERT_EQ(b.diags.error_count(), 1u);
    EXPECT_NE(b.diags.all()[0].message.find("malformed number"), std::string::npos);
    Lexed c("x @ y");
    ASSERT_EQ(c.diags.error_count(), 1u);
    EXPECT_EQ(c.diags.all()[0].location.column, 3u);
}

TEST(Lexer, FormatsGccStyleWithCaret) {
    Lexed l("resolution 64 x\n  1.2.3\n");
    ASSERT_EQ(l.diags.error_count(), 1u);
    std::string text = l.diags.format(l.diags.all()[0]);
    EXPECT_EQ(text.substr(0, text.find('\n')), "t.mi:2:3: error: malformed number '1.2.3' [syntax]");
    EXPECT_NE(text.find(" 2 |   1.2.3\n   |   ^\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace mirage
