// The token stream the parser reads: a stack of lexers, one per open file, with the
// preprocessor-like commands (`$include`, `$ifdef` family, `$lookup`, `$code`) handled here so the
// grammar never sees them. `set` variables live here because conditionals test them.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "parser/lexer.h"
#include "parser/reader.h"

namespace mirage {

class TokenStream {
public:
    TokenStream(SourceFiles& files, Diagnostics& diags, const ReaderOptions& options);
    ~TokenStream();

    // Opens a top-level file; false (with a diagnostic) if it cannot be read.
    bool open_file(const std::string& path, SourceLocation included_from);
    void open_string(const std::string& name, std::string text);

    // A directive is carried out only when the token after it is needed, so `set "k" "v"`
    // followed by `$ifdef "k"` sees the variable set.
    const Token& peek() {
        if (current_.kind == Tok::directive) resolve();
        return current_;
    }
    const Token& peek2();  // the token after peek()
    // The kind of the next token without carrying out a pending directive (`set "k"` must not
    // run the `$ifdef` on the next line before it has set k).
    Tok peek_kind_unresolved() const { return current_.kind; }
    Token take();
    void advance() { take(); }
    // Fast paths (see fast_scan.h): usable when nothing was peeked beyond peek(). `scan` gets
    // the lexer positioned at peek() and reads ahead itself; peek() is then the token after what
    // it consumed.
    bool fast_ready() const {
        return !has_next_ && !stack_.empty() && current_.kind != Tok::eof && current_.kind != Tok::directive;
    }
    template <class Scan> size_t fast(Scan&& scan) {
        Frame& f = stack_.back();
        size_t n = scan(*f.lexer, current_);
        current_ = lex();
        f.buffer->release_before(current_.begin);
        return n;
    }

    void set_variable(const std::string& name, const std::string& value) { variables_[name] = value; }
    bool has_variable(const std::string& name) const { return variables_.count(name) != 0; }
    // `registry` entries, consulted by `$lookup` and by "{name}" expansion in paths.
    void add_registry(const RegistryEntry& e) { registries_[e.name] = e; }
    // Expands "{name}" (registry value or variable) and "${ENV}" in a path-like string.
    std::string expand(const std::string& s) const;
    // Called for `link` items found through `$lookup`.
    std::function<void(const std::string&, SourceLocation)> on_link;

    uint32_t depth() const { return static_cast<uint32_t>(stack_.size()); }
    // Maya `#:` comments lexed since the parser last cleared them (declarations' UI hints).
    std::vector<LexedHint>& hints() { return hints_; }

private:
    struct Conditional {
        SourceLocation loc;
        bool active;      // this branch is being read
        bool taken;       // some branch of this $if has been taken
        bool parent_active;
        bool seen_else;
    };
    struct Frame {
        std::shared_ptr<SourceBuffer> buffer;
        std::unique_ptr<Lexer> lexer;
        uint32_t file = 0;
        std::string dir;  // folder of the file, for "..." includes
        std::vector<Conditional> conditionals;
    };

    Token lex();      // the next token; directives come back unprocessed; ends of included files pop
    void resolve();   // carries out pending directives at current_
    void directive(const Token& t);
    void include(const Token& t, std::string_view args);
    bool evaluate(const Token& t, std::string_view word, std::string_view args);
    std::string key_value(const std::string& key, bool& defined) const;
    bool push_file(const std::string& path, SourceLocation from);
    void skip_inactive();
    // Updates the conditional stack for $if*/$else*/$endif; false for any other directive.
    bool conditional(const Token& t, std::string_view word, std::string_view args);

    SourceFiles& files_;
    Diagnostics& diags_;
    const ReaderOptions& options_;
    std::vector<Frame> stack_;
    std::unordered_map<std::string, std::string> variables_;
    std::unordered_map<std::string, RegistryEntry> registries_;
    Token current_;
    Token next_;
    bool has_next_ = false;
    uint64_t tokens_since_release_ = 0;
    std::vector<LexedHint> hints_;
};

// Splits the quoted arguments of a directive line: `"a" "b"` -> {a, b}; `<f>` -> {f} with angle=true.
bool split_directive_args(std::string_view args, std::vector<std::string>& out, bool& angle);

}  // namespace mirage
