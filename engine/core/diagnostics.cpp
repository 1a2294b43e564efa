#include "diagnostics.h"

#include <ostream>
#include <sstream>

namespace mirage {

void Diagnostics::error(const SourceLocation& loc, std::string id, std::string message) {
    ++errors_;
    emit(Diagnostic{Severity::error, loc, std::move(id), std::move(message)});
    if (max_errors_ != 0 && errors_ >= max_errors_) {
        if (stream_) *stream_ << "mirage: stopping after " << errors_ << " errors (see --max-errors)\n";
        throw TooManyErrors{};
    }
}

void Diagnostics::warning(const SourceLocation& loc, std::string id, std::string message) {
    if (!warnings_) return;
    ++warnings_count_;
    emit(Diagnostic{Severity::warning, loc, std::move(id), std::move(message)});
}

void Diagnostics::note(const SourceLocation& loc, std::string message) {
    emit(Diagnostic{Severity::note, loc, {}, std::move(message)});
}

static const char* severity_name(Severity s) {
    switch (s) {
        case Severity::note: return "note";
        case Severity::warning: return "warning";
        case Severity::error: return "error";
    }
    return "error";
}

std::string Diagnostics::format_head(const Diagnostic& d) const {
    std::ostringstream os;
    if (d.location.valid()) {
        os << files_.path(d.location.file) << ':' << d.location.line << ':' << d.location.column << ": ";
    } else {
        os << "mirage: ";
    }
    os << severity_name(d.severity) << ": " << d.message;
    if (!d.id.empty()) os << " [" << d.id << ']';
    return os.str();
}

std::string Diagnostics::format(const Diagnostic& d) const {
    std::ostringstream os;
    os << format_head(d) << '\n';
    std::string line = files_.line_text(d.location);
    if (!line.empty()) {
        std::string num = std::to_string(d.location.line);
        os << ' ' << num << " | " << line << '\n';
        os << ' ' << std::string(num.size(), ' ') << " | ";
        for (uint32_t i = 1; i < d.location.column && i - 1 < line.size(); ++i)
            os << (line[i - 1] == '\t' ? '\t' : ' ');
        os << "^\n";
    }
    return os.str();
}

void Diagnostics::emit(Diagnostic d) {
    if (stream_) {
        // The include chain, once per change of file, as GCC prints it.
        if (d.location.valid() && d.severity != Severity::note && d.location.file != last_chain_file_) {
            last_chain_file_ = d.location.file;
            SourceLocation from = files_.file(d.location.file).included_from;
            bool first = true;
            while (from.valid()) {
                *stream_ << (first ? "In file included from " : "                 from ")
                         << files_.path(from.file) << ':' << from.line << ":\n";
                first = false;
                from = files_.file(from.file).included_from;
            }
        }
        *stream_ << format(d);
    }
    list_.push_back(std::move(d));
}

}  // namespace mirage
