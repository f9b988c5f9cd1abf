/* The calling sequence of an FMI 3.0 Co-Simulation FMU, logged, and parameters it clamps (issue 34):
 * fmi3EnterInitializationMode clamps the Float32 f to at most 1, the Int64 big to at most 2^62 and each
 * element of the Float64 array w[2] to at most 1. Outputs: y = p, f_out = f, big_mod = big mod 1000003, and
 * the Int32 `calls`, one digit each time the kind of call changes (1 instantiate, 3 set a value, 4 enter
 * initialisation mode, 5 exit it, 6 step), at most 9 digits: simulate_fmu's order gives 13456.
 * Built by the tests (tests/test_fmi_start_values.py). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

#define COSIM_HAS_fmi3InstantiateCoSimulation
#define COSIM_HAS_fmi3FreeInstance
#define COSIM_HAS_fmi3EnterInitializationMode
#define COSIM_HAS_fmi3ExitInitializationMode
#define COSIM_HAS_fmi3Terminate
#define COSIM_HAS_fmi3SetDebugLogging
#define COSIM_HAS_fmi3GetFloat64
#define COSIM_HAS_fmi3SetFloat64
#define COSIM_HAS_fmi3GetFloat32
#define COSIM_HAS_fmi3SetFloat32
#define COSIM_HAS_fmi3GetInt64
#define COSIM_HAS_fmi3SetInt64
#define COSIM_HAS_fmi3GetInt32
#define COSIM_HAS_fmi3EnterStepMode
#define COSIM_HAS_fmi3DoStep
#include "fmi3_common.h"

enum { TIME, P, Y, F, BIG, BIG_MOD, CALLS, W, F_OUT };
#define BIG_MAX 4611686018427387904LL  /* 2^62 */
typedef struct { double time, p, w[2]; float f; long long big; int calls, last, digits; } Model;

static void log_call(Model *m, int code) {
    if (code == m->last || m->digits >= 9) return;
    m->calls = 10 * m->calls + code;
    m->last = code;
    m->digits++;
}
fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                         fmi3Boolean logging, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference required[], size_t nRequired, fmi3InstanceEnvironment env,
                                         fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback update) {
    if (eventModeUsed) return NULL;
    Model *m = calloc(1, sizeof(Model));
    if (m == NULL) return NULL;
    m->f = 0.5f;
    log_call(m, 1);
    return m;
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String categories[]) { return fmi3OK; }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDef, fmi3Float64 tol, fmi3Float64 t0,
                                       fmi3Boolean stopDef, fmi3Float64 t1) {
    Model *m = c;
    m->time = t0;
    if (m->f > 1.0f) m->f = 1.0f;
    if (m->big > BIG_MAX) m->big = BIG_MAX;
    for (int j = 0; j < 2; j++) if (m->w[j] > 1.0) m->w[j] = 1.0;
    log_call(m, 4);
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { log_call(c, 5); return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3EnterStepMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 values[], size_t nValues) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == W) {
            if (k + 2 > nValues) return fmi3Error;
            values[k++] = m->w[0]; values[k++] = m->w[1];
            continue;
        }
        if (k + 1 > nValues) return fmi3Error;
        if (vr[i] == TIME) values[k++] = m->time;
        else if (vr[i] == P || vr[i] == Y) values[k++] = m->p;
        else return fmi3Error;
    }
    return k == nValues ? fmi3OK : fmi3Error;
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 values[], size_t nValues) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == P && k + 1 <= nValues) m->p = values[k++];
        else if (vr[i] == W && k + 2 <= nValues) { m->w[0] = values[k++]; m->w[1] = values[k++]; }
        else return fmi3Error;
    }
    if (n) log_call(m, 3);
    return k == nValues ? fmi3OK : fmi3Error;
}
fmi3Status fmi3GetFloat32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float32 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != F && vr[i] != F_OUT) return fmi3Error; values[i] = ((Model *)c)->f; }
    return fmi3OK;
}
fmi3Status fmi3SetFloat32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float32 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != F) return fmi3Error; ((Model *)c)->f = values[i]; }
    if (n) log_call(c, 3);
    return fmi3OK;
}
fmi3Status fmi3GetInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Int64 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != BIG) return fmi3Error; values[i] = ((Model *)c)->big; }
    return fmi3OK;
}
fmi3Status fmi3SetInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Int64 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != BIG) return fmi3Error; ((Model *)c)->big = values[i]; }
    if (n) log_call(c, 3);
    return fmi3OK;
}
fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Int32 values[], size_t nValues) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == CALLS) values[i] = m->calls;
        else if (vr[i] == BIG_MOD) values[i] = (fmi3Int32)(m->big % 1000003);
        else return fmi3Error;
    }
    return fmi3OK;
}
fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 step, fmi3Boolean noSetPrior, fmi3Boolean *eventNeeded,
                      fmi3Boolean *terminate, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    Model *m = c;
    *eventNeeded = fmi3False; *terminate = fmi3False; *earlyReturn = fmi3False;
    m->time = t + step;
    *lastSuccessfulTime = m->time;
    log_call(m, 6);
    return fmi3OK;
}
