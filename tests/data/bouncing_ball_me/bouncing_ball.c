/* Bouncing ball as a minimal FMI 2.0 Model Exchange FMU with a state event: h' = v, v' = -g; the event
 * indicator is h; when the ball reaches the floor moving down, v := -e v. Analytic bounce times:
 * t1 = sqrt(2 h0 / g), t(k+1) = t(k) + 2 e^k sqrt(2 h0 / g). Built by the tests (gcc + fmpy's FMI 2
 * headers) to exercise cosim's Model Exchange event loop. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "fmi2_me_common.h"

/* value references; BOUNCES counts the bounces (a Real output); FAULT (1 crash, 2 hang) after FAULT_TIME
 * is a misbehaving FMU for the tests of cosim's process isolation */
enum { H, V, G, E, H0, BOUNCES, FAULT, FAULT_TIME, NVARS };
typedef struct { double v[NVARS]; double time; int mode; } Model;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2ModelExchange) return NULL;
    Model *m = calloc(1, sizeof(Model));
    double start[NVARS] = {1, 0, 9.81, 0.7, 1, 0, 0, 0};
    memcpy(m->v, start, sizeof(start));
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { Model *m = c; m->v[H] = m->v[H0]; m->v[V] = 0; return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == NVARS) { value[i] = -m->v[G]; continue; }  /* der(der(h)) */
        if (vr[i] > NVARS) return fmi2Error;
        value[i] = m->v[vr[i]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) { if (vr[i] >= NVARS || vr[i] == BOUNCES) return fmi2Error; m->v[vr[i]] = value[i]; }
    return fmi2OK;
}
/* Model Exchange */
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Model *m = c;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0;
    if (m->v[H] <= 0 && m->v[V] < 0) {  /* the ball hit the floor moving down: it bounces */
        m->v[H] = 0;
        m->v[V] = -m->v[E] * m->v[V];
        m->v[BOUNCES] += 1;
        info->valuesOfContinuousStatesChanged = fmi2True;
    }
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    Model *m = c;
    if (nx != 2) return fmi2Error;
    m->v[H] = x[0]; m->v[V] = x[1];
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    Model *m = c;
    if (nx != 2) return fmi2Error;
    if (m->v[FAULT] > 0 && m->time > m->v[FAULT_TIME]) {
        if (m->v[FAULT] == 1) { volatile int *null = NULL; *null = 1; }  /* a segmentation fault */
        for (;;) {}                                                      /* a call that never returns */
    }
    dx[0] = m->v[V]; dx[1] = -m->v[G];
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    if (nz != 1) return fmi2Error;
    z[0] = ((Model *)c)->v[H];
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    Model *m = c;
    if (nx != 2) return fmi2Error;
    x[0] = m->v[H]; x[1] = m->v[V];
    return fmi2OK;
}
