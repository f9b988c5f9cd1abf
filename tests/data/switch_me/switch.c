/* A hysteresis switch with a first-order lag as an FMI 2.0 Model Exchange FMU: the Boolean `open` becomes
 * true when the input u rises above `upper` and false when it falls below `lower` (two event indicators,
 * u - upper while closed, u - lower while open); the continuous state y follows it with the lag
 * der(y) = (open - y) / tau, so while the switch is closed y sits at 0 and nothing in the FMU's states
 * moves: only the input says that an event is coming. `openings` counts the openings, `first_open` is
 * the time of the first (-1 before it). Built by the tests to show that no crossing of a
 * mechanism-driven input is lost, however long the solver's steps would be. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_TYPED
#include "fmi2_me_common.h"

enum { U, UPPER, LOWER, TAU, Y, DY, FIRST_OPEN, NREALS };  /* Real value references */
typedef struct { double r[NREALS]; int open, openings; double time; } Model;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2ModelExchange) return NULL;
    Model *m = calloc(1, sizeof(Model));
    m->r[UPPER] = 0.3; m->r[LOWER] = 0.25; m->r[TAU] = 0.01; m->r[FIRST_OPEN] = -1;
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    m->open = m->r[U] > m->r[UPPER];
    return fmi2OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    m->r[DY] = (m->open - m->r[Y]) / m->r[TAU];
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = m->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= NREALS || vr[k] == DY || vr[k] == FIRST_OPEN) return fmi2Error;
        m->r[vr[k]] = value[k];
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != 0) return fmi2Error; v[k] = ((Model *)c)->openings; }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != 0) return fmi2Error; v[k] = ((Model *)c)->open; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Model *m = c;
    memset(info, 0, sizeof(*info));
    int open = m->open;
    if (!open && m->r[U] > m->r[UPPER]) open = 1;
    else if (open && m->r[U] < m->r[LOWER]) open = 0;
    if (open && !m->open) {
        m->openings += 1;
        if (m->r[FIRST_OPEN] < 0) m->r[FIRST_OPEN] = m->time;
    }
    m->open = open;
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    if (nx != 1) return fmi2Error;
    ((Model *)c)->r[Y] = x[0];
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    if (nx != 1) return fmi2Error;
    x[0] = ((Model *)c)->r[Y];
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    Model *m = c;
    if (nx != 1) return fmi2Error;
    dx[0] = (m->open - m->r[Y]) / m->r[TAU];
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    Model *m = c;
    if (nz != 2) return fmi2Error;
    z[0] = m->open ? 1.0 : m->r[U] - m->r[UPPER];
    z[1] = m->open ? m->r[U] - m->r[LOWER] : 1.0;
    return fmi2OK;
}
