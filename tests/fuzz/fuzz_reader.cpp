// libFuzzer entry point for the .mi reader: any byte string must be read without a crash, a
// sanitizer report, a leak, an exception escaping the reader, or unbounded time or memory.
//
// The limits are lowered from their defaults so that a short input cannot legitimately ask for
// gigabytes (a declared count of 2^31 vertices) or recurse deeply; the reader must still reject
// what exceeds them with a diagnostic, never by failing.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "engine/core/diagnostics.h"
#include "engine/core/source.h"
#include "engine/scene/database.h"
#include "parser/reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    mirage::SourceFiles files;
    mirage::Diagnostics diags(files);  // no stream: diagnostics are collected, not printed
    diags.set_max_errors(50);
    mirage::Database db;

    mirage::ReaderOptions options;
    options.use_env_include_path = false;  // the environment must not change what is read
    options.limits.max_count = 1ull << 20;
    options.limits.max_token_bytes = 1ull << 20;
    options.limits.max_nesting = 32;
    options.limits.max_include_depth = 8;

    mirage::Reader reader(db, files, diags, std::move(options));
    reader.read_string("fuzz.mi", std::string(reinterpret_cast<const char*>(data), size));
    return 0;
}
