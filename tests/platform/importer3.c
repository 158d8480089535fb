/* A minimal FMI 3.0 co-simulation importer, built natively (gcc) and cross-built for
 * aarch64-linux (zig cc), so that tests/python/test_platforms.py runs the FMI 3 FMU's binaries
 * the way a C importer does and compares them (the aarch64 one under qemu-user).
 *
 *   importer3 LIBRARY TOKEN STOP STEP [f:VR=VALUE | i:VR=VALUE | e:VR=VALUE | b:VR=0|1 | o:VR]...
 *
 * f: Float64, i: Int32, e: an Enumeration (Int64), b: Boolean, o: a Float64 output to print.
 * It instantiates a co-simulation instance, sets the values in Initialization Mode, steps from 0
 * to STOP with STEP and prints, after each step, each output as "TIME VR VALUE" (%.17g). Any
 * status other than fmi3OK ends it with exit status 1. The FMI types are written out here. */
#include <dlfcn.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef uint32_t fmi3ValueReference;
typedef int fmi3Status; /* fmi3OK = 0 */
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);

static void log_message(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, category ? category : "", message);
}

static void *lib;

static void *need(const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "importer3: %s is not exported\n", name);
        exit(1);
    }
    return f;
}

static void check(fmi3Status status, const char *call) {
    if (status != 0) {
        fprintf(stderr, "importer3: %s returned status %d\n", call, status);
        exit(1);
    }
}

#define MAX_OUTPUTS 256

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: %s LIBRARY TOKEN STOP STEP [f:|i:|e:|b:VR=V|o:VR]...\n", argv[0]);
        return 2;
    }
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "importer3: cannot load %s: %s\n", argv[1], dlerror());
        return 1;
    }
    const char *(*get_version)(void) = need("fmi3GetVersion");
    fmi3Instance (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool,
                                const fmi3ValueReference *, size_t, void *, fmi3LogMessageCallback,
                                void *) = need("fmi3InstantiateCoSimulation");
    fmi3Status (*enter_init)(fmi3Instance, bool, double, double, bool, double) =
        need("fmi3EnterInitializationMode");
    fmi3Status (*exit_init)(fmi3Instance) = need("fmi3ExitInitializationMode");
    fmi3Status (*set_float64)(fmi3Instance, const fmi3ValueReference *, size_t, const double *, size_t) =
        need("fmi3SetFloat64");
    fmi3Status (*set_int32)(fmi3Instance, const fmi3ValueReference *, size_t, const int32_t *, size_t) =
        need("fmi3SetInt32");
    fmi3Status (*set_int64)(fmi3Instance, const fmi3ValueReference *, size_t, const int64_t *, size_t) =
        need("fmi3SetInt64");
    fmi3Status (*set_boolean)(fmi3Instance, const fmi3ValueReference *, size_t, const bool *, size_t) =
        need("fmi3SetBoolean");
    fmi3Status (*get_float64)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t) =
        need("fmi3GetFloat64");
    fmi3Status (*do_step)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *) =
        need("fmi3DoStep");
    fmi3Status (*terminate)(fmi3Instance) = need("fmi3Terminate");
    void (*free_instance)(fmi3Instance) = need("fmi3FreeInstance");

    printf("version %s\n", get_version());
    fmi3Instance c = instantiate("importer3", argv[2], NULL, false, false, false, false, NULL, 0, NULL,
                                 log_message, NULL);
    if (!c) {
        fprintf(stderr, "importer3: fmi3InstantiateCoSimulation returned NULL\n");
        return 1;
    }
    double stop = atof(argv[3]), step = atof(argv[4]);
    check(enter_init(c, false, 0.0, 0.0, true, stop), "fmi3EnterInitializationMode");
    fmi3ValueReference outputs[MAX_OUTPUTS];
    size_t n_outputs = 0;
    for (int i = 5; i < argc; i++) {
        char kind = argv[i][0];
        fmi3ValueReference vr = (fmi3ValueReference)strtoul(argv[i] + 2, NULL, 10);
        const char *eq = strchr(argv[i], '=');
        if (argv[i][1] != ':' || (kind != 'o' && !eq)) {
            fprintf(stderr, "importer3: bad argument %s\n", argv[i]);
            return 2;
        }
        if (kind == 'f') {
            double v = strtod(eq + 1, NULL);
            check(set_float64(c, &vr, 1, &v, 1), argv[i]);
        } else if (kind == 'i') {
            int32_t v = atoi(eq + 1);
            check(set_int32(c, &vr, 1, &v, 1), argv[i]);
        } else if (kind == 'e') {
            int64_t v = atoll(eq + 1);
            check(set_int64(c, &vr, 1, &v, 1), argv[i]);
        } else if (kind == 'b') {
            bool v = atoi(eq + 1) != 0;
            check(set_boolean(c, &vr, 1, &v, 1), argv[i]);
        } else if (kind == 'o' && n_outputs < MAX_OUTPUTS) {
            outputs[n_outputs++] = vr;
        } else {
            fprintf(stderr, "importer3: bad argument %s\n", argv[i]);
            return 2;
        }
    }
    check(exit_init(c), "fmi3ExitInitializationMode");
    double values[MAX_OUTPUTS];
    int steps = (int)(stop / step + 0.5);
    for (int k = 0; k < steps; k++) {
        double t = k * step;
        bool event = false, terminate_now = false, early = false;
        double last = 0.0;
        check(do_step(c, t, step, true, &event, &terminate_now, &early, &last), "fmi3DoStep");
        check(get_float64(c, outputs, n_outputs, values, n_outputs), "fmi3GetFloat64");
        for (size_t j = 0; j < n_outputs; j++) {
            printf("%.17g %u %.17g\n", last, outputs[j], values[j]);
        }
    }
    check(terminate(c), "fmi3Terminate");
    free_instance(c);
    dlclose(lib);
    return 0;
}
