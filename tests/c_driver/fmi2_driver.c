/* A minimal FMI 2.0 Co-Simulation importer in C: loads the FMU's shared library with
 * dlopen (POSIX) or LoadLibrary (Windows), resolves every function, runs the default
 * experiment and an FMU-state serialize -> deserialize -> replay, and prints the results
 * as exact bit patterns, so that the output of two platforms can be compared byte for
 * byte (build/src/platforms/testing.rs does).
 *
 * usage: fmi2_driver LIBRARY GUID INPUT_VR OUTPUT_VR[,OUTPUT_VR...]
 *
 * The experiment is the FMU's default one (trilayer_fmu::interface::DEFAULT_EXPERIMENT),
 * given at compile time by build/src/platforms/driver.rs as -DSTOP_TIME=... -DSTEP_SIZE=...
 * -DSTEPS=... -DTOLERANCE=... -DAMPLITUDE=... -DFREQUENCY=...: the input a square wave,
 * +AMPLITUDE in the first half period, set at each communication point t_k = k * STEP_SIZE
 * and held over the step, as FMPy's simulate_fmu drives it.
 *
 * Exit status: 0 when every call returned fmi2OK and the replays are bit-identical,
 * 1 otherwise (the reason is printed on stderr). */

#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf on mingw-w64 */
#include <inttypes.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
typedef HMODULE library_t;
static library_t open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(library_t lib, const char *name) {
    return (void *)(uintptr_t)GetProcAddress(lib, name);
}
static void close_library(library_t lib) { FreeLibrary(lib); }
static const char *library_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "LoadLibrary error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
typedef void *library_t;
static library_t open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library_t lib, const char *name) { return dlsym(lib, name); }
static void close_library(library_t lib) { dlclose(lib); }
static const char *library_error(void) { return dlerror(); }
#endif

/* --- the FMI 2.0 types this driver needs (fmi2TypesPlatform.h, fmi2FunctionTypes.h) --- */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef char fmi2Byte;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status,
                                   fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real,
                                      fmi2Boolean, fmi2Real);
typedef fmi2Status (*ComponentOnly)(fmi2Component);
typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t,
                              const fmi2Real *);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*FreeFMUstate)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SerializedFMUstateSize)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*SerializeFMUstate)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
typedef fmi2Status (*DeSerializeFMUstate)(fmi2Component, const fmi2Byte *, size_t,
                                          fmi2FMUstate *);
typedef const char *(*GetString)(void);
/* Model Exchange. */
typedef struct {
    fmi2Boolean newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;
typedef fmi2Status (*NewDiscreteStates)(fmi2Component, fmi2EventInfo *);
typedef fmi2Status (*SetTime)(fmi2Component, fmi2Real);
typedef fmi2Status (*SetStates)(fmi2Component, const fmi2Real *, size_t);
typedef fmi2Status (*GetVector)(fmi2Component, fmi2Real *, size_t);
typedef fmi2Status (*CompletedStep)(fmi2Component, fmi2Boolean, fmi2Boolean *, fmi2Boolean *);
typedef fmi2Status (*GetDirectional)(fmi2Component, const fmi2ValueReference *, size_t,
                                     const fmi2ValueReference *, size_t, const fmi2Real *,
                                     fmi2Real *);

/* Every function of FMI 2.0 (common, Co-Simulation, Model Exchange), in the order of fmi2FunctionTypes.h. */
static const char *const FUNCTION_NAMES[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus", "fmi2EnterEventMode",
    "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
    "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
    "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates",
};
#define FUNCTION_COUNT (sizeof FUNCTION_NAMES / sizeof FUNCTION_NAMES[0])

static struct {
    GetString get_version, get_types_platform;
    Instantiate instantiate;
    FreeInstance free_instance;
    SetupExperiment setup_experiment;
    ComponentOnly enter_initialization, exit_initialization, terminate;
    SetReal set_real;
    GetReal get_real;
    DoStep do_step;
    GetFMUstate get_state;
    SetFMUstate set_state;
    FreeFMUstate free_state;
    SerializedFMUstateSize serialized_size;
    SerializeFMUstate serialize;
    DeSerializeFMUstate deserialize;
    NewDiscreteStates new_discrete_states;
    ComponentOnly enter_continuous_time_mode;
    CompletedStep completed_integrator_step;
    SetTime set_time;
    SetStates set_states;
    GetVector get_states, get_derivatives;
    GetDirectional get_directional_derivative;
} fmi;

#if !defined(STOP_TIME) || !defined(STEP_SIZE) || !defined(STEPS) || !defined(TOLERANCE) || \
    !defined(AMPLITUDE) || !defined(FREQUENCY)
#error "compile with the default experiment's -D definitions (build/src/platforms/driver.rs)"
#endif
#define MAX_OUTPUTS 256

static fmi2ValueReference input_vr;
static fmi2ValueReference output_vrs[MAX_OUTPUTS];
static size_t output_count;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String format, ...) {
    char text[1024];
    va_list args;
    (void)env;
    va_start(args, format);
    vsnprintf(text, sizeof text, format, args);
    va_end(args);
    fprintf(stderr, "  [log %s status %d %s] %s\n", instance ? instance : "?", (int)status,
            category ? category : "?", text);
}

static const fmi2CallbackFunctions CALLBACKS = {logger, calloc, free, NULL, NULL};

static void fail(const char *what, fmi2Status status) {
    fprintf(stderr, "fmi2_driver: %s returned status %d\n", what, (int)status);
    exit(1);
}

#define CHECK(call, what)                                                                  \
    do {                                                                                   \
        fmi2Status s_ = (call);                                                            \
        if (s_ != fmi2OK) fail(what, s_);                                                  \
    } while (0)

static uint64_t bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* FNV-1a over the bit patterns of every output at every communication point. */
typedef struct {
    uint64_t hash;
} Digest;
static void digest_add(Digest *d, double x) {
    uint64_t u = bits(x);
    for (int k = 0; k < 8; k++) {
        d->hash ^= (u >> (8 * k)) & 0xff;
        d->hash *= UINT64_C(0x100000001b3);
    }
}

/* The communication point t_k = k * h (as FMPy computes it) and the square wave there. */
static double time_at(int k) { return (double)k * STEP_SIZE; }
static double square_wave(int k) {
    double half_period = 0.5 / FREQUENCY;
    long phase = (long)(time_at(k) / half_period + 1e-9);
    return phase % 2 == 0 ? AMPLITUDE : -AMPLITUDE;
}

static fmi2Component start(const char *name, const char *guid) {
    fmi2Component c = fmi.instantiate(name, fmi2CoSimulation, guid, NULL, &CALLBACKS, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2_driver: fmi2Instantiate returned NULL\n");
        exit(1);
    }
    CHECK(fmi.setup_experiment(c, 1, TOLERANCE, 0.0, 1, STOP_TIME), "fmi2SetupExperiment");
    CHECK(fmi.enter_initialization(c), "fmi2EnterInitializationMode");
    CHECK(fmi.exit_initialization(c), "fmi2ExitInitializationMode");
    return c;
}

/* doSteps k = from .. to-1, hashing the outputs after each; the outputs at the end in y. */
static Digest run(fmi2Component c, int from, int to, double *y) {
    Digest d = {UINT64_C(0xcbf29ce484222325)};
    for (int k = from; k < to; k++) {
        double u = square_wave(k);
        double t = time_at(k);
        CHECK(fmi.set_real(c, &input_vr, 1, &u), "fmi2SetReal");
        CHECK(fmi.do_step(c, t, time_at(k + 1) - t, 1), "fmi2DoStep");
        CHECK(fmi.get_real(c, output_vrs, output_count, y), "fmi2GetReal");
        for (size_t j = 0; j < output_count; j++) digest_add(&d, y[j]);
    }
    return d;
}

static void print_outputs(const char *label, const double *y) {
    for (size_t j = 0; j < output_count; j++)
        printf("%s vr %u = %.17g (0x%016" PRIx64 ")\n", label, output_vrs[j], y[j], bits(y[j]));
}

/* 3. Model Exchange: the driver integrates the state vector with explicit Euler (ME_STEPS
 *    steps of ME_H s at U = AMPLITUDE: far below the stiff limit of ~2 us), hashing the
 *    derivatives at every step; then the outputs and their exact derivatives wrt U. Each
 *    update is a product and a sum in two statements, so no compiler fuses them. */
#define ME_NX 22
#define ME_STEPS 2000
#define ME_H 5e-7
static void model_exchange_pass(const char *guid) {
    fmi2Component c = fmi.instantiate("me", fmi2ModelExchange, guid, NULL, &CALLBACKS, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2_driver: fmi2Instantiate(fmi2ModelExchange) returned NULL\n");
        exit(1);
    }
    CHECK(fmi.setup_experiment(c, 1, TOLERANCE, 0.0, 0, 0.0), "fmi2SetupExperiment");
    CHECK(fmi.enter_initialization(c), "fmi2EnterInitializationMode");
    CHECK(fmi.exit_initialization(c), "fmi2ExitInitializationMode");
    fmi2EventInfo info;
    CHECK(fmi.new_discrete_states(c, &info), "fmi2NewDiscreteStates");
    CHECK(fmi.enter_continuous_time_mode(c), "fmi2EnterContinuousTimeMode");
    double u = AMPLITUDE, x[ME_NX], dx[ME_NX];
    CHECK(fmi.set_real(c, &input_vr, 1, &u), "fmi2SetReal");
    CHECK(fmi.get_states(c, x, ME_NX), "fmi2GetContinuousStates");
    Digest d = {UINT64_C(0xcbf29ce484222325)};
    for (int k = 0; k < ME_STEPS; k++) {
        fmi2Boolean enter = 1, terminate = 1;
        CHECK(fmi.set_time(c, (double)k * ME_H), "fmi2SetTime");
        CHECK(fmi.set_states(c, x, ME_NX), "fmi2SetContinuousStates");
        CHECK(fmi.get_derivatives(c, dx, ME_NX), "fmi2GetDerivatives");
        for (int j = 0; j < ME_NX; j++) {
            digest_add(&d, dx[j]);
            double step = ME_H * dx[j];
            x[j] = x[j] + step;
        }
        CHECK(fmi.completed_integrator_step(c, 1, &enter, &terminate),
              "fmi2CompletedIntegratorStep");
        if (enter || terminate) fail("fmi2CompletedIntegratorStep flags", fmi2Error);
    }
    static double y[MAX_OUTPUTS], dy[MAX_OUTPUTS];
    CHECK(fmi.set_time(c, (double)ME_STEPS * ME_H), "fmi2SetTime");
    CHECK(fmi.set_states(c, x, ME_NX), "fmi2SetContinuousStates");
    CHECK(fmi.get_real(c, output_vrs, output_count, y), "fmi2GetReal");
    for (size_t j = 0; j < output_count; j++) digest_add(&d, y[j]);
    double one = 1.0;
    CHECK(fmi.get_directional_derivative(c, output_vrs, output_count, &input_vr, 1, &one, dy),
          "fmi2GetDirectionalDerivative");
    Digest j = {UINT64_C(0xcbf29ce484222325)};
    for (size_t k = 0; k < output_count; k++) digest_add(&j, dy[k]);
    printf("model exchange: %d Euler steps of %.17g s, %d states, digest %016" PRIx64 "\n",
           ME_STEPS, ME_H, ME_NX, d.hash);
    printf("model exchange: d(outputs)/dU at the end, digest %016" PRIx64 "\n", j.hash);
    print_outputs("me", y);
    CHECK(fmi.terminate(c), "fmi2Terminate");
    fmi.free_instance(c);
}

#define RESOLVE(field, type, name)                                                         \
    do {                                                                                   \
        fmi.field = (type)symbol(lib, name);                                               \
        if (!fmi.field) {                                                                  \
            fprintf(stderr, "fmi2_driver: %s not found\n", name);                          \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: fmi2_driver LIBRARY GUID INPUT_VR OUTPUT_VR[,OUTPUT_VR...]\n");
        return 2;
    }
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY); /* "\n", not "\r\n": the output is compared bytewise */
#endif
    const char *guid = argv[2];
    input_vr = (fmi2ValueReference)strtoul(argv[3], NULL, 10);
    for (char *p = argv[4]; *p && output_count < MAX_OUTPUTS;) {
        char *end;
        output_vrs[output_count++] = (fmi2ValueReference)strtoul(p, &end, 10);
        p = *end == ',' ? end + 1 : end;
        if (end == p && *p) {
            fprintf(stderr, "fmi2_driver: bad output list %s\n", argv[4]);
            return 2;
        }
    }

    library_t lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "fmi2_driver: cannot load %s: %s\n", argv[1], library_error());
        return 1;
    }
    size_t resolved = 0;
    for (size_t k = 0; k < FUNCTION_COUNT; k++) {
        if (symbol(lib, FUNCTION_NAMES[k])) resolved++;
        else fprintf(stderr, "fmi2_driver: %s is not exported\n", FUNCTION_NAMES[k]);
    }
    printf("functions resolved: %zu of %zu\n", resolved, FUNCTION_COUNT);
    if (resolved != FUNCTION_COUNT) return 1;
    RESOLVE(get_version, GetString, "fmi2GetVersion");
    RESOLVE(get_types_platform, GetString, "fmi2GetTypesPlatform");
    RESOLVE(instantiate, Instantiate, "fmi2Instantiate");
    RESOLVE(free_instance, FreeInstance, "fmi2FreeInstance");
    RESOLVE(setup_experiment, SetupExperiment, "fmi2SetupExperiment");
    RESOLVE(enter_initialization, ComponentOnly, "fmi2EnterInitializationMode");
    RESOLVE(exit_initialization, ComponentOnly, "fmi2ExitInitializationMode");
    RESOLVE(terminate, ComponentOnly, "fmi2Terminate");
    RESOLVE(set_real, SetReal, "fmi2SetReal");
    RESOLVE(get_real, GetReal, "fmi2GetReal");
    RESOLVE(do_step, DoStep, "fmi2DoStep");
    RESOLVE(get_state, GetFMUstate, "fmi2GetFMUstate");
    RESOLVE(set_state, SetFMUstate, "fmi2SetFMUstate");
    RESOLVE(free_state, FreeFMUstate, "fmi2FreeFMUstate");
    RESOLVE(serialized_size, SerializedFMUstateSize, "fmi2SerializedFMUstateSize");
    RESOLVE(serialize, SerializeFMUstate, "fmi2SerializeFMUstate");
    RESOLVE(deserialize, DeSerializeFMUstate, "fmi2DeSerializeFMUstate");
    RESOLVE(new_discrete_states, NewDiscreteStates, "fmi2NewDiscreteStates");
    RESOLVE(enter_continuous_time_mode, ComponentOnly, "fmi2EnterContinuousTimeMode");
    RESOLVE(completed_integrator_step, CompletedStep, "fmi2CompletedIntegratorStep");
    RESOLVE(set_time, SetTime, "fmi2SetTime");
    RESOLVE(set_states, SetStates, "fmi2SetContinuousStates");
    RESOLVE(get_states, GetVector, "fmi2GetContinuousStates");
    RESOLVE(get_derivatives, GetVector, "fmi2GetDerivatives");
    RESOLVE(get_directional_derivative, GetDirectional, "fmi2GetDirectionalDerivative");
    printf("fmi2GetVersion: %s, fmi2GetTypesPlatform: %s\n", fmi.get_version(),
           fmi.get_types_platform());

    /* 1. The default experiment, 2000 doSteps. */
    static double y[MAX_OUTPUTS];
    fmi2Component a = start("driver", guid);
    Digest whole = run(a, 0, STEPS, y);
    printf("default experiment: %d steps to t = %.17g, %zu outputs, digest %016" PRIx64 "\n",
           STEPS, time_at(STEPS), output_count, whole.hash);
    print_outputs("t=20", y);
    static double y_whole[MAX_OUTPUTS];
    memcpy(y_whole, y, sizeof y_whole);
    CHECK(fmi.terminate(a), "fmi2Terminate");
    fmi.free_instance(a);

    /* 2. State: run to 10 s, get + serialize the state, run on to 20 s; then deserialize it
     *    into the same instance and into a fresh one and replay 10 -> 20 s in both. */
    const int half = STEPS / 2;
    static double y_on[MAX_OUTPUTS], y_same[MAX_OUTPUTS], y_fresh[MAX_OUTPUTS];
    a = start("driver", guid);
    run(a, 0, half, y);
    fmi2FMUstate state = NULL;
    size_t size = 0;
    CHECK(fmi.get_state(a, &state), "fmi2GetFMUstate");
    CHECK(fmi.serialized_size(a, state, &size), "fmi2SerializedFMUstateSize");
    fmi2Byte *bytes = malloc(size ? size : 1);
    if (!bytes) return 1;
    CHECK(fmi.serialize(a, state, bytes, size), "fmi2SerializeFMUstate");
    CHECK(fmi.free_state(a, &state), "fmi2FreeFMUstate");
    Digest on = run(a, half, STEPS, y_on);

    fmi2FMUstate restored = NULL;
    CHECK(fmi.deserialize(a, bytes, size, &restored), "fmi2DeSerializeFMUstate");
    CHECK(fmi.set_state(a, restored), "fmi2SetFMUstate");
    Digest same = run(a, half, STEPS, y_same);
    CHECK(fmi.free_state(a, &restored), "fmi2FreeFMUstate");

    fmi2Component b = start("fresh", guid);
    CHECK(fmi.deserialize(b, bytes, size, &restored), "fmi2DeSerializeFMUstate");
    CHECK(fmi.set_state(b, restored), "fmi2SetFMUstate");
    Digest fresh = run(b, half, STEPS, y_fresh);
    CHECK(fmi.free_state(b, &restored), "fmi2FreeFMUstate");

    uint64_t state_digest = UINT64_C(0xcbf29ce484222325);
    for (size_t k = 0; k < size; k++) {
        state_digest ^= (unsigned char)bytes[k];
        state_digest *= UINT64_C(0x100000001b3);
    }
    printf("state at t = 10: %zu bytes serialized, digest %016" PRIx64 "\n", size, state_digest);
    printf("run on 10 -> 20 s: digest %016" PRIx64 "\n", on.hash);
    printf("replay in the same instance: digest %016" PRIx64 "\n", same.hash);
    printf("replay in a fresh instance: digest %016" PRIx64 "\n", fresh.hash);
    int identical = on.hash == same.hash && on.hash == fresh.hash && on.hash != 0 &&
                    memcmp(y_on, y_same, output_count * sizeof(double)) == 0 &&
                    memcmp(y_on, y_fresh, output_count * sizeof(double)) == 0;
    /* Taking the state must not disturb the run: at 20 s it ends where the run without it did. */
    identical = identical && memcmp(y_on, y_whole, output_count * sizeof(double)) == 0;
    printf("replays bit-identical to the run on and to the uninterrupted run: %s\n",
           identical ? "yes" : "NO");
    free(bytes);
    model_exchange_pass(guid);
    CHECK(fmi.terminate(a), "fmi2Terminate");
    CHECK(fmi.terminate(b), "fmi2Terminate");
    fmi.free_instance(a);
    fmi.free_instance(b);
    close_library(lib);
    if (!identical) {
        fprintf(stderr, "fmi2_driver: the replay after deserialization differs\n");
        return 1;
    }
    return 0;
}
