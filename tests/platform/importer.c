/* A minimal FMI 2.0 co-simulation importer, built natively (gcc, dlopen) and for Windows
 * (x86_64-w64-mingw32-gcc, LoadLibrary), so that tests/python/test_platforms.py runs each
 * shipped binary the way a C importer does and compares the two.
 *
 *   importer LIBRARY GUID RESOURCE_URI STOP STEP [r:VR=VALUE | i:VR=VALUE | b:VR=0|1 | o:VR]...
 *
 * It instantiates a co-simulation instance, sets the given parameters in Initialization Mode,
 * steps from 0 to STOP with STEP and prints, after each step, each requested real output as
 * "TIME VR VALUE" (%.17g).
 * Any status other than fmi2OK or fmi2Warning ends it with exit status 1. The FMI types are
 * written out here (the standard's headers are plain typedefs) so that nothing but a C
 * compiler is needed. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(Library lib, const char *name) { return (void *)GetProcAddress(lib, name); }
static void close_library(Library lib) { FreeLibrary(lib); }
#else
#include <dlfcn.h>
typedef void *Library;
static Library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(Library lib, const char *name) { return dlsym(lib, name); }
static void close_library(Library lib) { dlclose(lib); }
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef int fmi2Status; /* fmi2OK = 0, fmi2Warning = 1, ... */
enum { fmi2OK = 0, fmi2Warning = 1, fmi2CoSimulation = 1 };

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%d %s] %s: ", status, category ? category : "", name ? name : "");
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static Library lib;

static void *need(const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        fprintf(stderr, "importer: %s is not exported\n", name);
        exit(1);
    }
    return f;
}

static void check(fmi2Status status, const char *call) {
    if (status != fmi2OK && status != fmi2Warning) {
        fprintf(stderr, "importer: %s returned status %d\n", call, status);
        exit(1);
    }
}

#define MAX_OUTPUTS 256

int main(int argc, char **argv) {
    if (argc < 6) {
        fprintf(stderr, "usage: %s LIBRARY GUID RESOURCE_URI STOP STEP [r:VR=V|i:VR=V|b:VR=V|o:VR]...\n", argv[0]);
        return 2;
    }
    lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "importer: cannot load %s\n", argv[1]);
        return 1;
    }
    const char *(*get_version)(void) = need("fmi2GetVersion");
    const char *(*get_types_platform)(void) = need("fmi2GetTypesPlatform");
    fmi2Component (*instantiate)(fmi2String, int, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                 fmi2Boolean, fmi2Boolean) = need("fmi2Instantiate");
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) =
        need("fmi2SetupExperiment");
    fmi2Status (*enter_init)(fmi2Component) = need("fmi2EnterInitializationMode");
    fmi2Status (*exit_init)(fmi2Component) = need("fmi2ExitInitializationMode");
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *) =
        need("fmi2SetReal");
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Integer *) =
        need("fmi2SetInteger");
    fmi2Status (*set_boolean)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Boolean *) =
        need("fmi2SetBoolean");
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *) =
        need("fmi2GetReal");
    fmi2Status (*do_step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = need("fmi2DoStep");
    fmi2Status (*terminate)(fmi2Component) = need("fmi2Terminate");
    void (*free_instance)(fmi2Component) = need("fmi2FreeInstance");

    printf("version %s\nplatform %s\n", get_version(), get_types_platform());
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("importer", fmi2CoSimulation, argv[2], argv[3], &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "importer: fmi2Instantiate returned NULL\n");
        return 1;
    }
    double stop = atof(argv[4]), step = atof(argv[5]);
    check(setup(c, 0, 0.0, 0.0, 1, stop), "fmi2SetupExperiment");
    check(enter_init(c), "fmi2EnterInitializationMode");

    fmi2ValueReference outputs[MAX_OUTPUTS];
    size_t n_outputs = 0;
    for (int i = 6; i < argc; i++) {
        char kind = argv[i][0];
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[i] + 2, NULL, 10);
        const char *eq = strchr(argv[i], '=');
        if (argv[i][1] != ':' || (kind != 'o' && !eq)) {
            fprintf(stderr, "importer: bad argument %s\n", argv[i]);
            return 2;
        }
        if (kind == 'r') {
            fmi2Real v = strtod(eq + 1, NULL);
            check(set_real(c, &vr, 1, &v), argv[i]);
        } else if (kind == 'i') {
            fmi2Integer v = atoi(eq + 1);
            check(set_integer(c, &vr, 1, &v), argv[i]);
        } else if (kind == 'b') {
            fmi2Boolean v = atoi(eq + 1) != 0;
            check(set_boolean(c, &vr, 1, &v), argv[i]);
        } else if (kind == 'o' && n_outputs < MAX_OUTPUTS) {
            outputs[n_outputs++] = vr;
        } else {
            fprintf(stderr, "importer: bad argument %s\n", argv[i]);
            return 2;
        }
    }
    check(exit_init(c), "fmi2ExitInitializationMode");

    long steps = (long)(stop / step + 0.5);
    for (long k = 1; k <= steps; k++) {
        check(do_step(c, (k - 1) * step, step, 1), "fmi2DoStep");
        for (size_t i = 0; i < n_outputs; i++) {
            fmi2Real v;
            check(get_real(c, &outputs[i], 1, &v), "fmi2GetReal");
            printf("%.17g %u %.17g\n", k * step, outputs[i], v);
        }
    }
    check(terminate(c), "fmi2Terminate");
    free_instance(c);
    close_library(lib);
    return 0;
}
