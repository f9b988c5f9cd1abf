/* Bouncing ball as a minimal FMI 2.0 FMU with both interfaces: h' = v, v' = -g; when the ball reaches the
 * floor moving down, v := -e v. Model Exchange: the event indicator is h, the bounce happens in
 * fmi2NewDiscreteStates. Co-Simulation: each step is integrated exactly (the ballistic arc and its bounce
 * times in closed form); after `max_bounces` bounces (0: never) fmi2DoStep returns fmi2Discard with
 * fmi2Terminated set. Analytic bounce times: t1 = sqrt(2 h0 / g), t(k+1) = t(k) + 2 e^k sqrt(2 h0 / g).
 * Built by the tests (gcc + fmpy's FMI 2 headers) to exercise cosim's event loop and CS terminate. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_STATUS
#include "fmi2_me_common.h"

/* value references; BOUNCES counts the bounces (a Real output); FAULT (1 crash, 2 hang) after FAULT_TIME
 * is a misbehaving FMU for the tests of cosim's process isolation */
enum { H, V, G, E, H0, BOUNCES, FAULT, FAULT_TIME, MAX_BOUNCES, NVARS };
typedef struct { double v[NVARS]; double time; int terminated; } Model;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Model *m = calloc(1, sizeof(Model));
    double start[NVARS] = {1, 0, 9.81, 0.7, 1, 0, 0, 0, 0};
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
/* the bounce, shared by both interfaces; true when the FMU should terminate */
static int bounce(Model *m) {
    m->v[H] = 0;
    m->v[V] = -m->v[E] * m->v[V];
    m->v[BOUNCES] += 1;
    return m->v[MAX_BOUNCES] > 0 && m->v[BOUNCES] >= m->v[MAX_BOUNCES];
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
        info->terminateSimulation = bounce(m);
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
/* Co-Simulation: the arc h + v s - g s^2 / 2 in closed form, bouncing inside the step */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real step, fmi2Boolean noSetPrior) {
    Model *m = c;
    double left = step, now = t;
    if (m->terminated) return fmi2Error;
    for (int guard = 0; guard < 1000 && left > 0; guard++) {
        double hit = (m->v[V] + sqrt(m->v[V] * m->v[V] + 2 * m->v[G] * m->v[H])) / m->v[G];
        if (m->v[H] <= 0 && m->v[V] <= 0) hit = 0;
        if (hit > left) {
            m->v[H] += m->v[V] * left - 0.5 * m->v[G] * left * left;
            m->v[V] -= m->v[G] * left;
            if (m->v[H] < 0) m->v[H] = 0;
            now += left;
            break;
        }
        m->v[V] -= m->v[G] * hit;
        now += hit;
        left -= hit;
        if (bounce(m)) { m->terminated = 1; break; }
    }
    m->time = now;
    return m->terminated ? fmi2Discard : fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2Error; }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[],
                                       const fmi2Real value[]) { return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[],
                                        fmi2Real value[]) { return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s != fmi2LastSuccessfulTime) return fmi2Error;
    *v = ((Model *)c)->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    if (s != fmi2Terminated) return fmi2Error;
    *v = ((Model *)c)->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { return fmi2Error; }
