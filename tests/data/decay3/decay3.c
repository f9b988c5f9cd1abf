/* Three decays in one array state as an FMI 3.0 Model Exchange FMU: the continuous state is the Float64
 * array x[3], der(x[i]) = -rates[i] x[i], x(0) = x0 (arrays of 3 parameters each), so x[i](t) =
 * x0[i] exp(-rates[i] t); the output `total` is x[1] + x[2] + x[3], `clock` is the FMU's own time. The
 * Int64 `big` and UInt64 `ubig` parameters come back as their remainders modulo 1000003 (Int32 outputs),
 * to show that values beyond 2^53 arrive exactly. Built by the tests: states are counted by their
 * dimensions (3 states, one variable); the default experiment starts at 0.5 s. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

#define COSIM_HAS_fmi3InstantiateModelExchange
#define COSIM_HAS_fmi3FreeInstance
#define COSIM_HAS_fmi3EnterInitializationMode
#define COSIM_HAS_fmi3ExitInitializationMode
#define COSIM_HAS_fmi3EnterEventMode
#define COSIM_HAS_fmi3Terminate
#define COSIM_HAS_fmi3Reset
#define COSIM_HAS_fmi3SetDebugLogging
#define COSIM_HAS_fmi3GetFloat64
#define COSIM_HAS_fmi3SetFloat64
#define COSIM_HAS_fmi3GetInt64
#define COSIM_HAS_fmi3SetInt64
#define COSIM_HAS_fmi3GetUInt64
#define COSIM_HAS_fmi3SetUInt64
#define COSIM_HAS_fmi3GetInt32
#define COSIM_HAS_fmi3UpdateDiscreteStates
#define COSIM_HAS_fmi3EnterContinuousTimeMode
#define COSIM_HAS_fmi3CompletedIntegratorStep
#define COSIM_HAS_fmi3SetTime
#define COSIM_HAS_fmi3SetContinuousStates
#define COSIM_HAS_fmi3GetContinuousStateDerivatives
#define COSIM_HAS_fmi3GetEventIndicators
#define COSIM_HAS_fmi3GetContinuousStates
#define COSIM_HAS_fmi3GetNominalsOfContinuousStates
#define COSIM_HAS_fmi3GetNumberOfEventIndicators
#define COSIM_HAS_fmi3GetNumberOfContinuousStates
#include "fmi3_common.h"

/* value references: 0 time, 1 x[3], 2 der(x)[3], 3 rates[3], 4 x0[3], 5 total, 6 big (Int64), 7 ubig
 * (UInt64), 8 big_mod, 9 ubig_mod (Int32), 10 clock */
enum { TIME, X, DX, RATES, X0, TOTAL, BIG, UBIG, BIG_MOD, UBIG_MOD, CLOCK };
typedef struct { double time, x[3], rates[3], x0[3]; long long big; unsigned long long ubig; } Model;

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                          fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    Model *m = calloc(1, sizeof(Model));
    for (int i = 0; i < 3; i++) { m->rates[i] = i + 1; m->x0[i] = 1; }
    return m;
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String categories[]) { return fmi3OK; }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDef, fmi3Float64 tol, fmi3Float64 t0,
                                       fmi3Boolean stopDef, fmi3Float64 t1) {
    ((Model *)c)->time = t0;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Model *m = c;
    for (int i = 0; i < 3; i++) m->x[i] = m->x0[i];
    return fmi3OK;
}
fmi3Status fmi3EnterEventMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Reset(fmi3Instance c) { return fmi3Error; }
static int put(fmi3Float64 values[], size_t *k, size_t nValues, const double *from, int count) {
    if (*k + count > nValues) return 0;
    for (int j = 0; j < count; j++) values[(*k)++] = from[j];
    return 1;
}
fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 values[], size_t nValues) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        double dx[3] = { -m->rates[0] * m->x[0], -m->rates[1] * m->x[1], -m->rates[2] * m->x[2] };
        double total = m->x[0] + m->x[1] + m->x[2];
        int ok;
        switch (vr[i]) {
            case TIME: ok = put(values, &k, nValues, &m->time, 1); break;
            case X: ok = put(values, &k, nValues, m->x, 3); break;
            case DX: ok = put(values, &k, nValues, dx, 3); break;
            case RATES: ok = put(values, &k, nValues, m->rates, 3); break;
            case X0: ok = put(values, &k, nValues, m->x0, 3); break;
            case TOTAL: ok = put(values, &k, nValues, &total, 1); break;
            case CLOCK: ok = put(values, &k, nValues, &m->time, 1); break;
            default: ok = 0;
        }
        if (!ok) return fmi3Error;
    }
    return k == nValues ? fmi3OK : fmi3Error;
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 values[], size_t nValues) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        double *to = vr[i] == RATES ? m->rates : vr[i] == X0 ? m->x0 : NULL;
        if (to == NULL || k + 3 > nValues) return fmi3Error;
        for (int j = 0; j < 3; j++) to[j] = values[k++];
    }
    return k == nValues ? fmi3OK : fmi3Error;
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *update, fmi3Boolean *terminate, fmi3Boolean *nominals,
                                    fmi3Boolean *values, fmi3Boolean *nextDefined, fmi3Float64 *next) {
    *update = fmi3False; *terminate = fmi3False; *nominals = fmi3False; *values = fmi3False;
    *nextDefined = fmi3False; *next = 0;
    return fmi3OK;
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetPrior, fmi3Boolean *enterEvent, fmi3Boolean *terminate) {
    *enterEvent = fmi3False; *terminate = fmi3False;
    return fmi3OK;
}
fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t) { ((Model *)c)->time = t; return fmi3OK; }
fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx) {
    if (nx != 3) return fmi3Error;
    memcpy(((Model *)c)->x, x, 3 * sizeof(double));
    return fmi3OK;
}
fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    if (nx != 3) return fmi3Error;
    memcpy(x, ((Model *)c)->x, 3 * sizeof(double));
    return fmi3OK;
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t nx) {
    Model *m = c;
    if (nx != 3) return fmi3Error;
    for (int i = 0; i < 3; i++) dx[i] = -m->rates[i] * m->x[i];
    return fmi3OK;
}
fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t nz) { return nz ? fmi3Error : fmi3OK; }
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    for (size_t i = 0; i < nx; i++) x[i] = 1;
    return fmi3OK;
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) { *n = 0; return fmi3OK; }
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) { *n = 3; return fmi3OK; }
fmi3Status fmi3GetInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Int64 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != BIG) return fmi3Error; values[i] = ((Model *)c)->big; }
    return fmi3OK;
}
fmi3Status fmi3SetInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Int64 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != BIG) return fmi3Error; ((Model *)c)->big = values[i]; }
    return fmi3OK;
}
fmi3Status fmi3GetUInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3UInt64 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != UBIG) return fmi3Error; values[i] = ((Model *)c)->ubig; }
    return fmi3OK;
}
fmi3Status fmi3SetUInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != UBIG) return fmi3Error; ((Model *)c)->ubig = values[i]; }
    return fmi3OK;
}
fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Int32 values[], size_t nValues) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == BIG_MOD) values[i] = (fmi3Int32)(m->big % 1000003);
        else if (vr[i] == UBIG_MOD) values[i] = (fmi3Int32)(m->ubig % 1000003u);
        else return fmi3Error;
    }
    return fmi3OK;
}
