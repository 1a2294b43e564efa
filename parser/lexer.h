// The lexer of the .mi language: one source buffer into tokens. Preprocessor lines (`$include`,
// `$ifdef`, ...) come out as `directive` tokens whose arguments the TokenStream reads.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/bulk_vector.h"
#include "engine/core/diagnostics.h"
#include "engine/core/source.h"

namespace mirage {

enum class Tok : uint8_t {
    eof,
    symbol,      // a bare word: keyword or unquoted name
    string,      // "..." (text() is the raw content between the quotes)
    integer,     // [+-]digits
    floating,    // has a '.', or an exponent
    bytes,       // '0a1b...' hex byte string (text() is the hex digits)
    binary,      // `...` raw bytes (text() is the bytes)
    lparen, rparen, lbracket, rbracket, lbrace, rbrace, comma, equals, percent, colon,
    directive,   // $word at the start of a line (text() is the word, without '$')
    invalid,     // a character that starts no token (already reported)
};

struct Token {
    Tok kind = Tok::eof;
    bool escaped = false;  // string: contains backslash escapes
    const char* begin = nullptr;
    uint32_t length = 0;
    SourceLocation loc;

    std::string_view text() const { return {begin, length}; }
    bool is(Tok k) const { return kind == k; }
    bool is_symbol(std::string_view s) const { return kind == Tok::symbol && text() == s; }
    bool is_number() const { return kind == Tok::integer || kind == Tok::floating; }
};

// A Maya `#:` comment: its position and text after "#:" (trimmed). The lexer skips comments;
// these are also recorded when a sink is set, for declarations' UI hints (parse_declare.cpp).
struct LexedHint {
    SourceLocation loc;
    std::string text;
};

class Lexer {
public:
    Lexer(const SourceBuffer& buffer, uint32_t file_id, Diagnostics& diags, uint64_t max_token_bytes);

    Token next();
    // The rest of the current line after a directive word, without the newline.
    std::string_view rest_of_line();
    // Skips to the start of the next line that begins with '$' (inactive conditional branches).
    // Returns false at end of file.
    bool skip_to_directive_line();
    const char* position() const { return p_; }
    // `#:` comments go to `sink` (at most kMaxHints pending; the parser takes them).
    void set_hint_sink(std::vector<LexedHint>* sink) { hints_ = sink; }
    static constexpr size_t kMaxHints = 4096;


private:
    SourceLocation here() const;
    void skip_space_and_comments();
    Token make(Tok k, const char* b, const char* e, SourceLocation loc) const;
    Token lex_number(SourceLocation loc);
    Token lex_string(SourceLocation loc);
    friend class FastScanner;  // bulk geometry scanning over the same buffer (fast_scan.cpp)

    const SourceBuffer& buffer_;
    const char* p_;
    const char* end_;
    const char* line_start_;
    uint32_t line_ = 1;
    uint32_t file_;
    Diagnostics& diags_;
    uint64_t max_token_bytes_;
    std::vector<LexedHint>* hints_ = nullptr;
};

// The value of a string token with escapes resolved (\" \\ \n \t; other escapes keep the char).
std::string unescape(const Token& t);
// Number conversion of integer/floating tokens. Integers that overflow 64 bits report false.
bool token_to_int(const Token& t, int64_t& out);
double token_to_double(const Token& t);
// A short description of a token for messages: 'word', "string", 42, '(', end of file.
std::string describe(const Token& t);

}  // namespace mirage
