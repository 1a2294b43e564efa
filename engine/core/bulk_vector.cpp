#include "bulk_vector.h"

#include <sys/mman.h>

namespace mirage::bulk {

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14
#endif

static size_t rounded(size_t bytes) { return (bytes + 4095) / 4096 * 4096; }

void* map(size_t bytes) {
    size_t len = rounded(bytes);
    void* p = ::mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    // Hints; without them the pages fault in one by one. A growing std::vector copies its old
    // contents into the first half of the new block at once, so that half is populated in one
    // call; the second half fills gradually and is left to fault, so unused capacity costs no RSS.
    if (len >= (size_t(2) << 20)) ::madvise(p, len, MADV_HUGEPAGE);
    ::madvise(p, rounded(bytes / 2), MADV_POPULATE_WRITE);
    return p;
}

void unmap(void* p, size_t bytes) { ::munmap(p, rounded(bytes)); }

}  // namespace mirage::bulk
