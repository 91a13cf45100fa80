/* Loads the unwind probe library (tests/unwind_probe) and calls it: a panic caught inside it,
 * twice, then a call without a panic. Prints "caught caught alive" when the library's panics
 * unwind to its catch_unwind; a library whose unwinding is broken aborts the process instead.
 *
 *   probe LIBRARY
 */
#include <stdio.h>

#ifdef _WIN32
#include <windows.h>
#define OPEN(path) ((void *)LoadLibraryA(path))
#define SYMBOL(lib, name) ((void *)GetProcAddress((HMODULE)(lib), name))
#else
#include <dlfcn.h>
#define OPEN(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYMBOL(lib, name) dlsym(lib, name)
#endif

typedef int (*probe_t)(int);

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: probe LIBRARY\n");
        return 2;
    }
    void *lib = OPEN(argv[1]);
    if (!lib) {
        fprintf(stderr, "probe: cannot load %s\n", argv[1]);
        return 1;
    }
    probe_t probe = (probe_t)SYMBOL(lib, "wetmodes_unwind_probe");
    if (!probe) {
        fprintf(stderr, "probe: no wetmodes_unwind_probe in %s\n", argv[1]);
        return 1;
    }
    int first = probe(5), second = probe(40), alive = probe(-7);
    printf("%s %s %s\n", first == -1 ? "caught" : "wrong", second == -1 ? "caught" : "wrong",
           alive == -7 ? "alive" : "wrong");
    fflush(stdout);
    return first == -1 && second == -1 && alive == -7 ? 0 : 1;
}
