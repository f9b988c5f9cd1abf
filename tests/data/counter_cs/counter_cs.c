/* A whole-second counter as an FMI 2.0 Co-Simulation FMU: the Integer output `count` and the discrete Real
 * output `level` are the whole seconds passed (floor(t)), the Boolean `odd` says whether count is odd, the
 * continuous Real `clock` is the time itself. Once count reaches `stop_at` (0: never) the FMU asks to
 * terminate: fmi2DoStep ends the step at that whole second and returns fmi2Discard with fmi2Terminated set
 * and fmi2LastSuccessfulTime there. Built by the tests: a discrete output must hold between communication
 * points (never be interpolated), and every sample up to a terminate request must be kept. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_TYPED
#define COSIM_FMU_STATUS
#define COSIM_FMU_CS_ONLY
#include "fmi2_me_common.h"

enum { LEVEL, CLOCK, NREALS };        /* Real value references */
enum { COUNT, STOP_AT, NINTS };       /* Integer value references */
typedef struct { double time; int count, stop_at, terminated; } Model;

static void advance(Model *m, double t) { m->time = t; m->count = (int)floor(t + 1e-9); }
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    return calloc(1, sizeof(Model));
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    advance(c, t0);
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == LEVEL) value[k] = m->count;
        else if (vr[k] == CLOCK) value[k] = m->time;
        else return fmi2Error;
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == COUNT) v[k] = m->count;
        else if (vr[k] == STOP_AT) v[k] = m->stop_at;
        else return fmi2Error;
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != STOP_AT || v[k] < 0) return fmi2Error; ((Model *)c)->stop_at = v[k]; }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != 0) return fmi2Error; v[k] = ((Model *)c)->count % 2 == 1; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = c;
    if (m->terminated) return fmi2Error;
    if (m->stop_at > 0 && t + h >= m->stop_at - 1e-9) {
        advance(m, m->stop_at);
        m->terminated = 1;
        return fmi2Discard;
    }
    advance(m, t + h);
    return fmi2OK;
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s != fmi2LastSuccessfulTime) return fmi2Error;
    *v = ((Model *)c)->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    if (s != fmi2Terminated) return fmi2Error;
    *v = ((Model *)c)->terminated;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { return fmi2Error; }
