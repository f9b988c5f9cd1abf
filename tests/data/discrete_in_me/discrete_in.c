/* A strict FMI 2.0 Model Exchange FMU with discrete inputs: the discrete Real `level`, the Integer `n` and
 * the Boolean `flag` may be set in Initialization and Event Mode only (fmi2SetReal/SetInteger/SetBoolean
 * of them in Continuous-Time Mode return fmi2Error and log why, as the standard's state machine demands);
 * the continuous Real input `u` may be set in any mode. The state x integrates their sum,
 * der(x) = level + n + flag + u, output `rate` is that sum, `x_out` is x. Built by the tests: an input
 * change is an event, and discrete inputs are set only where the standard allows. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_TYPED
#define COSIM_FMU_MODES
#include "fmi2_me_common.h"

enum { LEVEL, U, X, DX, RATE, X_OUT, NREALS };  /* Real value references */
enum { INSTANTIATED, INITIALIZATION, EVENT, CONTINUOUS };
typedef struct { double r[NREALS]; int n, flag, mode; double time; const fmi2CallbackFunctions *cb; } Model;

static double rate(const Model *m) { return m->r[LEVEL] + m->n + m->flag + m->r[U]; }
static fmi2Status refuse(Model *m, const char *what) {
    if (m->cb && m->cb->logger) m->cb->logger(m->cb->componentEnvironment, "discrete_in", fmi2Error, "error",
                                              "%s is a discrete input: set it in Initialization or Event Mode only", what);
    return fmi2Error;
}
static int discrete_mode(const Model *m) { return m->mode == INSTANTIATED || m->mode == INITIALIZATION || m->mode == EVENT; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2ModelExchange) return NULL;
    Model *m = calloc(1, sizeof(Model));
    m->cb = cb;
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { ((Model *)c)->mode = INITIALIZATION; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { ((Model *)c)->mode = EVENT; return fmi2OK; }
fmi2Status fmi2EnterEventMode(fmi2Component c) { ((Model *)c)->mode = EVENT; return fmi2OK; }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { ((Model *)c)->mode = CONTINUOUS; return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    m->r[DX] = m->r[RATE] = rate(m);
    m->r[X_OUT] = m->r[X];
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = m->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == LEVEL && !discrete_mode(m)) return refuse(m, "level");
        if (vr[k] != LEVEL && vr[k] != U) return fmi2Error;
        m->r[vr[k]] = value[k];
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != 0) return fmi2Error; v[k] = ((Model *)c)->n; }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != 0) return fmi2Error;
        if (!discrete_mode(m)) return refuse(m, "n");
        m->n = v[k];
    }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != 0) return fmi2Error; v[k] = ((Model *)c)->flag; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != 0) return fmi2Error;
        if (!discrete_mode(m)) return refuse(m, "flag");
        m->flag = v[k] != 0;
    }
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    memset(info, 0, sizeof(*info));
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    if (nx != 1) return fmi2Error;
    ((Model *)c)->r[X] = x[0];
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    if (nx != 1) return fmi2Error;
    x[0] = ((Model *)c)->r[X];
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    if (nx != 1) return fmi2Error;
    dx[0] = rate(c);
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) { return nz ? fmi2Error : fmi2OK; }
