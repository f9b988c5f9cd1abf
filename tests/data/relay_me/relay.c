/* A relay with hysteresis as an FMI 2.0 Model Exchange FMU with every FMI 2 variable type, switched by
 * an input the mechanism drives: `on` becomes true when the input u rises above `upper` and false when it
 * falls below `lower` (two event indicators, u - upper while off, u - lower while on); `force` = `gain` *
 * on (`mode` normal) or * (1 - on) (`mode` inverted); `switches` counts the switchings; `label_length`
 * is the length of the String parameter `label` (to show it arrived). u, upper, lower are in mm through
 * the declared type Position. Built by the tests to exercise typed variables, declared-type units and
 * state events that depend on inputs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_TYPED
#include "fmi2_me_common.h"

/* Real value references */
enum { U, UPPER, LOWER, FORCE, NREALS };
/* Integer: GAIN 0, SWITCHES 1, LABEL_LENGTH 2, MODE (Enumeration) 3; Boolean: ON 0, ENABLED 1; String: LABEL 0 */
enum { GAIN, SWITCHES, LABEL_LENGTH, MODE, NINTS };
enum { ON, ENABLED, NBOOLS };
typedef struct { double r[NREALS]; int i[NINTS]; int b[NBOOLS]; char label[256]; double time; } Model;

static void outputs(Model *m) {
    int active = m->b[ENABLED] && (m->i[MODE] == 1 ? m->b[ON] : !m->b[ON]);
    m->r[FORCE] = m->i[GAIN] * (double)active;
    m->i[LABEL_LENGTH] = (int)strlen(m->label);
}
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2ModelExchange) return NULL;
    Model *m = calloc(1, sizeof(Model));
    m->r[UPPER] = 210; m->r[LOWER] = 190; m->i[GAIN] = 100; m->i[MODE] = 1; m->b[ENABLED] = 1;
    strcpy(m->label, "relay");
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    m->b[ON] = m->r[U] > m->r[UPPER];
    outputs(m);
    return fmi2OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    outputs(m);
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = m->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS || vr[k] == FORCE) return fmi2Error; m->r[vr[k]] = value[k]; }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c;
    outputs(m);
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NINTS) return fmi2Error; v[k] = m->i[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != GAIN && vr[k] != MODE) return fmi2Error;
        if (vr[k] == MODE && (v[k] < 1 || v[k] > 2)) return fmi2Error;
        m->i[vr[k]] = v[k];
    }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NBOOLS) return fmi2Error; v[k] = m->b[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] != ENABLED) return fmi2Error; m->b[ENABLED] = v[k] != 0; }
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] != 0) return fmi2Error; v[k] = m->label; }
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != 0 || v[k] == NULL || strlen(v[k]) >= sizeof(m->label)) return fmi2Error;
        strcpy(m->label, v[k]);
    }
    return fmi2OK;
}
/* Model Exchange: no continuous states */
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Model *m = c;
    memset(info, 0, sizeof(*info));
    int on = m->b[ON];
    if (!on && m->r[U] > m->r[UPPER]) on = 1;
    else if (on && m->r[U] < m->r[LOWER]) on = 0;
    if (on != m->b[ON]) { m->b[ON] = on; m->i[SWITCHES] += 1; }
    outputs(m);
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) { return nx ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) { return nx ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    Model *m = c;
    if (nz != 2) return fmi2Error;
    /* the crossing that switches the relay from its present state, the other held away from zero */
    z[0] = m->b[ON] ? 1.0 : m->r[U] - m->r[UPPER];
    z[1] = m->b[ON] ? m->r[U] - m->r[LOWER] : 1.0;
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) { return nx ? fmi2Error : fmi2OK; }
