#include "source.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mirage {

std::unique_ptr<SourceBuffer> SourceBuffer::from_string(std::string text) {
    std::unique_ptr<SourceBuffer> b(new SourceBuffer);
    b->owned_ = std::move(text);
    b->data_ = b->owned_.data();
    b->size_ = b->owned_.size();
    return b;
}

std::unique_ptr<SourceBuffer> SourceBuffer::map_file(const std::string& path, std::string& error) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        error = std::strerror(errno);
        return nullptr;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        error = std::strerror(errno);
        ::close(fd);
        return nullptr;
    }
    // Only regular files: a device or FIFO could be endless (/dev/zero) or block forever.
    if (!S_ISREG(st.st_mode)) {
        error = S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file";
        ::close(fd);
        return nullptr;
    }
    std::unique_ptr<SourceBuffer> b(new SourceBuffer);
    if (st.st_size == 0) {
        ::close(fd);
        b->data_ = b->owned_.data();
        return b;
    }
    void* p = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) {
        error = std::strerror(errno);
        return nullptr;
    }
    ::madvise(p, static_cast<size_t>(st.st_size), MADV_SEQUENTIAL);
    b->data_ = static_cast<const char*>(p);
    b->size_ = static_cast<size_t>(st.st_size);
    b->mapped_ = true;
    b->populate(0);
    return b;
}

SourceBuffer::~SourceBuffer() {
    if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

#ifndef MADV_POPULATE_READ
#define MADV_POPULATE_READ 22  // Linux 5.14
#endif

// The read-ahead window: populated in one madvise call when reading gets within half of its end.
static constexpr size_t kWindow = size_t(16) << 20;

void SourceBuffer::populate(size_t from) {
    static const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
    size_t begin = std::max(from, populated_) / page * page;
    size_t end = std::min(size_, from + kWindow);
    if (end <= begin) return;
    // Older kernels reject the advice; the pages then fault in one by one as before.
    ::madvise(const_cast<char*>(data_) + begin, end - begin, MADV_POPULATE_READ);
    populated_ = end;
}

void SourceBuffer::release_before(const char* p) {
    if (!mapped_) return;
    size_t pos = static_cast<size_t>(p - data_);
    if (pos + kWindow / 2 > populated_ && populated_ < size_) populate(pos);
    static const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
    // Keep the last MiB: the current and peeked tokens, and diagnostics, may still look back.
    size_t at = static_cast<size_t>(p - data_);
    if (at < (1u << 20)) return;
    size_t upto = (at - (1u << 20)) / page * page;
    if (upto <= released_ + (8u << 20)) return;  // release in steps of at least 8 MiB
    ::madvise(const_cast<char*>(data_) + released_, upto - released_, MADV_DONTNEED);
    released_ = upto;
}

uint32_t SourceFiles::add(std::string path, SourceLocation included_from,
                          std::shared_ptr<SourceBuffer> buffer) {
    files_.push_back(File{std::move(path), included_from, std::move(buffer)});
    return static_cast<uint32_t>(files_.size());
}

std::string SourceFiles::line_text(const SourceLocation& loc) const {
    if (!loc.valid() || loc.file > files_.size()) return {};
    const auto& buf = files_[loc.file - 1].buffer;
    if (!buf || loc.offset > buf->size()) return {};
    const char* b = buf->begin();
    const char* e = buf->end();
    const char* p = b + loc.offset;
    const char* s = p;
    while (s > b && s[-1] != '\n') --s;
    const char* t = p;
    while (t < e && *t != '\n' && *t != '\r') ++t;
    if (t - s > 400) return {};  // a minified line: not worth echoing
    std::string line(s, t);
    size_t unprintable = 0;
    for (char& c : line)
        if (static_cast<unsigned char>(c) < 32 && c != '\t') {
            c = '?';
            ++unprintable;
        }
    if (unprintable > line.size() / 4) return {};  // binary data
    return line;
}

}  // namespace mirage
