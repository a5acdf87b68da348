/* A minimal FMI 3.0 Co-Simulation importer in C, the counterpart of fmi2_driver.c: loads
 * the FMU's shared library with dlopen (POSIX) or LoadLibrary (Windows), resolves every
 * function of fmi3Functions.h, runs the default experiment and an FMU-state serialize ->
 * deserialize -> replay (into a fresh instance that was never initialized), and prints the
 * results as exact bit patterns in the same lines as fmi2_driver, so that its output can
 * be compared with the FMI 2.0 driver's (same experiment lines) and across platforms
 * (byte for byte; build/src/platforms/testing.rs does both).
 *
 * usage: fmi3_driver LIBRARY INSTANTIATION_TOKEN INPUT_VR OUTPUT_VR[,OUTPUT_VR...]
 *
 * Exit status: 0 when every call returned fmi3OK, doStep reported lastSuccessfulTime =
 * t + h and no event, and the replays are bit-identical; 1 otherwise (reason on stderr). */

#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf on mingw-w64 */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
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

/* --- the FMI 3.0 types this driver needs (fmi3PlatformTypes.h, fmi3FunctionTypes.h) --- */
typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef bool fmi3Boolean;
typedef uint8_t fmi3Byte;
typedef const char *fmi3String;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String,
                                       fmi3String);

typedef fmi3Instance (*InstantiateCoSimulation)(fmi3String, fmi3String, fmi3String, fmi3Boolean,
                                                fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                                const fmi3ValueReference *, size_t,
                                                fmi3InstanceEnvironment, fmi3LogMessageCallback,
                                                void *);
typedef void (*FreeInstance)(fmi3Instance);
typedef fmi3Status (*EnterInitializationMode)(fmi3Instance, fmi3Boolean, fmi3Float64,
                                              fmi3Float64, fmi3Boolean, fmi3Float64);
typedef fmi3Status (*InstanceOnly)(fmi3Instance);
typedef fmi3Status (*SetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t,
                                 const fmi3Float64 *, size_t);
typedef fmi3Status (*GetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t,
                                 fmi3Float64 *, size_t);
typedef fmi3Status (*DoStep)(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *,
                             fmi3Boolean *, fmi3Boolean *, fmi3Float64 *);
typedef fmi3Status (*GetFMUState)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*SetFMUState)(fmi3Instance, fmi3FMUState);
typedef fmi3Status (*FreeFMUState)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*SerializedFMUStateSize)(fmi3Instance, fmi3FMUState, size_t *);
typedef fmi3Status (*SerializeFMUState)(fmi3Instance, fmi3FMUState, fmi3Byte *, size_t);
typedef fmi3Status (*DeserializeFMUState)(fmi3Instance, const fmi3Byte *, size_t,
                                          fmi3FMUState *);
typedef const char *(*GetString)(void);
/* Model Exchange. */
typedef fmi3Instance (*InstantiateModelExchange)(fmi3String, fmi3String, fmi3String,
                                                 fmi3Boolean, fmi3Boolean,
                                                 fmi3InstanceEnvironment, fmi3LogMessageCallback);
typedef fmi3Status (*UpdateDiscreteStates)(fmi3Instance, fmi3Boolean *, fmi3Boolean *,
                                           fmi3Boolean *, fmi3Boolean *, fmi3Boolean *,
                                           fmi3Float64 *);
typedef fmi3Status (*SetTime)(fmi3Instance, fmi3Float64);
typedef fmi3Status (*SetStates)(fmi3Instance, const fmi3Float64 *, size_t);
typedef fmi3Status (*GetVector)(fmi3Instance, fmi3Float64 *, size_t);
typedef fmi3Status (*GetCount)(fmi3Instance, size_t *);
typedef fmi3Status (*CompletedStep)(fmi3Instance, fmi3Boolean, fmi3Boolean *, fmi3Boolean *);
typedef fmi3Status (*GetDirectional)(fmi3Instance, const fmi3ValueReference *, size_t,
                                     const fmi3ValueReference *, size_t, const fmi3Float64 *,
                                     size_t, fmi3Float64 *, size_t);

/* Every function of fmi3Functions.h, in the header's order. */
static const char *const FUNCTION_NAMES[] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3EnterEventMode",
    "fmi3Terminate", "fmi3Reset", "fmi3GetFloat32", "fmi3GetFloat64", "fmi3GetInt8",
    "fmi3GetUInt8", "fmi3GetInt16", "fmi3GetUInt16", "fmi3GetInt32", "fmi3GetUInt32",
    "fmi3GetInt64", "fmi3GetUInt64", "fmi3GetBoolean", "fmi3GetString", "fmi3GetBinary",
    "fmi3GetClock", "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt8", "fmi3SetUInt8",
    "fmi3SetInt16", "fmi3SetUInt16", "fmi3SetInt32", "fmi3SetUInt32", "fmi3SetInt64",
    "fmi3SetUInt64", "fmi3SetBoolean", "fmi3SetString", "fmi3SetBinary", "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies", "fmi3GetFMUState",
    "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState", "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative", "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal", "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates", "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep", "fmi3SetTime", "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
    "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode", "fmi3GetOutputDerivatives", "fmi3DoStep",
    "fmi3ActivateModelPartition",
};
#define FUNCTION_COUNT (sizeof FUNCTION_NAMES / sizeof FUNCTION_NAMES[0])

static struct {
    GetString get_version;
    InstantiateCoSimulation instantiate;
    FreeInstance free_instance;
    EnterInitializationMode enter_initialization;
    InstanceOnly exit_initialization, terminate;
    SetFloat64 set_float64;
    GetFloat64 get_float64;
    DoStep do_step;
    GetFMUState get_state;
    SetFMUState set_state;
    FreeFMUState free_state;
    SerializedFMUStateSize serialized_size;
    SerializeFMUState serialize;
    DeserializeFMUState deserialize;
    InstantiateModelExchange instantiate_me;
    UpdateDiscreteStates update_discrete_states;
    InstanceOnly enter_continuous_time_mode;
    CompletedStep completed_integrator_step;
    SetTime set_time;
    SetStates set_states;
    GetVector get_states, get_derivatives;
    GetCount get_state_count;
    GetDirectional get_directional_derivative;
} fmi;

#if !defined(STOP_TIME) || !defined(STEP_SIZE) || !defined(STEPS) || !defined(TOLERANCE) || \
    !defined(AMPLITUDE) || !defined(FREQUENCY)
#error "compile with the default experiment's -D definitions (build/src/platforms/driver.rs)"
#endif
#define MAX_OUTPUTS 256

static fmi3ValueReference input_vr;
static fmi3ValueReference output_vrs[MAX_OUTPUTS];
static size_t output_count;

/* FMI 3.0's logMessage is not variadic: the message comes formatted. */
static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    (void)env;
    fprintf(stderr, "  [log status %d %s] %s\n", (int)status, category ? category : "?",
            message ? message : "?");
}

static void fail(const char *what, fmi3Status status) {
    fprintf(stderr, "fmi3_driver: %s returned status %d\n", what, (int)status);
    exit(1);
}

#define CHECK(call, what)                                                                  \
    do {                                                                                   \
        fmi3Status s_ = (call);                                                            \
        if (s_ != fmi3OK) fail(what, s_);                                                  \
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

/* An instance (resourcePath NULL: the FMU needs none), not yet initialized. */
static fmi3Instance instantiate(const char *name, const char *token) {
    fmi3Instance c = fmi.instantiate(name, token, NULL, false, false, false, false, NULL, 0,
                                     NULL, logger, NULL);
    if (!c) {
        fprintf(stderr, "fmi3_driver: fmi3InstantiateCoSimulation returned NULL\n");
        exit(1);
    }
    return c;
}

static fmi3Instance start(const char *name, const char *token) {
    fmi3Instance c = instantiate(name, token);
    CHECK(fmi.enter_initialization(c, true, TOLERANCE, 0.0, true, STOP_TIME),
          "fmi3EnterInitializationMode");
    CHECK(fmi.exit_initialization(c), "fmi3ExitInitializationMode");
    return c;
}

/* doSteps k = from .. to-1, hashing the outputs after each; the outputs at the end in y. */
static Digest run(fmi3Instance c, int from, int to, double *y) {
    Digest d = {UINT64_C(0xcbf29ce484222325)};
    for (int k = from; k < to; k++) {
        double u = square_wave(k);
        double t = time_at(k);
        double h = time_at(k + 1) - t;
        fmi3Boolean event = true, terminate = true, early = true;
        double last = -1.0;
        CHECK(fmi.set_float64(c, &input_vr, 1, &u, 1), "fmi3SetFloat64");
        CHECK(fmi.do_step(c, t, h, true, &event, &terminate, &early, &last), "fmi3DoStep");
        if (event || terminate || early || bits(last) != bits(t + h)) {
            fprintf(stderr, "fmi3_driver: fmi3DoStep at t = %.17g: event %d, terminate %d, "
                    "early return %d, lastSuccessfulTime %.17g\n", t, event, terminate, early, last);
            exit(1);
        }
        CHECK(fmi.get_float64(c, output_vrs, output_count, y, output_count), "fmi3GetFloat64");
        for (size_t j = 0; j < output_count; j++) digest_add(&d, y[j]);
    }
    return d;
}

static void print_outputs(const char *label, const double *y) {
    for (size_t j = 0; j < output_count; j++)
        printf("%s vr %u = %.17g (0x%016" PRIx64 ")\n", label, output_vrs[j], y[j], bits(y[j]));
}

/* 3. Model Exchange, as the FMI 2.0 driver's (the same lines): the driver integrates the
 *    state vector with explicit Euler, hashing the derivatives at every step; then the
 *    outputs and their exact derivatives wrt U. */
#define ME_NX 22
#define ME_STEPS 2000
#define ME_H 5e-7
static void model_exchange_pass(const char *token) {
    fmi3Instance c = fmi.instantiate_me("me", token, NULL, false, false, NULL, logger);
    if (!c) {
        fprintf(stderr, "fmi3_driver: fmi3InstantiateModelExchange returned NULL\n");
        exit(1);
    }
    CHECK(fmi.enter_initialization(c, true, TOLERANCE, 0.0, false, 0.0),
          "fmi3EnterInitializationMode");
    CHECK(fmi.exit_initialization(c), "fmi3ExitInitializationMode");
    fmi3Boolean update, terminate, nominals, values, defined;
    double next;
    CHECK(fmi.update_discrete_states(c, &update, &terminate, &nominals, &values, &defined, &next),
          "fmi3UpdateDiscreteStates");
    CHECK(fmi.enter_continuous_time_mode(c), "fmi3EnterContinuousTimeMode");
    size_t nx = 0;
    CHECK(fmi.get_state_count(c, &nx), "fmi3GetNumberOfContinuousStates");
    if (nx != ME_NX) fail("fmi3GetNumberOfContinuousStates count", fmi3Error);
    double u = AMPLITUDE, x[ME_NX], dx[ME_NX];
    CHECK(fmi.set_float64(c, &input_vr, 1, &u, 1), "fmi3SetFloat64");
    CHECK(fmi.get_states(c, x, ME_NX), "fmi3GetContinuousStates");
    Digest d = {UINT64_C(0xcbf29ce484222325)};
    for (int k = 0; k < ME_STEPS; k++) {
        fmi3Boolean enter = true, stop = true;
        CHECK(fmi.set_time(c, (double)k * ME_H), "fmi3SetTime");
        CHECK(fmi.set_states(c, x, ME_NX), "fmi3SetContinuousStates");
        CHECK(fmi.get_derivatives(c, dx, ME_NX), "fmi3GetContinuousStateDerivatives");
        for (int j = 0; j < ME_NX; j++) {
            digest_add(&d, dx[j]);
            double step = ME_H * dx[j];
            x[j] = x[j] + step;
        }
        CHECK(fmi.completed_integrator_step(c, true, &enter, &stop),
              "fmi3CompletedIntegratorStep");
        if (enter || stop) fail("fmi3CompletedIntegratorStep flags", fmi3Error);
    }
    static double y[MAX_OUTPUTS], dy[MAX_OUTPUTS];
    CHECK(fmi.set_time(c, (double)ME_STEPS * ME_H), "fmi3SetTime");
    CHECK(fmi.set_states(c, x, ME_NX), "fmi3SetContinuousStates");
    CHECK(fmi.get_float64(c, output_vrs, output_count, y, output_count), "fmi3GetFloat64");
    for (size_t j = 0; j < output_count; j++) digest_add(&d, y[j]);
    double one = 1.0;
    CHECK(fmi.get_directional_derivative(c, output_vrs, output_count, &input_vr, 1, &one, 1, dy,
                                         output_count),
          "fmi3GetDirectionalDerivative");
    Digest j = {UINT64_C(0xcbf29ce484222325)};
    for (size_t k = 0; k < output_count; k++) digest_add(&j, dy[k]);
    printf("model exchange: %d Euler steps of %.17g s, %d states, digest %016" PRIx64 "\n",
           ME_STEPS, ME_H, ME_NX, d.hash);
    printf("model exchange: d(outputs)/dU at the end, digest %016" PRIx64 "\n", j.hash);
    print_outputs("me", y);
    CHECK(fmi.terminate(c), "fmi3Terminate");
    fmi.free_instance(c);
}

#define RESOLVE(field, type, name)                                                         \
    do {                                                                                   \
        fmi.field = (type)symbol(lib, name);                                               \
        if (!fmi.field) {                                                                  \
            fprintf(stderr, "fmi3_driver: %s not found\n", name);                          \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr,
                "usage: fmi3_driver LIBRARY INSTANTIATION_TOKEN INPUT_VR OUTPUT_VR[,...]\n");
        return 2;
    }
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY); /* "\n", not "\r\n": the output is compared bytewise */
#endif
    const char *token = argv[2];
    input_vr = (fmi3ValueReference)strtoul(argv[3], NULL, 10);
    for (char *p = argv[4]; *p && output_count < MAX_OUTPUTS;) {
        char *end;
        output_vrs[output_count++] = (fmi3ValueReference)strtoul(p, &end, 10);
        p = *end == ',' ? end + 1 : end;
        if (end == p && *p) {
            fprintf(stderr, "fmi3_driver: bad output list %s\n", argv[4]);
            return 2;
        }
    }

    library_t lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "fmi3_driver: cannot load %s: %s\n", argv[1], library_error());
        return 1;
    }
    size_t resolved = 0;
    for (size_t k = 0; k < FUNCTION_COUNT; k++) {
        if (symbol(lib, FUNCTION_NAMES[k])) resolved++;
        else fprintf(stderr, "fmi3_driver: %s is not exported\n", FUNCTION_NAMES[k]);
    }
    printf("functions resolved: %zu of %zu\n", resolved, FUNCTION_COUNT);
    if (resolved != FUNCTION_COUNT) return 1;
    RESOLVE(get_version, GetString, "fmi3GetVersion");
    RESOLVE(instantiate, InstantiateCoSimulation, "fmi3InstantiateCoSimulation");
    RESOLVE(free_instance, FreeInstance, "fmi3FreeInstance");
    RESOLVE(enter_initialization, EnterInitializationMode, "fmi3EnterInitializationMode");
    RESOLVE(exit_initialization, InstanceOnly, "fmi3ExitInitializationMode");
    RESOLVE(terminate, InstanceOnly, "fmi3Terminate");
    RESOLVE(set_float64, SetFloat64, "fmi3SetFloat64");
    RESOLVE(get_float64, GetFloat64, "fmi3GetFloat64");
    RESOLVE(do_step, DoStep, "fmi3DoStep");
    RESOLVE(get_state, GetFMUState, "fmi3GetFMUState");
    RESOLVE(set_state, SetFMUState, "fmi3SetFMUState");
    RESOLVE(free_state, FreeFMUState, "fmi3FreeFMUState");
    RESOLVE(serialized_size, SerializedFMUStateSize, "fmi3SerializedFMUStateSize");
    RESOLVE(serialize, SerializeFMUState, "fmi3SerializeFMUState");
    RESOLVE(deserialize, DeserializeFMUState, "fmi3DeserializeFMUState");
    RESOLVE(instantiate_me, InstantiateModelExchange, "fmi3InstantiateModelExchange");
    RESOLVE(update_discrete_states, UpdateDiscreteStates, "fmi3UpdateDiscreteStates");
    RESOLVE(enter_continuous_time_mode, InstanceOnly, "fmi3EnterContinuousTimeMode");
    RESOLVE(completed_integrator_step, CompletedStep, "fmi3CompletedIntegratorStep");
    RESOLVE(set_time, SetTime, "fmi3SetTime");
    RESOLVE(set_states, SetStates, "fmi3SetContinuousStates");
    RESOLVE(get_states, GetVector, "fmi3GetContinuousStates");
    RESOLVE(get_derivatives, GetVector, "fmi3GetContinuousStateDerivatives");
    RESOLVE(get_state_count, GetCount, "fmi3GetNumberOfContinuousStates");
    RESOLVE(get_directional_derivative, GetDirectional, "fmi3GetDirectionalDerivative");
    printf("fmi3GetVersion: %s\n", fmi.get_version());

    /* 1. The default experiment, 2000 doSteps. */
    static double y[MAX_OUTPUTS];
    fmi3Instance a = start("driver", token);
    Digest whole = run(a, 0, STEPS, y);
    printf("default experiment: %d steps to t = %.17g, %zu outputs, digest %016" PRIx64 "\n",
           STEPS, time_at(STEPS), output_count, whole.hash);
    print_outputs("t=20", y);
    static double y_whole[MAX_OUTPUTS];
    memcpy(y_whole, y, sizeof y_whole);
    CHECK(fmi.terminate(a), "fmi3Terminate");
    fmi.free_instance(a);

    /* 2. State: run to 10 s, get + serialize the state, run on to 20 s; then deserialize it
     *    into the same instance and into a fresh one and replay 10 -> 20 s in both. */
    const int half = STEPS / 2;
    static double y_on[MAX_OUTPUTS], y_same[MAX_OUTPUTS], y_fresh[MAX_OUTPUTS];
    a = start("driver", token);
    run(a, 0, half, y);
    fmi3FMUState state = NULL;
    size_t size = 0;
    CHECK(fmi.get_state(a, &state), "fmi3GetFMUState");
    CHECK(fmi.serialized_size(a, state, &size), "fmi3SerializedFMUStateSize");
    fmi3Byte *bytes = malloc(size ? size : 1);
    if (!bytes) return 1;
    CHECK(fmi.serialize(a, state, bytes, size), "fmi3SerializeFMUState");
    CHECK(fmi.free_state(a, &state), "fmi3FreeFMUState");
    Digest on = run(a, half, STEPS, y_on);

    fmi3FMUState restored = NULL;
    CHECK(fmi.deserialize(a, bytes, size, &restored), "fmi3DeserializeFMUState");
    CHECK(fmi.set_state(a, restored), "fmi3SetFMUState");
    Digest same = run(a, half, STEPS, y_same);
    CHECK(fmi.free_state(a, &restored), "fmi3FreeFMUState");

    /* Never initialized: instantiate, deserialize, set the state, step (fmusim's
     * --initial-fmu-state-file). */
    fmi3Instance b = instantiate("fresh", token);
    CHECK(fmi.deserialize(b, bytes, size, &restored), "fmi3DeserializeFMUState");
    CHECK(fmi.set_state(b, restored), "fmi3SetFMUState");
    Digest fresh = run(b, half, STEPS, y_fresh);
    CHECK(fmi.free_state(b, &restored), "fmi3FreeFMUState");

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
    model_exchange_pass(token);
    CHECK(fmi.terminate(a), "fmi3Terminate");
    CHECK(fmi.terminate(b), "fmi3Terminate");
    fmi.free_instance(a);
    fmi.free_instance(b);
    close_library(lib);
    if (!identical) {
        fprintf(stderr, "fmi3_driver: the replay after deserialization differs\n");
        return 1;
    }
    return 0;
}
