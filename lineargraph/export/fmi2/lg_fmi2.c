/* lineargraph's generic FMI 2.0 runtime (Model Exchange and Co-Simulation).
 *
 * The same file for every model: the model itself is lg_model.h, generated
 * by lineargraph.export.ccode from the model's description (start values,
 * and for every stick/slip mode its derivatives, Jacobian, outputs, event
 * guards, held states, constraint forces and sliding velocities).
 *
 * The mode logic is that of lineargraph.export.hybrid.ModelDescription.settle:
 * the mode is the set of stuck friction elements (bit i of `mode`) and the
 * sliding direction of the others; at an event the element that stopped is
 * stuck (its held states set), then the first stuck element (by name) whose
 * constraint force has |F| >= F_static is released, sliding in the
 * direction of F, until none breaks away.
 *
 * Compile: cc -O2 -fPIC -shared -I. lg_fmi2.c -o <modelIdentifier>.so -lm
 *
 * lineargraph is MIT-licensed; the FMI headers beside this file are the
 * Modelica Association's, under their 2-clause BSD license.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "lg_model.h"

/* value references (Real): states, derivatives, inputs, outputs, parameters */
#define VR_X 0
#define VR_DX (VR_X + LG_NX)
#define VR_U (VR_DX + LG_NX)
#define VR_Y (VR_U + LG_NU)
#define VR_P (VR_Y + LG_NY)
#define VR_END (VR_P + LG_NP)
#define VR_TEVENT VR_END /* the time of the last stick/slip event (with friction elements) */
/* Integer: 0 the number of mode switches, 1..LG_NF the stuck flags */

#define A1(n) ((n) > 0 ? (n) : 1)
#define NXA A1(LG_NX)
#define NFA A1(LG_NF)
#define MAX_EVENT_ITERATIONS (4 * LG_NF + 4)

enum { ST_INSTANTIATED, ST_INIT, ST_EVENT, ST_CONT, ST_STEP, ST_TERMINATED, ST_ERROR };

typedef struct {
    char *name;
    fmi2Type type;
    fmi2CallbackFunctions cb;
    int logging;
    int state;
    double t;
    double x[NXA], u[A1(LG_NU)], p[A1(LG_NP)];
    double dir[NFA];
    int stuck[NFA];
    int released_now[NFA]; /* released at the current instant (guard = 0 there) */
    double t_release;
    int mode;
    int switches;
    double t_event;
    double iter_t; /* events applied at the instant iter_t (a bound on the event iteration) */
    int iter_n;
    double rtol;
    /* Co-Simulation integrator */
    double h;
    double xmax[NXA];
} LG;

static void lg_log(LG *c, fmi2Status s, const char *cat, const char *fmt, ...) {
    char buf[2048];
    va_list ap;
    if (!c->cb.logger) return;
    if (s == fmi2OK && !c->logging) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->cb.logger(c->cb.componentEnvironment, c->name, s, cat, "%s", buf);
}

static fmi2Status lg_fail(LG *c, const char *fmt, ...) {
    char buf[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    lg_log(c, fmi2Error, "logStatusError", "%s", buf);
    c->state = ST_ERROR;
    return fmi2Error;
}

static int mode_of(const int *stuck) {
    int m = 0, i;
    for (i = 0; i < LG_NF; i++) if (stuck[i]) m |= 1 << i;
    return m;
}

static int check_mode(LG *c, int m) {
    if (!LG_MODE_AVAILABLE[m]) {
        lg_fail(c, "%s", LG_MODE_UNAVAILABLE[m]);
        return 0;
    }
    return 1;
}

static void inputs_at(LG *c, double t) { lg_signals(t, c->p, c->u); }

/* the guards, with the stop guard of an element released at this instant
 * (its velocity is exactly 0 there) reported as +1: it slides and its
 * guard dir*v grows from 0, which is no stop */
static void indicators(LG *c, double t, const double *x, double *g) {
    int i;
    if (LG_NF == 0) return;
    LG_GUARDS[c->mode](t, x, c->u, c->p, c->dir, g);
    for (i = 0; i < LG_NF; i++)
        if (!c->stuck[i] && c->released_now[i] && t == c->t_release) g[2 * i] = 1.0;
}

/* ModelDescription.settle: stuck/dir in, the consistent mode out; x is set
 * to the values of the held states in it.  0 on failure (logged). */
static int settle(LG *c, double t, double *x, int *stuck, double *dir) {
    double xs[NXA], F[NFA];
    int it, i, was[NFA];
    for (i = 0; i < LG_NF; i++) was[i] = stuck[i];
    for (it = 0; it < 2 * LG_NF + 2; it++) {
        int m = mode_of(stuck), released = 0;
        if (!check_mode(c, m)) return 0;
        memcpy(xs, x, sizeof xs);
        LG_HELD[m](t, x, c->u, c->p, dir, xs);
        LG_FORCES[m](t, xs, c->u, c->p, dir, F);
        for (i = 0; i < LG_NF; i++) {
            if (!stuck[i]) continue;
            if (fabs(F[i]) >= c->p[LG_STATIC[i]]) {
                stuck[i] = 0;
                dir[i] = F[i] > 0 ? 1.0 : -1.0;
                released = 1;
                break;
            }
        }
        if (!released) {
            memcpy(x, xs, sizeof xs);
            for (i = 0; i < LG_NF; i++)
                if (was[i] && !stuck[i]) { c->released_now[i] = 1; c->t_release = t; }
            c->mode = m;
            return 1;
        }
    }
    {
        char msg[256];
        snprintf(msg, sizeof msg, "no consistent stick/slip mode at t=%.6g s", t);
        lg_fail(c, "%s", msg);
    }
    return 0;
}

/* the first guard that fired (<= 0) in the current mode: element index in
 * *elem, kind 0 stop, +1 break+, -1 break-; 0 when none */
static int fired(LG *c, const double *g, int *elem, int *kind) {
    int i;
    for (i = 0; i < LG_NF; i++) {
        if (c->stuck[i]) {
            if (g[2 * i] <= 0) { *elem = i; *kind = 1; return 1; }
            if (g[2 * i + 1] <= 0) { *elem = i; *kind = -1; return 1; }
        } else if (g[2 * i] <= 0) { *elem = i; *kind = 0; return 1; }
    }
    return 0;
}

/* apply one event (element, kind) at time t and settle; 0 on failure */
static int apply_event(LG *c, double t, int elem, int kind) {
    int stuck[NFA], i;
    double dir[NFA];
    for (i = 0; i < LG_NF; i++) {
        stuck[i] = c->stuck[i];
        dir[i] = c->dir[i];
        if (t != c->t_release) c->released_now[i] = 0; /* a new instant */
    }
    if (kind == 0) stuck[elem] = 1;
    else { stuck[elem] = 0; dir[elem] = kind > 0 ? 1.0 : -1.0; }
    if (!settle(c, t, c->x, stuck, dir)) return 0;
    if (kind != 0 && !stuck[elem]) { c->released_now[elem] = 1; c->t_release = t; }
    for (i = 0; i < LG_NF; i++) { c->stuck[i] = stuck[i]; c->dir[i] = dir[i]; }
    c->switches++;
    c->t_event = t;
    lg_log(c, fmi2OK, "logEvents", "t=%.17g: %s %s", t, LG_FRICTION_NAMES[elem],
           kind == 0 ? "stops" : kind > 0 ? "breaks away (+)" : "breaks away (-)");
    return 1;
}

/* the start mode: an element whose velocity is exactly 0 is stuck */
static int start_mode(LG *c) {
    double v[NFA];
    int i, stuck[NFA];
    double dir[NFA];
    c->mode = 0;
    c->switches = 0;
    c->t_event = c->t;
    if (LG_NF == 0) return 1;
    if (!check_mode(c, 0)) return 0;
    for (i = 0; i < LG_NF; i++) { c->dir[i] = 1.0; c->released_now[i] = 0; }
    LG_VELOCITIES[0](c->t, c->x, c->u, c->p, c->dir, v);
    for (i = 0; i < LG_NF; i++) {
        stuck[i] = v[i] == 0.0;
        dir[i] = v[i] < 0 ? -1.0 : 1.0;
    }
    if (!settle(c, c->t, c->x, stuck, dir)) return 0;
    for (i = 0; i < LG_NF; i++) { c->stuck[i] = stuck[i]; c->dir[i] = dir[i]; }
    return 1;
}

/* ------------------------------------------------------------ FMI 2.0 common */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n; (void)cats;
    ((LG *)comp)->logging = on;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    LG *c;
    (void)location; (void)visible;
    if (!cb) return NULL;  /* memory: the C library's (canNotUseMemoryManagementFunctions) */
    if (!guid || strcmp(guid, LG_GUID) != 0) {
        if (cb->logger)
            cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                       "the GUID %s is not this FMU's (%s)", guid ? guid : "(null)", LG_GUID);
        return NULL;
    }
    c = (LG *)calloc(1, sizeof(LG));
    if (!c) return NULL;
    c->name = (char *)calloc(strlen(name ? name : "") + 1, 1);
    if (!c->name) { free(c); return NULL; }
    strcpy(c->name, name ? name : "");
    c->type = type;
    c->cb = *cb;
    c->logging = logging;
    memcpy(c->x, LG_X0, sizeof c->x);
    memcpy(c->u, LG_U0, sizeof c->u);
    memcpy(c->p, LG_P0, sizeof c->p);
    c->rtol = 1e-8;
    c->state = ST_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    LG *c = (LG *)comp;
    if (!c) return;
    free(c->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDefined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop) {
    LG *c = (LG *)comp;
    (void)stopDefined; (void)stop;
    if (tolDefined && tol > 0) c->rtol = tol;
    c->t = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    ((LG *)comp)->state = ST_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    LG *c = (LG *)comp;
    int i;
    inputs_at(c, c->t);
    if (!start_mode(c)) return fmi2Error;
    for (i = 0; i < LG_NX; i++) c->xmax[i] = fabs(c->x[i]);
    c->h = 0;
    c->state = c->type == fmi2ModelExchange ? ST_EVENT : ST_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    ((LG *)comp)->state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    LG *c = (LG *)comp;
    memcpy(c->x, LG_X0, sizeof c->x);
    memcpy(c->u, LG_U0, sizeof c->u);
    memcpy(c->p, LG_P0, sizeof c->p);
    c->t = 0;
    c->rtol = 1e-8;
    c->state = ST_INSTANTIATED;
    return fmi2OK;
}

static fmi2Status get_real(LG *c, fmi2ValueReference vr, fmi2Real *v) {
    double buf[A1(LG_NX > LG_NY ? LG_NX : LG_NY)];
    inputs_at(c, c->t);
    if (vr < VR_DX) { *v = c->x[vr - VR_X]; return fmi2OK; }
    if (vr < VR_U) {
        if (!check_mode(c, c->mode)) return fmi2Error;
        LG_DERIVATIVES[c->mode](c->t, c->x, c->u, c->p, c->dir, buf);
        *v = buf[vr - VR_DX];
        return fmi2OK;
    }
    if (vr < VR_Y) { *v = c->u[vr - VR_U]; return fmi2OK; }
    if (vr < VR_P) {
        if (!check_mode(c, c->mode)) return fmi2Error;
        LG_OUTPUTS[c->mode](c->t, c->x, c->u, c->p, c->dir, buf);
        *v = buf[vr - VR_Y];
        return fmi2OK;
    }
    if (vr < VR_END) { *v = c->p[vr - VR_P]; return fmi2OK; }
    if (vr == VR_TEVENT && LG_NF > 0) { *v = c->t_event; return fmi2OK; }
    return lg_fail(c, "fmi2GetReal: unknown value reference ");
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    size_t i;
    for (i = 0; i < n; i++)
        if (get_real((LG *)comp, vr[i], &v[i]) != fmi2OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    LG *c = (LG *)comp;
    size_t i;
    for (i = 0; i < n; i++) {
        fmi2ValueReference r = vr[i];
        if (r < VR_DX) {
            if (c->state != ST_INSTANTIATED && c->state != ST_INIT && c->state != ST_CONT)
                return lg_fail(c, "fmi2SetReal: state value reference %u can be set only before "
                               "initialization ends (or in Model Exchange's continuous-time mode)",
                               (unsigned)r);
            c->x[r] = v[i];
        } else if (r >= VR_U && r < VR_Y) {
            if (LG_U_IS_SIGNAL[r - VR_U])
                return lg_fail(c, "fmi2SetReal: input value reference %u is computed from time inside "
                               "the FMU", (unsigned)r);
            c->u[r - VR_U] = v[i];
        } else if (r >= VR_P && r < VR_END) {
            if (c->state != ST_INSTANTIATED && c->state != ST_INIT)
                return lg_fail(c, "fmi2SetReal: parameter value reference %u can be set only before "
                               "initialization ends", (unsigned)r);
            c->p[r - VR_P] = v[i];
        } else {
            return lg_fail(c, "fmi2SetReal: value reference %u cannot be set", (unsigned)r);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    LG *c = (LG *)comp;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] == 0) v[i] = c->switches;
        else if (vr[i] <= LG_NF) v[i] = c->stuck[vr[i] - 1];
        else return lg_fail(c, "fmi2GetInteger: unknown value reference");
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)vr; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)comp, "fmi2SetInteger: the FMU has no settable Integer");
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)comp, "fmi2GetBoolean: the FMU has no Boolean");
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)comp, "fmi2SetBoolean: the FMU has no Boolean");
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)comp, "fmi2GetString: the FMU has no String");
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)comp, "fmi2SetString: the FMU has no String");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return lg_fail((LG *)c, "fmi2GetFMUstate: not supported"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return lg_fail((LG *)c, "fmi2SetFMUstate: not supported"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return lg_fail((LG *)c, "fmi2FreeFMUstate: not supported"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)s; (void)n; return lg_fail((LG *)c, "fmi2SerializedFMUstateSize: not supported"); }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)s; (void)b; (void)n; return lg_fail((LG *)c, "fmi2SerializeFMUstate: not supported"); }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)s; (void)b; (void)n; return lg_fail((LG *)c, "fmi2DeSerializeFMUstate: not supported"); }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return lg_fail((LG *)c, "fmi2GetDirectionalDerivative: not supported");
}

/* ------------------------------------------------------------ Model Exchange */
fmi2Status fmi2EnterEventMode(fmi2Component comp) { ((LG *)comp)->state = ST_EVENT; return fmi2OK; }

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    LG *c = (LG *)comp;
    double g[A1(2 * LG_NF)];
    int elem, kind;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0;
    if (LG_NF == 0) return fmi2OK;
    inputs_at(c, c->t);
    indicators(c, c->t, c->x, g);
    if (!fired(c, g, &elem, &kind)) return fmi2OK;
    if (c->t != c->iter_t) { c->iter_t = c->t; c->iter_n = 0; }
    if (++c->iter_n > MAX_EVENT_ITERATIONS) {
        info->terminateSimulation = fmi2True;
        return lg_fail(c, "no consistent stick/slip mode at t=%.6g s (the events at this instant "
                          "do not settle)", c->t);
    }
    if (!apply_event(c, c->t, elem, kind)) { info->terminateSimulation = fmi2True; return fmi2Error; }
    info->valuesOfContinuousStatesChanged = fmi2True;
    indicators(c, c->t, c->x, g);
    info->newDiscreteStatesNeeded = fired(c, g, &elem, &kind) ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) { ((LG *)comp)->state = ST_CONT; return fmi2OK; }

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSet, fmi2Boolean *enter, fmi2Boolean *term) {
    (void)comp; (void)noSet;
    *enter = fmi2False;
    *term = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real t) { ((LG *)comp)->t = t; return fmi2OK; }

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t n) {
    LG *c = (LG *)comp;
    if (n != LG_NX) return lg_fail(c, "fmi2SetContinuousStates: wrong number of states");
    memcpy(c->x, x, n * sizeof(double));
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real dx[], size_t n) {
    LG *c = (LG *)comp;
    if (n != LG_NX) return lg_fail(c, "fmi2GetDerivatives: wrong number of states");
    if (n == 0) return fmi2OK;
    if (!check_mode(c, c->mode)) return fmi2Error;
    inputs_at(c, c->t);
    LG_DERIVATIVES[c->mode](c->t, c->x, c->u, c->p, c->dir, dx);
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real g[], size_t n) {
    LG *c = (LG *)comp;
    if (n != 2 * LG_NF) return lg_fail(c, "fmi2GetEventIndicators: wrong number of indicators");
    if (n == 0) return fmi2OK;
    inputs_at(c, c->t);
    indicators(c, c->t, c->x, g);
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t n) {
    LG *c = (LG *)comp;
    if (n != LG_NX) return lg_fail(c, "fmi2GetContinuousStates: wrong number of states");
    memcpy(x, c->x, n * sizeof(double));
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real nom[], size_t n) {
    size_t i;
    (void)comp;
    for (i = 0; i < n; i++) nom[i] = 1.0;
    return fmi2OK;
}

/* ------------------------------------------------------------ Co-Simulation:
 * 3-stage Radau IIA (order 5, L-stable) with the generated Jacobian,
 * simplified Newton on the 3n stage system, step doubling for the error,
 * events located on the collocation polynomial of the step (Illinois) and
 * the step redone to the event. */
#define NS (3 * NXA)
static const double RA[3][3] = {
    {0.19681547722366043, -0.065535425850198388, 0.023770974348220152},
    {0.39442431473908728, 0.29207341166522846, -0.041548752125997930},
    {0.37640306270046727, 0.51248582618842161, 0.11111111111111111}};
static const double RC[3] = {0.15505102572168219, 0.64494897427831781, 1.0};

static int lu(double *M, int n, int *piv) {
    int i, j, k;
    for (k = 0; k < n; k++) {
        int p = k;
        double mx = fabs(M[k * n + k]);
        for (i = k + 1; i < n; i++) if (fabs(M[i * n + k]) > mx) { mx = fabs(M[i * n + k]); p = i; }
        if (mx == 0.0) return 0;
        piv[k] = p;
        if (p != k) for (j = 0; j < n; j++) { double s = M[k * n + j]; M[k * n + j] = M[p * n + j]; M[p * n + j] = s; }
        for (i = k + 1; i < n; i++) {
            double f = M[i * n + k] /= M[k * n + k];
            for (j = k + 1; j < n; j++) M[i * n + j] -= f * M[k * n + j];
        }
    }
    return 1;
}

static void lu_solve(const double *M, int n, const int *piv, double *b) {
    int i, j;
    for (i = 0; i < n; i++) {
        double s;
        if (piv[i] != i) { s = b[i]; b[i] = b[piv[i]]; b[piv[i]] = s; }
        s = b[i];
        for (j = 0; j < i; j++) s -= M[i * n + j] * b[j];
        b[i] = s;
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (j = i + 1; j < n; j++) s -= M[i * n + j] * b[j];
        b[i] = s / M[i * n + i];
    }
}

static double weight(LG *c, int i, double a, double b) {
    double m = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    if (c->xmax[i] > m) m = c->xmax[i];
    return c->rtol * m + c->rtol * 1e-6;
}

/* one Radau step of size h from (t, y): y1 and the stage values Y (3 x n); 0 when Newton fails */
static int radau_step(LG *c, double t, const double *y, double h, double *y1, double *Y) {
    const int n = LG_NX, m = 3 * LG_NX;
    double J[NXA * NXA], M[NS * NS], Z[NS], R[NS], F[NXA], yi[NXA];
    int piv[NS], i, j, k, l, it;
    LG_JACOBIAN[c->mode](t, y, c->u, c->p, c->dir, J);
    for (i = 0; i < 3; i++)
        for (k = 0; k < n; k++)
            for (j = 0; j < 3; j++)
                for (l = 0; l < n; l++)
                    M[(i * n + k) * m + j * n + l] = (i == j && k == l ? 1.0 : 0.0) - h * RA[i][j] * J[k * n + l];
    if (!lu(M, m, piv)) return 0;
    memset(Z, 0, sizeof Z);
    for (it = 0; it < 10; it++) {
        double Fs[3][NXA], dn = 0;
        for (i = 0; i < 3; i++) {
            double ti = t + RC[i] * h;
            for (k = 0; k < n; k++) yi[k] = y[k] + Z[i * n + k];
            inputs_at(c, ti);
            LG_DERIVATIVES[c->mode](ti, yi, c->u, c->p, c->dir, F);
            for (k = 0; k < n; k++) Fs[i][k] = F[k];
        }
        for (i = 0; i < 3; i++)
            for (k = 0; k < n; k++) {
                double s = -Z[i * n + k];
                for (j = 0; j < 3; j++) s += h * RA[i][j] * Fs[j][k];
                R[i * n + k] = s;
            }
        lu_solve(M, m, piv, R);
        for (i = 0; i < 3; i++)
            for (k = 0; k < n; k++) {
                double w = weight(c, k, y[k], y[k] + Z[i * n + k]);
                double e = R[i * n + k] / w;
                Z[i * n + k] += R[i * n + k];
                dn += e * e;
            }
        dn = sqrt(dn / (m > 0 ? m : 1));
        if (!(dn == dn) || dn > 1e10) return 0;
        if (dn < 1e-3) {
            for (k = 0; k < n; k++) y1[k] = y[k] + Z[2 * n + k];
            for (i = 0; i < m; i++) Y[i] = y[i % n] + Z[i];
            return 1;
        }
    }
    return 0;
}

/* the collocation polynomial of a step at tau in [0, 1] (through 0, c1, c2, 1) */
static void interp(const double *y0, const double *Y, double tau, double *out) {
    const int n = LG_NX;
    double nodes[4] = {0.0, RC[0], RC[1], RC[2]}, L[4];
    int i, j, k;
    for (i = 0; i < 4; i++) {
        L[i] = 1.0;
        for (j = 0; j < 4; j++) if (j != i) L[i] *= (tau - nodes[j]) / (nodes[i] - nodes[j]);
    }
    for (k = 0; k < n; k++) {
        out[k] = L[0] * y0[k];
        for (i = 1; i < 4; i++) out[k] += L[i] * Y[(i - 1) * n + k];
    }
}

static double guard_at(LG *c, double t, const double *x, int idx) {
    double g[A1(2 * LG_NF)];
    inputs_at(c, t);
    indicators(c, t, x, g);
    return g[idx];
}

/* the earliest guard crossing in a (half) step from (ta, ya) with stages Y
 * and size h: its time in *tr and guard index in *which; 0 when none */
static int locate(LG *c, double ta, const double *ya, const double *Y, double h, const double *yb,
                  double *tr, int *which) {
    double g0[A1(2 * LG_NF)], g1[A1(2 * LG_NF)], best = 2.0, xi[NXA];
    int i, found = 0;
    inputs_at(c, ta); indicators(c, ta, ya, g0);
    inputs_at(c, ta + h); indicators(c, ta + h, yb, g1);
    for (i = 0; i < 2 * LG_NF; i++) {
        double a = 0, b = 1, fa = g0[i], fb = g1[i];
        int side = 0, it;
        if (!(fa > 0 && fb <= 0)) continue;
        for (it = 0; it < 200 && b - a > 1e-15; it++) {
            double m = (a * fb - b * fa) / (fb - fa), fm;
            if (!(m > a && m < b)) m = 0.5 * (a + b);
            interp(ya, Y, m, xi);
            fm = guard_at(c, ta + m * h, xi, i);
            if (fm > 0) { a = m; fa = fm; if (side == -1) fb *= 0.5; side = -1; }
            else { b = m; fb = fm; if (side == 1) fa *= 0.5; side = 1; }
            if (fm == 0) break;
        }
        if (b < best) { best = b; *which = i; found = 1; }
    }
    if (found) *tr = ta + best * h;
    return found;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t0, fmi2Real H, fmi2Boolean noSet) {
    LG *c = (LG *)comp;
    const int n = LG_NX;
    double tend = t0 + H;
    long guard_steps = 0;
    (void)noSet;
    if (c->state != ST_STEP) return lg_fail(c, "fmi2DoStep: not in step mode (initialize first)");
    c->t = t0;
    if (n == 0) { c->t = tend; return fmi2OK; }
    if (c->h <= 0) c->h = H > 0 ? H * 1e-3 : 1e-6;
    if (LG_NF > 0) {  /* the importer may have set inputs: an event at t0 itself */
        double g[A1(2 * LG_NF)];
        int elem, kind, k;
        for (k = 0; k < MAX_EVENT_ITERATIONS; k++) {
            inputs_at(c, c->t);
            indicators(c, c->t, c->x, g);
            if (!fired(c, g, &elem, &kind)) break;
            if (!apply_event(c, c->t, elem, kind)) return fmi2Error;
        }
    }
    while (c->t < tend) {
        double h = c->h, ya[NXA], yb[NXA], yh[NXA], Y1[NS], Y2[NS], Yb[NS], err = 0, tr;
        int i, which, ok;
        if (++guard_steps > 100000000L) return lg_fail(c, "fmi2DoStep: too many steps");
        if (!check_mode(c, c->mode)) return fmi2Error;
        if (c->t + h >= tend || tend - (c->t + h) < 1e-12 * fabs(tend)) h = tend - c->t;
        if (h < 1e-15 * (fabs(c->t) > 1 ? fabs(c->t) : 1.0))
            return lg_fail(c, "fmi2DoStep: the step size underflowed (the model is too stiff for the tolerance)");
        memcpy(ya, c->x, sizeof ya);
        ok = radau_step(c, c->t, ya, h, yb, Yb)            /* one full step */
             && radau_step(c, c->t, ya, h / 2, yh, Y1)       /* two halves */
             && radau_step(c, c->t + h / 2, yh, h / 2, yb, Y2);
        if (!ok) { c->h = h / 4; continue; }
        {   /* the error: full step against two halves (Yb holds the full step's stages) */
            double yfull[NXA];
            for (i = 0; i < n; i++) yfull[i] = Yb[2 * n + i];
            for (i = 0; i < n; i++) {
                double e = (yb[i] - yfull[i]) / weight(c, i, ya[i], yb[i]);
                err += e * e;
            }
            err = sqrt(err / n);
        }
        if (err > 1.0) {
            double f = 0.9 * pow(err, -1.0 / 6.0);
            c->h = h * (f < 0.2 ? 0.2 : f);
            continue;
        }
        /* events in the first half, then in the second */
        if (LG_NF > 0) {
            int hit = locate(c, c->t, ya, Y1, h / 2, yh, &tr, &which);
            double ts = c->t;
            const double *ys = ya;
            if (!hit) { hit = locate(c, c->t + h / 2, yh, Y2, h / 2, yb, &tr, &which); ts = c->t + h / 2; ys = yh; }
            if (hit) {
                double ye[NXA], Ye[NS];
                int elem = which / 2, kind;
                if (tr > ts) {
                    if (!radau_step(c, ts, ys, tr - ts, ye, Ye)) { c->h = h / 4; continue; }
                } else memcpy(ye, ys, sizeof ye);
                kind = c->stuck[elem] ? (which % 2 == 0 ? 1 : -1) : 0;
                memcpy(c->x, ye, sizeof ye);
                if (!apply_event(c, tr, elem, kind)) return fmi2Error;
                c->t = tr;
                for (i = 0; i < n; i++) if (fabs(c->x[i]) > c->xmax[i]) c->xmax[i] = fabs(c->x[i]);
                continue;
            }
        }
        c->t += h;
        memcpy(c->x, yb, sizeof yb);
        for (i = 0; i < n; i++) if (fabs(yb[i]) > c->xmax[i]) c->xmax[i] = fabs(yb[i]);
        {
            double f = err > 0 ? 0.9 * pow(err, -1.0 / 6.0) : 4.0;
            if (h < c->h && c->t >= tend) f = 1.0;  /* a step cut at the communication point */
            else c->h = h * (f > 4.0 ? 4.0 : f < 0.2 ? 0.2 : f);
        }
    }
    c->t = tend;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) { return lg_fail((LG *)c, "fmi2CancelStep: not supported"); }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) {
    (void)vr; (void)o; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)c, "fmi2SetRealInputDerivatives: not supported");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) {
    (void)vr; (void)o; (void)v;
    if (n == 0) return fmi2OK;
    return lg_fail((LG *)c, "fmi2GetRealOutputDerivatives: not supported");
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { (void)c; (void)s; *v = fmi2OK; return fmi2OK; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s == fmi2LastSuccessfulTime) { *v = ((LG *)c)->t; return fmi2OK; }
    return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)c;
    if (s == fmi2Terminated) { *v = fmi2False; return fmi2OK; }
    return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
