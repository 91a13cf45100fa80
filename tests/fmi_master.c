/* A small FMI 2.0 co-simulation master in C, for tests/fmu_windows.rs: it loads the FMU's
 * library at run time (dlopen on Linux, LoadLibrary on Windows), instantiates it, sets up and
 * initializes an experiment, steps it with a force input and prints every output after every
 * step. The same file is compiled with gcc (against the Linux .so) and with mingw-w64 (against
 * the win64 .dll, run under wine), so that the two libraries can be compared line by line.
 *
 *   fmi_master LIBRARY RESOURCE_URI GUID MODES STEPS DT
 *
 * Output: a line "t <time>" per step, then "vr <value reference> <value>" for each output
 * (p, p', p'' of each mode: value references MODES .. 4 MODES - 1) and the wet frequencies
 * (8 MODES + 1 ..), all with 17 significant digits. Exit 0 when every call answered fmi2OK;
 * otherwise the failing call is named on stderr and the exit status is 1.
 *
 * The FMI 2.0 types are declared here (no fmi2Functions.h needed): fmi2Component is void*,
 * fmi2Real double, fmi2Integer/fmi2Boolean/fmi2Status int, fmi2ValueReference unsigned int.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library_t;
static library_t open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(library_t lib, const char *name) { return (void *)GetProcAddress(lib, name); }
#else
#include <dlfcn.h>
typedef void *library_t;
static library_t open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library_t lib, const char *name) { return dlsym(lib, name); }
#endif

typedef void *component_t;
typedef void (*logger_t)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    logger_t logger;
    void *(*allocate_memory)(size_t, size_t);
    void (*free_memory)(void *);
    void (*step_finished)(void *, int);
    void *component_environment;
} callbacks_t;

typedef component_t (*instantiate_t)(const char *, int, const char *, const char *,
                                     const callbacks_t *, int, int);
typedef int (*setup_t)(component_t, int, double, double, int, double);
typedef int (*plain_t)(component_t);
typedef void (*free_t)(component_t);
typedef int (*reals_t)(component_t, const unsigned int *, size_t, double *);
typedef int (*set_reals_t)(component_t, const unsigned int *, size_t, const double *);
typedef int (*step_t)(component_t, double, double, int);

static void logger(void *env, const char *name, int status, const char *category,
                   const char *format, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %d %s] ", name, status, category);
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
    fputc('\n', stderr);
}

static void *need(library_t lib, const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        fprintf(stderr, "fmi_master: the library does not export %s\n", name);
        exit(1);
    }
    return f;
}

static void check(int status, const char *call) {
    if (status != 0) {
        fprintf(stderr, "fmi_master: %s answered status %d\n", call, status);
        exit(1);
    }
}

int main(int argc, char **argv) {
    if (argc != 7) {
        fprintf(stderr, "usage: fmi_master LIBRARY RESOURCE_URI GUID MODES STEPS DT\n");
        return 2;
    }
    const char *path = argv[1], *uri = argv[2], *guid = argv[3];
    unsigned int modes = (unsigned int)atoi(argv[4]);
    int steps = atoi(argv[5]);
    double dt = atof(argv[6]);
    if (modes == 0 || modes > 64 || steps < 1 || !(dt > 0)) {
        fprintf(stderr, "fmi_master: bad MODES, STEPS or DT\n");
        return 2;
    }
    library_t lib = open_library(path);
    if (!lib) {
        fprintf(stderr, "fmi_master: cannot load %s\n", path);
        return 1;
    }
    instantiate_t instantiate = (instantiate_t)need(lib, "fmi2Instantiate");
    setup_t setup = (setup_t)need(lib, "fmi2SetupExperiment");
    plain_t enter = (plain_t)need(lib, "fmi2EnterInitializationMode");
    plain_t exit_init = (plain_t)need(lib, "fmi2ExitInitializationMode");
    plain_t terminate = (plain_t)need(lib, "fmi2Terminate");
    free_t free_instance = (free_t)need(lib, "fmi2FreeInstance");
    reals_t get_real = (reals_t)need(lib, "fmi2GetReal");
    set_reals_t set_real = (set_reals_t)need(lib, "fmi2SetReal");
    step_t do_step = (step_t)need(lib, "fmi2DoStep");

    callbacks_t callbacks = {logger, calloc, free, NULL, NULL};
    /* fmi2CoSimulation = 1, visible = 0, loggingOn = 0 */
    component_t c = instantiate("hull", 1, guid, uri, &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi_master: fmi2Instantiate answered NULL\n");
        return 1;
    }
    check(setup(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    check(enter(c), "fmi2EnterInitializationMode");
    check(exit_init(c), "fmi2ExitInitializationMode");

    /* The outputs: p, p', p'' of each mode, then the wet frequencies (calculated parameters). */
    unsigned int vr[4 * 64];
    size_t n = 0;
    for (unsigned int k = modes; k < 4 * modes; k++) vr[n++] = k;
    for (unsigned int i = 0; i < modes; i++) vr[n++] = 8 * modes + 1 + i;
    double value[4 * 64];
    unsigned int force_vr[64];
    double force[64];
    for (unsigned int i = 0; i < modes; i++) force_vr[i] = i;

    double t = 0.0;
    for (int step = 0; step < steps; step++) {
        /* A smooth force of a different amplitude per mode, N.m. */
        for (unsigned int i = 0; i < modes; i++) force[i] = 1.0e4 * (i + 1) * sin(3.0 * t);
        check(set_real(c, force_vr, modes, force), "fmi2SetReal");
        check(do_step(c, t, dt, 1), "fmi2DoStep");
        t += dt;
        check(get_real(c, vr, n, value), "fmi2GetReal");
        printf("t %.17g\n", t);
        for (size_t k = 0; k < n; k++) printf("vr %u %.17g\n", vr[k], value[k]);
    }
    check(terminate(c), "fmi2Terminate");
    free_instance(c);
    return 0;
}
