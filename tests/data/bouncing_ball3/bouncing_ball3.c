/* Bouncing ball as an FMI 3.0 FMU with both interfaces and FMI 3 types: h' = v, v' = -g; when the ball
 * reaches the floor moving down, v := -e v (e a Float32), the Int32 `bounces` counts, the Boolean
 * `rising` tells the direction; after `max_bounces` bounces (Int32, 0 = never) the FMU asks to terminate.
 * Model Exchange: event indicator h, the bounce in fmi3UpdateDiscreteStates. Co-Simulation: each step
 * is integrated exactly (the ballistic arc and its bounce times in closed form), so its bounce times are
 * exact whatever the communication step. Analytic bounce times: t1 = sqrt(2 h0 / g),
 * t(k+1) = t(k) + 2 e^k sqrt(2 h0 / g). Built by the tests with gcc and fmpy's FMI 3 headers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

#define COSIM_HAS_fmi3InstantiateModelExchange
#define COSIM_HAS_fmi3InstantiateCoSimulation
#define COSIM_HAS_fmi3FreeInstance
#define COSIM_HAS_fmi3EnterInitializationMode
#define COSIM_HAS_fmi3ExitInitializationMode
#define COSIM_HAS_fmi3EnterEventMode
#define COSIM_HAS_fmi3Terminate
#define COSIM_HAS_fmi3Reset
#define COSIM_HAS_fmi3SetDebugLogging
#define COSIM_HAS_fmi3GetFloat64
#define COSIM_HAS_fmi3SetFloat64
#define COSIM_HAS_fmi3GetFloat32
#define COSIM_HAS_fmi3SetFloat32
#define COSIM_HAS_fmi3GetInt32
#define COSIM_HAS_fmi3SetInt32
#define COSIM_HAS_fmi3GetBoolean
#define COSIM_HAS_fmi3GetUInt8
#define COSIM_HAS_fmi3SetUInt8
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
#define COSIM_HAS_fmi3EnterStepMode
#define COSIM_HAS_fmi3DoStep
#include "fmi3_common.h"

/* value references: 0 time, Float64 1 h, 2 v, 3 der(v), 4 g, 5 h0; Float32 6 e; Int32 7 bounces,
 * 8 max_bounces; Boolean 9 rising; arrays: Float64 10 state[2] = (h, v), 11 weights[3], 12 weighted = the
 * weights' sum; UInt8 13 codes[2], Int32 14 code_sum */
enum { TIME, H, V, DV, G, H0, E, BOUNCES, MAX_BOUNCES, RISING, STATE, WEIGHTS, WEIGHTED, CODES, CODE_SUM };
typedef struct { double time, h, v, g, h0; float e; int bounces, max_bounces; int terminate; double weights[3];
                 unsigned char codes[2]; } Model;

static fmi3Instance instantiate(void) {
    Model *m = calloc(1, sizeof(Model));
    m->h = 1; m->g = 9.81; m->h0 = 1; m->e = 0.7f;
    return m;
}
fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                          fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    return instantiate();
}
fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                         fmi3Boolean logging, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference required[], size_t nRequired, fmi3InstanceEnvironment env,
                                         fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback update) {
    return eventModeUsed ? NULL : instantiate();  /* no event mode in Co-Simulation: the FMU handles its bounces */
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String categories[]) { return fmi3OK; }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDef, fmi3Float64 tol, fmi3Float64 t0,
                                       fmi3Boolean stopDef, fmi3Float64 t1) {
    ((Model *)c)->time = t0;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { Model *m = c; m->h = m->h0; m->v = 0; return fmi3OK; }
fmi3Status fmi3EnterEventMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Reset(fmi3Instance c) { Model *m = c; memset(m, 0, sizeof(*m)); m->h = 1; m->g = 9.81; m->h0 = 1; m->e = 0.7f; return fmi3OK; }

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 values[], size_t nValues) {
    Model *m = c;
    size_t k = 0;  /* the next value: an array takes as many as it has elements */
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
            case TIME: if (k + 1 > nValues) return fmi3Error; values[k++] = m->time; break;
            case H: if (k + 1 > nValues) return fmi3Error; values[k++] = m->h; break;
            case V: if (k + 1 > nValues) return fmi3Error; values[k++] = m->v; break;
            case DV: if (k + 1 > nValues) return fmi3Error; values[k++] = -m->g; break;
            case G: if (k + 1 > nValues) return fmi3Error; values[k++] = m->g; break;
            case H0: if (k + 1 > nValues) return fmi3Error; values[k++] = m->h0; break;
            case STATE: if (k + 2 > nValues) return fmi3Error; values[k++] = m->h; values[k++] = m->v; break;
            case WEIGHTS:
                if (k + 3 > nValues) return fmi3Error;
                for (int j = 0; j < 3; j++) values[k++] = m->weights[j];
                break;
            case WEIGHTED:
                if (k + 1 > nValues) return fmi3Error;
                values[k++] = m->weights[0] + m->weights[1] + m->weights[2];
                break;
            default: return fmi3Error;
        }
    }
    return k == nValues ? fmi3OK : fmi3Error;
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 values[], size_t nValues) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == G && k + 1 <= nValues) m->g = values[k++];
        else if (vr[i] == H0 && k + 1 <= nValues) m->h0 = values[k++];
        else if (vr[i] == WEIGHTS && k + 3 <= nValues) for (int j = 0; j < 3; j++) m->weights[j] = values[k++];
        else return fmi3Error;
    }
    return k == nValues ? fmi3OK : fmi3Error;
}
fmi3Status fmi3GetUInt8(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3UInt8 values[], size_t nValues) {
    Model *m = c;
    if (n != 1 || vr[0] != CODES || nValues != 2) return fmi3Error;
    values[0] = m->codes[0]; values[1] = m->codes[1];
    return fmi3OK;
}
fmi3Status fmi3SetUInt8(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3UInt8 values[], size_t nValues) {
    Model *m = c;
    if (n != 1 || vr[0] != CODES || nValues != 2) return fmi3Error;
    m->codes[0] = values[0]; m->codes[1] = values[1];
    return fmi3OK;
}
fmi3Status fmi3GetFloat32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float32 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != E) return fmi3Error; values[i] = ((Model *)c)->e; }
    return fmi3OK;
}
fmi3Status fmi3SetFloat32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float32 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != E || !(values[i] >= 0 && values[i] <= 1)) return fmi3Error; ((Model *)c)->e = values[i]; }
    return fmi3OK;
}
fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Int32 values[], size_t nValues) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == BOUNCES) values[i] = m->bounces;
        else if (vr[i] == MAX_BOUNCES) values[i] = m->max_bounces;
        else if (vr[i] == CODE_SUM) values[i] = m->codes[0] + m->codes[1];
        else return fmi3Error;
    }
    return fmi3OK;
}
fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Int32 values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != MAX_BOUNCES || values[i] < 0) return fmi3Error; ((Model *)c)->max_bounces = values[i]; }
    return fmi3OK;
}
fmi3Status fmi3GetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Boolean values[], size_t nValues) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != RISING) return fmi3Error; values[i] = ((Model *)c)->v > 0; }
    return fmi3OK;
}

/* the bounce, shared by both interfaces */
static int bounce(Model *m) {
    m->h = 0;
    m->v = -m->e * m->v;
    m->bounces += 1;
    return m->max_bounces > 0 && m->bounces >= m->max_bounces;
}

/* Model Exchange */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *update, fmi3Boolean *terminate, fmi3Boolean *nominals,
                                    fmi3Boolean *values, fmi3Boolean *nextDefined, fmi3Float64 *next) {
    Model *m = c;
    *update = fmi3False; *terminate = fmi3False; *nominals = fmi3False; *values = fmi3False;
    *nextDefined = fmi3False; *next = 0;
    if (m->h <= 0 && m->v < 0) {
        *terminate = bounce(m);
        *values = fmi3True;
    }
    return fmi3OK;
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetPrior, fmi3Boolean *enterEvent, fmi3Boolean *terminate) {
    *enterEvent = fmi3False; *terminate = fmi3False;
    return fmi3OK;
}
fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t) { ((Model *)c)->time = t; return fmi3OK; }
fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx) {
    Model *m = c;
    if (nx != 2) return fmi3Error;
    m->h = x[0]; m->v = x[1];
    return fmi3OK;
}
fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    Model *m = c;
    if (nx != 2) return fmi3Error;
    x[0] = m->h; x[1] = m->v;
    return fmi3OK;
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t nx) {
    Model *m = c;
    if (nx != 2) return fmi3Error;
    dx[0] = m->v; dx[1] = -m->g;
    return fmi3OK;
}
fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t nz) {
    if (nz != 1) return fmi3Error;
    z[0] = ((Model *)c)->h;
    return fmi3OK;
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    for (size_t i = 0; i < nx; i++) x[i] = 1;
    return fmi3OK;
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) { *n = 1; return fmi3OK; }
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) { *n = 2; return fmi3OK; }

/* Co-Simulation: the arc h + v s - g s^2 / 2 in closed form, bouncing inside the step */
fmi3Status fmi3EnterStepMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 step, fmi3Boolean noSetPrior, fmi3Boolean *eventNeeded,
                      fmi3Boolean *terminate, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    Model *m = c;
    double left = step, now = t;
    *eventNeeded = fmi3False; *terminate = fmi3False; *earlyReturn = fmi3False;
    for (int guard = 0; guard < 1000 && left > 0; guard++) {
        double hit = (m->v + sqrt(m->v * m->v + 2 * m->g * m->h)) / m->g;  /* time to the floor */
        if (m->h <= 0 && m->v <= 0) hit = 0;
        if (hit > left || (m->v == 0 && m->h == 0)) {
            m->h += m->v * left - 0.5 * m->g * left * left;
            m->v -= m->g * left;
            if (m->h < 0) m->h = 0;
            now += left;
            left = 0;
            break;
        }
        m->v -= m->g * hit;
        now += hit;
        left -= hit;
        if (bounce(m)) { *terminate = fmi3True; break; }
    }
    m->time = now;
    *lastSuccessfulTime = now;
    return fmi3OK;
}
