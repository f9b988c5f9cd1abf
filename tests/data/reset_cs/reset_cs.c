/* An FMU that resets what was set before fmi2SetupExperiment, as the 20-sim FMUs of libcosim's crane
 * demo do (issue 34): fmi2SetupExperiment puts the parameters mt0_init (0), gain (1), n (1) and tag ("")
 * and the start value of the state x (0) back to their defaults, so a value set before it is lost;
 * fmi2EnterInitializationMode clamps gain to at most 10, n to at most 5 and cuts tag to 3 characters
 * (an FMU that clamps what it is given). Outputs: limit = mt0_init, y = gain u (feed-through), x with
 * x' = gain (exact over a step: x(t) = x0 + gain t), n_out = n, and the Integer `calls`, a log of the
 * calling sequence: one digit each time the kind of call changes (1 instantiate, 2 setup experiment,
 * 3 set a value, 4 enter initialisation mode, 5 exit it, 6 step), at most 9 digits.
 * Built by the tests (tests/test_fmi_start_values.py). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_TYPED
#define COSIM_FMU_CS_ONLY
#define COSIM_FMU_MODES
#include "fmi2_me_common.h"

enum { MT0, GAIN, U, LIMIT, Y, X, NREALS };  /* Real value references */
enum { N, CALLS, N_OUT, NINTS };            /* Integer value references */
#define TAG 0                               /* the String value reference */
#define MAX_TEXT 256
typedef struct { double r[NREALS]; int i[NINTS]; char tag[MAX_TEXT]; int last, digits; } Model;

static void log_call(Model *m, int code) {
    if (code == m->last || m->digits >= 9) return;
    m->i[CALLS] = 10 * m->i[CALLS] + code;
    m->last = code;
    m->digits++;
}
static void defaults(Model *m) {
    m->r[MT0] = 0.0; m->r[GAIN] = 1.0; m->r[X] = 0.0; m->i[N] = 1; m->tag[0] = '\0';
}
static void outputs(Model *m) {
    m->r[LIMIT] = m->r[MT0];
    m->r[Y] = m->r[GAIN] * m->r[U];
    m->i[N_OUT] = m->i[N];
}
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    Model *m = calloc(1, sizeof(Model));
    if (m == NULL) return NULL;
    defaults(m);
    log_call(m, 1);
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    Model *m = c;
    defaults(m);  /* what 20-sim does: the values set so far are lost */
    log_call(m, 2);
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Model *m = c;
    if (m->r[GAIN] > 10.0) m->r[GAIN] = 10.0;
    if (m->i[N] > 5) m->i[N] = 5;
    m->tag[3] = '\0';
    log_call(m, 4);
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    outputs(m);
    log_call(m, 5);
    return fmi2OK;
}
fmi2Status fmi2EnterEventMode(fmi2Component c) { return fmi2Error; }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return fmi2Error; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    outputs(m);
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = m->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != MT0 && vr[k] != GAIN && vr[k] != U && vr[k] != X) return fmi2Error;
        m->r[vr[k]] = value[k];
    }
    if (n) log_call(m, 3);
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
    for (size_t k = 0; k < n; k++) { if (vr[k] != N) return fmi2Error; m->i[N] = v[k]; }
    if (n) log_call(m, 3);
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != TAG) return fmi2Error; v[k] = ((Model *)c)->tag; }
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != TAG || v[k] == NULL || strlen(v[k]) >= MAX_TEXT) return fmi2Error;
        strcpy(m->tag, v[k]);
    }
    if (n) log_call(m, 3);
    return fmi2OK;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = c;
    m->r[X] += m->r[GAIN] * h;
    outputs(m);
    log_call(m, 6);
    return fmi2OK;
}
