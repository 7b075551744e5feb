#!/usr/bin/env python3
"""What fresh anonymous memory costs on this machine (docs/PERFORMANCE.md, "Page faults").

Maps SIZE MiB (default 64) three ways, REPEATS times (default 3), and prints the time to write one
byte in every 4 KiB page: on 4 KiB pages (a fault per page), after MADV_POPULATE_WRITE (the pages
made in one call, Linux 5.14+), and on a 2 MiB-aligned range advised MADV_HUGEPAGE (a fault per
2 MiB where the kernel has transparent huge pages).
    bench/memory/page_fault_cost.py [SIZE_MIB] [REPEATS]
"""
import ctypes
import mmap
import sys
import time

PAGE = 4096
HUGE = 2 << 20
MADV_POPULATE_WRITE = 23  # linux/mman.h; the mmap module may not name it


def touch(m, start, size):
    for i in range(start, start + size, PAGE):
        m[i] = 1


def timed(size, advise):
    m = mmap.mmap(-1, size + HUGE, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    address = ctypes.addressof(ctypes.c_char.from_buffer(m))
    start = (-address) % HUGE if advise == "huge" else 0
    t0 = time.perf_counter()
    if advise == "populate":
        m.madvise(MADV_POPULATE_WRITE, start, size)
    elif advise == "huge":
        m.madvise(mmap.MADV_HUGEPAGE, start, size)
    touch(m, start, size)
    seconds = time.perf_counter() - t0
    m.close()
    return seconds


def main():
    size = int(sys.argv[1] if len(sys.argv) > 1 else 64) << 20
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    pages = size // PAGE
    for _ in range(repeats):
        row = []
        for advise in ("4k", "populate", "huge"):
            s = timed(size, advise)
            row.append(f"{advise} {s * 1e3:.1f} ms ({s * 1e6 / pages:.2f} us per 4 KiB page)")
        print(f"{size >> 20} MiB: " + "; ".join(row))


if __name__ == "__main__":
    main()
