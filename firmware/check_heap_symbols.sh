#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# The cheap heap check: no object or archive member given may reference an allocator,
# operator new/delete or the exception runtime (which allocates its exception objects).
# It needs no libc and no link, so it also covers library code an image might not pull
# in. The link-time --wrap ban (firmware/CMakeLists.txt) covers whole images.
#
#   check_heap_symbols.sh NM FILE...      (NM: arm-none-eabi-nm, or nm for host objects)
#
# On 32-bit ARM operator new(unsigned int) is _Znwj; on 64-bit hosts _Znwm.
set -u
if [ $# -lt 2 ]; then
  echo "usage: $0 NM FILE..." >&2
  exit 2
fi
nm=$1
shift
undefined=$("$nm" -u -A "$@") || { echo "check_heap_symbols: $nm failed" >&2; exit 2; }
forbidden='(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|free|_free_r|memalign|_memalign_r|aligned_alloc|posix_memalign|_sbrk|_sbrk_r|_Zn[wa][jm].*|_Zd[la]Pv.*|__cxa_allocate_exception|__cxa_throw|__cxa_rethrow|__cxa_atexit|__aeabi_atexit|atexit)'
hits=$(printf '%s\n' "$undefined" | grep -E "[[:space:]]U ${forbidden}\$")
if [ -n "$hits" ]; then
  echo "check_heap_symbols: FAILED, heap or exception-runtime references:"
  printf '%s\n' "$hits" | sed 's/^/  /'
  exit 1
fi
echo "check_heap_symbols: ok, no allocator, operator new/delete or exception-runtime references in:"
for f in "$@"; do echo "  $f"; done
exit 0
