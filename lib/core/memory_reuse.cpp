#include "core/memory_reuse.h"

#include <unistd.h>

#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

namespace screwdem {

void keep_freed_memory() {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  // 32 MB is the largest threshold glibc accepts on 64-bit systems; setting
  // it also stops glibc from moving the thresholds itself
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace screwdem
