// How the process keeps the memory it frees.
#pragma once

namespace screwdem {

/// Keep freed memory in the process for reuse instead of giving it back to
/// the kernel (glibc's malloc; elsewhere a no-op). Each neighbour rebuild
/// frees the old contact lists and allocates new ones of a few megabytes;
/// with glibc's defaults the freed top of the heap goes back to the kernel
/// and every page of the new lists costs a page fault, a large part of a
/// rebuild on a large bed
/// (docs/log/2026-12-19-rebuild-by-owner-no-page-faults.md). Allocations up
/// to 32 MB then come from the heap (larger ones, a history array of more
/// than 1.4 million pairs, are still mapped afresh each time). The peak
/// memory changes little, as the old and new lists are alive together
/// anyway, but freed memory stays resident. Called once by the command line
/// tool's main; a program that embeds the library may call it too.
void keep_freed_memory();

/// The machine's physical memory, bytes (0 where it cannot be read): sizes a
/// scene implies are checked against it before anything is allocated.
double physical_memory_bytes();

}  // namespace screwdem
