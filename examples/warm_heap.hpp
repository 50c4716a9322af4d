#pragma once
// A heap made ready for a run's big buffers before the run (photon-shoot; docs/performance.md,
// "Whole job, phase by phase"). Without it every fresh 4 KiB page of the photon storage, the
// records a pass collects and the output buffers costs a page fault (26,600 in the airball job,
// ~6% of its processor time), two thirds of them on the main thread in the serial steps between
// batches and passes, and every buffer of more than 128 KiB is unmapped when freed, so the next
// pass faults its pages in again. Here glibc's malloc is told to keep one arena (every thread's
// buffers from the same warmed pages), never to give freed memory back to the system and to
// serve blocks up to 32 MiB from the heap; then the bytes the run will need are allocated in
// 4 MiB blocks, faulted in on the run's threads (MADV_POPULATE_WRITE: one call a block instead of
// a trap a page) and freed again, so the run's own allocations find them in place. (Transparent
// huge pages were tried: a run spent 280 ms compacting memory for them.)
#include <photon/core/parallel.hpp>

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace photon::examples {

/// Prepares `bytes` bytes of heap on `threads` threads (see the file comment). Only a hint: if
/// any step is refused (another allocator, an older kernel) the run is the same, only slower.
inline void warm_heap(std::size_t bytes, unsigned threads) {
    // Never more than a quarter of the memory, nor past the 1 GiB kept: a hint must not be what
    // runs a large job out of memory.
    const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
    const std::size_t memory = pages > 0 && page_size > 0 ? std::size_t(pages) * std::size_t(page_size) : 0;
    bytes = std::min({bytes, memory / 4, std::size_t(1) << 30});
    mallopt(M_ARENA_MAX, 1);
    mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's largest: bigger blocks are still mapped alone
    mallopt(M_TRIM_THRESHOLD, 1 << 30);  // keep what is freed (up to 1 GiB) for the next buffer
    // Blocks below the mapping threshold, so they come from the heap and go back to it.
    constexpr std::size_t block = std::size_t(4) << 20; // small enough for the threads to share evenly
    const std::uintptr_t page = page_size > 0 ? std::uintptr_t(page_size) : 4096;
    std::vector<void*> blocks;
    for (std::size_t got = 0; got < bytes; got += block) {
        void* const b = std::malloc(block);
        if (b == nullptr) break;
        blocks.push_back(b);
    }
    parallel_for(blocks.size(), threads, 1, [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            // The whole pages inside the block, faulted in by one call (Linux 5.14's
            // MADV_POPULATE_WRITE); where it is refused, one write a page does the same.
            const auto from = (reinterpret_cast<std::uintptr_t>(blocks[k]) + page - 1) / page * page;
            const auto to = (reinterpret_cast<std::uintptr_t>(blocks[k]) + block) / page * page;
            if (madvise(reinterpret_cast<void*>(from), to - from, 23 /* MADV_POPULATE_WRITE */) != 0)
                for (auto at = from; at < to; at += page) *reinterpret_cast<volatile unsigned char*>(at) = 0;
        }
    });
    for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
}

} // namespace photon::examples
