#include "reader.h"

#include "parser/bind.h"
#include "parser/parser.h"

namespace mirage {

struct Reader::Impl {
    Database& db;
    SourceFiles& files;
    Diagnostics& diags;
    ReaderOptions options;
    BindState bind;

    bool run(const std::function<bool(TokenStream&)>& open) {
        uint32_t errors_before = diags.error_count();
        try {
            TokenStream ts(files, diags, options);
            if (!open(ts)) return false;
            Parser parser(db, files, diags, options, ts, bind);
            parser.parse_all();
            bind_scene(db, diags, options.undeclared_shader_is_error, bind);
        } catch (const TooManyErrors&) {
            return false;
        }
        return diags.error_count() == errors_before;
    }
};

Reader::Reader(Database& db, SourceFiles& files, Diagnostics& diags, ReaderOptions options)
    : impl_(new Impl{db, files, diags, std::move(options), {}}) {}
Reader::~Reader() = default;

bool Reader::read_file(const std::string& path) {
    return impl_->run([&](TokenStream& ts) { return ts.open_file(path, SourceLocation{}); });
}

bool Reader::read_string(const std::string& name, std::string text) {
    return impl_->run([&](TokenStream& ts) {
        ts.open_string(name, std::move(text));
        return true;
    });
}

// At each render: bind what has been read so far, hand the job to the caller, keep reading.
void Parser::finish_render(RenderJob& job) {
    bind_scene(db_, diags_, options_.undeclared_shader_is_error, bind_);
    db_.jobs.push_back(job);
    if (options_.on_render) options_.on_render(db_.jobs.back(), db_);
}

}  // namespace mirage
