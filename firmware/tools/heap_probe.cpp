// SPDX-License-Identifier: Apache-2.0
// Deliberately allocates, to prove the heap checks have teeth: linking this into an
// image must fail (test heap_ban_catches_malloc), and check_heap_symbols.sh must flag
// its object (test heap_symbols_catches_probe).
#include <cstdlib>

int main(int, char**) {
    void* volatile p = std::malloc(16);
    std::free(p);
    int* volatile q = new int(1);
    delete q;
    return 0;
}
