// Source files and locations: every diagnostic points at a file, line and column, and every file
// remembers where it was included from so a message can print its include chain.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mirage {

// A position in a source file. file == 0 means "no location" (command line, internal).
struct SourceLocation {
    uint32_t file = 0;
    uint32_t line = 0;    // 1-based
    uint32_t column = 0;  // 1-based, in bytes
    uint64_t offset = 0;  // byte offset of the position in the file

    bool valid() const { return file != 0; }
};

// The bytes of one source file: a read-only memory mapping for regular files (so a 200 MB scene
// is not copied), or an owned buffer for in-memory text. Consumed parts of a mapping can be
// released while reading so the resident set stays bounded.
class SourceBuffer {
public:
    static std::unique_ptr<SourceBuffer> from_string(std::string text);
    // Opens and maps a regular file. On failure returns null and sets `error` to a readable reason.
    static std::unique_ptr<SourceBuffer> map_file(const std::string& path, std::string& error);
    ~SourceBuffer();
    SourceBuffer(const SourceBuffer&) = delete;
    SourceBuffer& operator=(const SourceBuffer&) = delete;

    const char* begin() const { return data_; }
    const char* end() const { return data_ + size_; }
    size_t size() const { return size_; }
    // Reading has reached `p`: maps the window ahead in one call (instead of a page fault per 4 KiB
    // page) and tells the OS the bytes well behind are no longer needed (they stay readable).
    void release_before(const char* p);

private:
    SourceBuffer() = default;
    const char* data_ = nullptr;
    size_t size_ = 0;
    bool mapped_ = false;
    size_t released_ = 0;
    size_t populated_ = 0;
    void populate(size_t from);
    std::string owned_;
};

// The registry of every file read in one session. File ids start at 1.
class SourceFiles {
public:
    struct File {
        std::string path;
        SourceLocation included_from;  // invalid for a top-level file
        std::shared_ptr<SourceBuffer> buffer;
    };

    uint32_t add(std::string path, SourceLocation included_from, std::shared_ptr<SourceBuffer> buffer);
    const File& file(uint32_t id) const { return files_.at(id - 1); }
    const std::string& path(uint32_t id) const { return file(id).path; }
    size_t count() const { return files_.size(); }
    // The text of the line containing `loc`, without its newline (empty if unavailable).
    std::string line_text(const SourceLocation& loc) const;

private:
    std::vector<File> files_;
};

}  // namespace mirage
