#include "lexer.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace mirage {

namespace {
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline bool is_ident_start(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
inline bool is_ident(char c) { return is_ident_start(c) || is_digit(c); }
inline bool is_hex(char c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
}  // namespace

Lexer::Lexer(const SourceBuffer& buffer, uint32_t file_id, Diagnostics& diags, uint64_t max_token_bytes)
    : buffer_(buffer), p_(buffer.begin()), end_(buffer.end()), line_start_(buffer.begin()), file_(file_id),
      diags_(diags), max_token_bytes_(max_token_bytes) {}

SourceLocation Lexer::here() const {
    return SourceLocation{file_, line_, static_cast<uint32_t>(p_ - line_start_) + 1,
                          static_cast<uint64_t>(p_ - buffer_.begin())};
}

Token Lexer::make(Tok k, const char* b, const char* e, SourceLocation loc) const {
    Token t;
    t.kind = k;
    t.begin = b;
    t.length = static_cast<uint32_t>(e - b);
    t.loc = loc;
    return t;
}

void Lexer::skip_space_and_comments() {
    for (;;) {
        while (p_ < end_) {
            char c = *p_;
            if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                ++p_;
            } else if (c == '\n') {
                ++p_;
                ++line_;
                line_start_ = p_;
            } else {
                break;
            }
        }
        if (p_ < end_ && *p_ == '#') {  // comments, including Maya's `#:` hints
            const void* nl = std::memchr(p_, '\n', static_cast<size_t>(end_ - p_));
            const char* e = nl ? static_cast<const char*>(nl) : end_;
            if (hints_ && e - p_ >= 2 && p_[1] == ':' && hints_->size() < kMaxHints) {
                const char* b = p_ + 2;
                const char* t = e;
                while (b < t && (*b == ' ' || *b == '\t')) ++b;
                while (t > b && (t[-1] == ' ' || t[-1] == '\t' || t[-1] == '\r')) --t;
                hints_->push_back({here(), std::string(b, t)});
            }
            p_ = e;
            continue;
        }
        return;
    }
}

Token Lexer::next() {
    skip_space_and_comments();
    SourceLocation loc = here();
    if (p_ >= end_) return make(Tok::eof, p_, p_, loc);
    const char* b = p_;
    char c = *p_;
    switch (c) {
        case '(': ++p_; return make(Tok::lparen, b, p_, loc);
        case ')': ++p_; return make(Tok::rparen, b, p_, loc);
        case '[': ++p_; return make(Tok::lbracket, b, p_, loc);
        case ']': ++p_; return make(Tok::rbracket, b, p_, loc);
        case '{': ++p_; return make(Tok::lbrace, b, p_, loc);
        case '}': ++p_; return make(Tok::rbrace, b, p_, loc);
        case ',': ++p_; return make(Tok::comma, b, p_, loc);
        case '=': ++p_; return make(Tok::equals, b, p_, loc);
        case '%': ++p_; return make(Tok::percent, b, p_, loc);
        case ':': ++p_; return make(Tok::colon, b, p_, loc);
        case '"': return lex_string(loc);
        case '\'': {
            ++p_;
            const char* s = p_;
            while (p_ < end_ && is_hex(*p_)) ++p_;
            if (p_ >= end_ || *p_ != '\'') {
                diags_.error(loc, "syntax",
                             p_ >= end_ ? "unterminated byte string (missing closing ')"
                                        : "invalid character in byte string; expected hex digits and a closing '");
                while (p_ < end_ && *p_ != '\'' && *p_ != '\n') ++p_;
                if (p_ < end_ && *p_ == '\'') ++p_;
                return make(Tok::invalid, b, p_, loc);
            }
            Token t = make(Tok::bytes, s, p_, loc);
            ++p_;
            if (t.length % 2) {
                diags_.error(loc, "syntax", "byte string has an odd number of hex digits");
                t.kind = Tok::invalid;
            }
            return t;
        }
        case '`': {
            // Binary vector: the bytes up to the closing backtick (mental ray writes 12 bytes).
            ++p_;
            const char* s = p_;
            if (end_ - p_ >= 13 && p_[12] == '`') {
                // Raw bytes may include 0x0a: lines still count it.
                for (const char* r = s; r < s + 12; ++r)
                    if (*r == '\n') { ++line_; line_start_ = r + 1; }
                p_ += 13;
                return make(Tok::binary, s, s + 12, loc);
            }
            const void* q = std::memchr(p_, '`', static_cast<size_t>(end_ - p_));
            if (!q) {
                diags_.error(loc, "syntax", "unterminated binary block (missing closing `)");
                p_ = end_;
                return make(Tok::invalid, b, p_, loc);
            }
            const char* e = static_cast<const char*>(q);
            for (const char* r = s; r < e; ++r)
                if (*r == '\n') { ++line_; line_start_ = r + 1; }
            p_ = e + 1;
            return make(Tok::binary, s, e, loc);
        }
        case '$': {
            if (p_ + 1 < end_ && is_ident_start(p_[1])) {
                ++p_;
                const char* s = p_;
                while (p_ < end_ && is_ident(*p_)) ++p_;
                return make(Tok::directive, s, p_, loc);
            }
            break;
        }
        default: break;
    }
    if (is_digit(c) || c == '-' || c == '+' || c == '.') return lex_number(loc);
    if (is_ident_start(c)) {
        while (p_ < end_ && is_ident(*p_)) ++p_;
        return make(Tok::symbol, b, p_, loc);
    }
    ++p_;
    std::string shown = (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127)
                            ? std::string("'") + c + "'"
                            : "byte 0x" + std::string(1, "0123456789abcdef"[(c >> 4) & 15]) +
                                  std::string(1, "0123456789abcdef"[c & 15]);
    diags_.error(loc, "syntax", "unexpected character " + shown);
    return make(Tok::invalid, b, p_, loc);
}

Token Lexer::lex_number(SourceLocation loc) {
    const char* b = p_;
    if (*p_ == '-' || *p_ == '+') ++p_;
    bool digits = false, is_float = false;
    while (p_ < end_ && is_digit(*p_)) { ++p_; digits = true; }
    if (p_ < end_ && *p_ == '.') {
        is_float = true;
        ++p_;
        while (p_ < end_ && is_digit(*p_)) { ++p_; digits = true; }
    }
    if (digits && p_ < end_ && (*p_ == 'e' || *p_ == 'E' || *p_ == 'd' || *p_ == 'D')) {
        const char* q = p_ + 1;
        if (q < end_ && (*q == '+' || *q == '-')) ++q;
        if (q < end_ && is_digit(*q)) {
            while (q < end_ && is_digit(*q)) ++q;
            p_ = q;
            is_float = true;
        }
    }
    if (!digits) {
        diags_.error(loc, "syntax", "malformed number '" + std::string(b, p_) + "'");
        return make(Tok::invalid, b, p_, loc);
    }
    if (p_ < end_ && (is_ident_start(*p_) || *p_ == '.')) {
        const char* q = p_;
        while (q < end_ && (is_ident(*q) || *q == '.')) ++q;
        diags_.error(loc, "syntax", "malformed number '" + std::string(b, q) + "'");
        p_ = q;
        return make(Tok::invalid, b, p_, loc);
    }
    return make(is_float ? Tok::floating : Tok::integer, b, p_, loc);
}

Token Lexer::lex_string(SourceLocation loc) {
    ++p_;
    const char* s = p_;
    bool escaped = false;
    for (;;) {
        const char* q = p_;
        while (q < end_ && *q != '"' && *q != '\\' && *q != '\n' && *q != '\0') ++q;
        p_ = q;
        if (p_ < end_ && *p_ == '\0') {
            diags_.error(loc, "syntax", "a NUL byte inside a quoted string");
            while (p_ < end_ && *p_ != '"' && *p_ != '\n') ++p_;
            if (p_ < end_ && *p_ == '"') ++p_;
            return make(Tok::invalid, s - 1, p_, loc);
        }
        if (p_ >= end_ || *p_ == '\n') {
            diags_.error(loc, "syntax", "unterminated string (missing closing \" before end of line)");
            Token t = make(Tok::invalid, s - 1, p_, loc);
            return t;
        }
        if (*p_ == '\\') {
            escaped = true;
            p_ += (p_ + 1 < end_ && p_[1] != '\n') ? 2 : 1;
            continue;
        }
        break;  // closing quote
    }
    if (static_cast<uint64_t>(p_ - s) > max_token_bytes_) {
        diags_.error(loc, "limit", "string longer than the limit of " + std::to_string(max_token_bytes_) + " bytes");
    }
    Token t = make(Tok::string, s, p_, loc);
    t.escaped = escaped;
    ++p_;
    return t;
}

std::string_view Lexer::rest_of_line() {
    const char* s = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    const char* e = p_;
    while (e > s && (e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t')) --e;
    return {s, static_cast<size_t>(e - s)};
}

bool Lexer::skip_to_directive_line() {
    for (;;) {
        // At a line start, skip indentation and look for '$'.
        const char* q = p_;
        while (q < end_ && (*q == ' ' || *q == '\t')) ++q;
        // Only `$word` lines: skipped text such as "$ 12.50" is not lexed at all.
        if (q + 1 < end_ && *q == '$' && is_ident_start(q[1])) {
            p_ = q;
            return true;
        }
        const void* nl = std::memchr(p_, '\n', static_cast<size_t>(end_ - p_));
        if (!nl) {
            p_ = end_;
            return false;
        }
        p_ = static_cast<const char*>(nl) + 1;
        ++line_;
        line_start_ = p_;
    }
}

std::string unescape(const Token& t) {
    if (!t.escaped) return std::string(t.text());
    std::string out;
    out.reserve(t.length);
    for (uint32_t i = 0; i < t.length; ++i) {
        char c = t.begin[i];
        if (c == '\\' && i + 1 < t.length) {
            char n = t.begin[++i];
            out += n == 'n' ? '\n' : n == 't' ? '\t' : n;
        } else {
            out += c;
        }
    }
    return out;
}

bool token_to_int(const Token& t, int64_t& out) {
    const char* b = t.begin;
    const char* e = t.begin + t.length;
    if (b < e && *b == '+') ++b;
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e;
}

double token_to_double(const Token& t) {
    const char* b = t.begin;
    const char* e = t.begin + t.length;
    if (b < e && *b == '+') ++b;
    // Fortran-style 'd' exponents are accepted by mental ray: rewrite them for from_chars.
    std::string tmp;
    bool has_d = false;
    for (const char* q = b; q < e; ++q) has_d |= (*q == 'd' || *q == 'D');
    if (has_d) {
        tmp.assign(b, e);
        for (char& c : tmp)
            if (c == 'd' || c == 'D') c = 'e';
        b = tmp.data();
        e = tmp.data() + tmp.size();
    }
    double v = 0;
    auto r = std::from_chars(b, e, v);
    if (r.ec == std::errc::result_out_of_range) {
        // Overflow (an infinity, which callers reject) or underflow (zero), decided by the
        // decimal exponent of the first significant digit.
        bool neg = *b == '-';
        long magnitude = 0;
        bool seen_digit = false, after_point = false;
        const char* q = b;
        for (; q < e && *q != 'e' && *q != 'E' && *q != 'd' && *q != 'D'; ++q) {
            if (*q == '.') { after_point = true; continue; }
            if (*q < '0' || *q > '9') continue;
            if (!seen_digit && *q == '0') { if (after_point) --magnitude; continue; }
            if (!seen_digit) seen_digit = true;
            if (!after_point) ++magnitude;
        }
        if (q < e) {  // the exponent saturates in strtol; clamp it so the sum cannot overflow
            long x = std::strtol(q + 1, nullptr, 10);
            magnitude += x > 1000000000L ? 1000000000L : x < -1000000000L ? -1000000000L : x;
        }
        bool big = magnitude > 0;
        return big ? (neg ? -HUGE_VAL : HUGE_VAL) : (neg ? -0.0 : 0.0);
    }
    return v;
}

std::string describe(const Token& t) {
    auto clip = [](std::string_view s) {
        return s.size() > 40 ? std::string(s.substr(0, 37)) + "..." : std::string(s);
    };
    switch (t.kind) {
        case Tok::eof: return "end of file";
        case Tok::symbol: return "'" + clip(t.text()) + "'";
        case Tok::string: return "\"" + clip(t.text()) + "\"";
        case Tok::integer:
        case Tok::floating: return clip(t.text());
        case Tok::bytes: return "a byte string";
        case Tok::binary: return "a binary block";
        case Tok::directive: return "'$" + clip(t.text()) + "'";
        case Tok::invalid: return "an invalid token";
        default: return "'" + std::string(t.text()) + "'";
    }
}

}  // namespace mirage
