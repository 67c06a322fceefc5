/*
 * alloc_count.c - an LD_PRELOAD allocation counter for the tests (not part of
 * the library).  While armed, every malloc/calloc/realloc/aligned allocation
 * made by any thread of the process (the core, LAPACKE, the C library) is
 * counted; the calls are then passed to glibc's own allocator.  The program
 * under test finds the two functions below through weak references.
 */
#include <stddef.h>

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t n);
extern void *__libc_memalign(size_t align, size_t n);

static _Atomic long alloc_count;
static _Atomic int alloc_armed;

void hs_test_alloc_arm(int on);
long hs_test_alloc_count(void);
void *malloc(size_t n);
void *calloc(size_t n, size_t size);
void *realloc(void *p, size_t n);
void *aligned_alloc(size_t align, size_t n);
int posix_memalign(void **out, size_t align, size_t n);
void *memalign(size_t align, size_t n);

void hs_test_alloc_arm(int on) { alloc_armed = on; }
long hs_test_alloc_count(void) { return alloc_count; }

void *malloc(size_t n)
{
    if (alloc_armed) ++alloc_count;
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t size)
{
    if (alloc_armed) ++alloc_count;
    return __libc_calloc(n, size);
}

void *realloc(void *p, size_t n)
{
    if (alloc_armed) ++alloc_count;
    return __libc_realloc(p, n);
}

void *aligned_alloc(size_t align, size_t n)
{
    if (alloc_armed) ++alloc_count;
    return __libc_memalign(align, n);
}

void *memalign(size_t align, size_t n)
{
    if (alloc_armed) ++alloc_count;
    return __libc_memalign(align, n);
}

int posix_memalign(void **out, size_t align, size_t n)
{
    if (alloc_armed) ++alloc_count;
    void *p = __libc_memalign(align, n);
    if (p == NULL) return 12; /* ENOMEM */
    *out = p;
    return 0;
}
