/* An FMI 2.0 Model Exchange FMU for algebraic loops: input u, outputs y = k u + b (direct feed-through
 * of u) and z = x (no feed-through: a state), x' = u. Wired to itself or to another instance, y makes an
 * algebraic loop and z does not. Built by the tests to exercise cosim's loop detection and solution. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "fmi2_me_common.h"

enum { U, Y, Z, K, B, X, DX, NVARS };
typedef struct { double v[NVARS]; double time; } Model;

static void outputs(Model *m) { m->v[Y] = m->v[K] * m->v[U] + m->v[B]; m->v[Z] = m->v[X]; m->v[DX] = m->v[U]; }
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2ModelExchange) return NULL;
    Model *m = calloc(1, sizeof(Model));
    m->v[K] = 0.5; m->v[B] = 1; m->v[X] = 1;
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { outputs(c); return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    outputs(m);
    for (size_t i = 0; i < n; i++) { if (vr[i] >= NVARS) return fmi2Error; value[i] = m->v[vr[i]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != U && vr[i] != K && vr[i] != B && vr[i] != X) return fmi2Error;
        if (!isfinite(value[i])) return fmi2Error;
        m->v[vr[i]] = value[i];
    }
    return fmi2OK;
}
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) { memset(info, 0, sizeof(*info)); return fmi2OK; }
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    if (nx != 1) return fmi2Error;
    ((Model *)c)->v[X] = x[0];
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    if (nx != 1) return fmi2Error;
    x[0] = ((Model *)c)->v[X];
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    if (nx != 1) return fmi2Error;
    dx[0] = ((Model *)c)->v[U];
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) { return nz ? fmi2Error : fmi2OK; }
