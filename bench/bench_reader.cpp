// mirage_bench_reader FILE.mi
//
// Reads one scene with mirage::Reader and reports how fast and how compactly: the file size, the
// wall time of read_file(), the throughput, the geometry the Database holds
// (Database::geometry_bytes()), the process's peak resident set (getrusage ru_maxrss) and the
// ratio peak RSS / geometry. Diagnostics go to stderr; any error makes the exit status 1.
//
// Sizes are in MiB (2^20 bytes), rates in MiB/s. The last line is machine-readable:
//   RESULT file_mib=... seconds=... mib_per_s=... geometry_mib=... peak_rss_mib=... rss_per_geometry=...
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>

#include "engine/core/diagnostics.h"
#include "engine/core/source.h"
#include "engine/scene/database.h"
#include "parser/reader.h"

namespace {

constexpr double kMiB = 1024.0 * 1024.0;

double peak_rss_mib() {
    rusage usage{};
    if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    return static_cast<double>(usage.ru_maxrss) * 1024.0 / kMiB;  // Linux reports KiB
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s FILE.mi\n", argc > 0 ? argv[0] : "mirage_bench_reader");
        return 2;
    }
    const std::string path = argv[1];
    std::error_code ec;
    const auto file_bytes = std::filesystem::file_size(path, ec);
    if (ec) {
        std::fprintf(stderr, "mirage_bench_reader: %s: %s\n", path.c_str(), ec.message().c_str());
        return 1;
    }

    mirage::SourceFiles files;
    mirage::Diagnostics diags(files);
    diags.set_stream(&std::cerr);
    diags.set_max_errors(20);
    mirage::Database db;
    mirage::ReaderOptions options;
    options.use_env_include_path = false;  // results must not depend on MI_RAY_INCPATH

    mirage::Reader reader(db, files, diags, std::move(options));
    const auto start = std::chrono::steady_clock::now();
    const bool ok = reader.read_file(path);
    const auto stop = std::chrono::steady_clock::now();
    const double rss = peak_rss_mib();

    if (!ok || diags.error_count() != 0) {
        std::fprintf(stderr, "mirage_bench_reader: %s: %u error(s); no result\n", path.c_str(),
                     diags.error_count());
        return 1;
    }

    const double seconds = std::chrono::duration<double>(stop - start).count();
    const double file_mib = static_cast<double>(file_bytes) / kMiB;
    const double geometry_mib = static_cast<double>(db.geometry_bytes()) / kMiB;
    const double rate = seconds > 0 ? file_mib / seconds : 0;
    const double ratio = geometry_mib > 0 ? rss / geometry_mib : 0;

    std::printf("file            %s\n", path.c_str());
    std::printf("file size       %.1f MiB\n", file_mib);
    std::printf("elements        %zu\n", db.element_count());
    std::printf("wall time       %.3f s\n", seconds);
    std::printf("throughput      %.1f MiB/s\n", rate);
    std::printf("geometry        %.1f MiB\n", geometry_mib);
    std::printf("peak RSS        %.1f MiB\n", rss);
    std::printf("RSS / geometry  %.2f\n", ratio);
    std::printf("RESULT file_mib=%.2f seconds=%.4f mib_per_s=%.2f geometry_mib=%.2f peak_rss_mib=%.2f "
                "rss_per_geometry=%.3f\n",
                file_mib, seconds, rate, geometry_mib, rss, ratio);
    std::fflush(stdout);
    return 0;
}
