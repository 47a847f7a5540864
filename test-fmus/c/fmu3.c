/*
 * FMI 3.0 Co-Simulation FMUs that behave like the exports of other tools, for the master's tests.
 * Written here from the FMI 3.0 standard (the types in fmi3types.h are declared from its text).
 * One source, compiled once per kind with -DKIND_<NAME>:
 *
 *   KIND_END3          ends the simulation itself: the step that reaches the parameter `end_time`
 *                      returns fmi3OK with terminateSimulation = true and lastSuccessfulTime =
 *                      end_time (FMI 3.0's way; FMI 2.0's Counter needs fmi2Discard for it). The
 *                      output `count` counts the steps. A step after that is an error.
 *   KIND_FEEDTHROUGH3  direct feedthrough of Float64 (times the parameter `gain`), Int32, Boolean
 *                      and String: the outputs are computed from the current inputs when read.
 *   KIND_EARLY3        returns early: it has an internal event every `period` (0.25 s) after the
 *                      start time; when instantiated with earlyReturnAllowed, a step that crosses
 *                      an event stops there (fmi3OK, earlyReturn = true, lastSuccessfulTime = the
 *                      event's time) and the next step starts from that time; without it, a step
 *                      is computed whole. The output `events` counts the events passed and
 *                      `last_event` holds the time of the last one.
 *
 * Every function of the FMI 3.0 API is exported: those of Model Exchange and Scheduled Execution
 * too, which fail, since an importer may look every function up (fmpy does). The state machine
 * is the standard's for Co-Simulation without Event Mode: Instantiated -> Initialization Mode ->
 * Step Mode -> Terminated, fmi3Reset back to Instantiated from any state. A call in a state that
 * does not allow it, an illegal argument (a NULL pointer, an unknown value reference, nValues other
 * than nValueReferences: every variable is a scalar) and every function the FMU does not support
 * (FMU state, derivatives, clocks, Event and Configuration Mode) return fmi3Error with a logged
 * reason, after which the instance is in Terminated, as the standard says of any fmi3Error.
 *
 * The library needs only libc (no libm): the few numeric helpers are written below.
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3types.h"

enum { STRLEN = 256, MSGLEN = 512 };

/* The states of the Co-Simulation state machine this FMU goes through, as bits for the sets of
   states in which a function is allowed. */
typedef enum { INSTANTIATED = 1, INIT_MODE = 2, STEP_MODE = 4, TERMINATED = 8 } Mode;
enum { GETTABLE = INSTANTIATED | INIT_MODE | STEP_MODE | TERMINATED, ANY = GETTABLE };

typedef enum { F64, I32, BOOL, STR } Type;
static const char *const TYPE_NAMES[] = {"Float64", "Int32", "Boolean", "String"};
/* Every parameter here is fixed, so the one variability that matters is that of a causality. */
typedef enum { INDEPENDENT, PARAMETER, INPUT, OUTPUT } Causality;
typedef struct {
  const char *name; /* NULL: no variable has this value reference */
  Type type;
  Causality causality;
} Var;

/* Variables, indexed by value reference (unique over all types in FMI 3.0). Each kind's
   modelDescription.xml (Ender3.xml, Feedthrough3.xml, EarlyReturn3.xml) declares the same. */
#if defined(KIND_END3)
#define TOKEN "{5b0c3e7a-2f41-4d8e-9c3a-7e1f0b6d3a01}"
enum { VR_TIME = 0, VR_END = 1, VR_COUNT = 2 };
static const Var VARS[] = {
    [VR_TIME] = {"time", F64, INDEPENDENT},
    [VR_END] = {"end_time", F64, PARAMETER},
    [VR_COUNT] = {"count", I32, OUTPUT},
};
#elif defined(KIND_FEEDTHROUGH3)
#define TOKEN "{5b0c3e7a-2f41-4d8e-9c3a-7e1f0b6d3a02}"
enum { VR_TIME = 0, VR_F_IN, VR_F_OUT, VR_GAIN, VR_I_IN, VR_I_OUT, VR_B_IN, VR_B_OUT, VR_S_IN,
       VR_S_OUT };
static const Var VARS[] = {
    [VR_TIME] = {"time", F64, INDEPENDENT}, [VR_F_IN] = {"f_in", F64, INPUT},
    [VR_F_OUT] = {"f_out", F64, OUTPUT},    [VR_GAIN] = {"gain", F64, PARAMETER},
    [VR_I_IN] = {"i_in", I32, INPUT},       [VR_I_OUT] = {"i_out", I32, OUTPUT},
    [VR_B_IN] = {"b_in", BOOL, INPUT},      [VR_B_OUT] = {"b_out", BOOL, OUTPUT},
    [VR_S_IN] = {"s_in", STR, INPUT},       [VR_S_OUT] = {"s_out", STR, OUTPUT},
};
#elif defined(KIND_EARLY3)
#define TOKEN "{5b0c3e7a-2f41-4d8e-9c3a-7e1f0b6d3a03}"
enum { VR_TIME = 0, VR_PERIOD = 1, VR_EVENTS = 2, VR_LAST = 3 };
static const Var VARS[] = {
    [VR_TIME] = {"time", F64, INDEPENDENT},
    [VR_PERIOD] = {"period", F64, PARAMETER},
    [VR_EVENTS] = {"events", I32, OUTPUT},
    [VR_LAST] = {"last_event", F64, OUTPUT},
};
#else
#error "compile with -DKIND_END3, -DKIND_FEEDTHROUGH3 or -DKIND_EARLY3"
#endif
enum { NVARS = sizeof VARS / sizeof VARS[0] };

/* The log categories of the modelDescription.xml: errors, and what the FMU does on its own. */
enum { CAT_ERROR, CAT_EVENTS, NCATS };
static const char *const CATEGORIES[NCATS] = {"logStatusError", "logEvents"};

typedef struct {
  fmi3InstanceEnvironment env;
  fmi3LogMessageCallback log; /* may be NULL: then the FMU logs nothing */
  char name[64];
  bool category_on[NCATS];
  bool early_return_allowed;
  Mode mode;
  double start_time, stop_time;
  bool stop_defined;
  double time;       /* the independent variable */
  bool ended;        /* KIND_END3: terminateSimulation was returned */
  int64_t next_event; /* KIND_EARLY3: the next event is at start_time + next_event * period */
  /* Values, indexed by value reference; each variable uses the array of its type. */
  double f[NVARS];
  int32_t i[NVARS];
  bool b[NVARS];
  char s[NVARS][STRLEN];
} Inst;

static double absd(double x) { return x < 0 ? -x : x; }
/* The round-off tolerance for comparing times near t. */
static double tol(double t) { return 1e-9 * (absd(t) > 1.0 ? absd(t) : 1.0); }

static const char *mode_name(Mode m) {
  switch (m) {
  case INSTANTIATED: return "Instantiated";
  case INIT_MODE: return "Initialization Mode";
  case STEP_MODE: return "Step Mode";
  default: return "Terminated";
  }
}

/* Log a message: '#' is the escape character of FMI 3.0 messages (#<vr># names a variable), so
   each '#' of the text is written "##". An error is always logged (when there is a callback),
   everything else only when its category is on. */
static void vlog(fmi3InstanceEnvironment env, fmi3LogMessageCallback log, const bool *on,
                 fmi3Status st, const char *fmt, va_list ap) {
  int cat = st >= fmi3Error ? CAT_ERROR : CAT_EVENTS;
  if (!log || (st < fmi3Error && !(on && on[cat]))) return;
  char text[MSGLEN], msg[2 * MSGLEN];
  vsnprintf(text, sizeof text, fmt, ap);
  size_t n = 0;
  for (const char *p = text; *p && n + 2 < sizeof msg; p++) {
    if (*p == '#') msg[n++] = '#';
    msg[n++] = *p;
  }
  msg[n] = '\0';
  log(env, st, CATEGORIES[cat], msg);
}

#if !defined(KIND_FEEDTHROUGH3) /* which does nothing on its own to tell of */
static void say(Inst *c, fmi3Status st, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vlog(c->env, c->log, c->category_on, st, fmt, ap);
  va_end(ap);
}
#endif

/* Log an error and return fmi3Error; the instance is then in Terminated. */
static fmi3Status fail(Inst *c, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vlog(c->env, c->log, c->category_on, fmi3Error, fmt, ap);
  va_end(ap);
  c->mode = TERMINATED;
  return fmi3Error;
}

/* The start of every function that takes an instance: a NULL instance is an error (with nobody to
   tell), a state not in `allowed` an error that says which function and state. */
#define ENTER(allowed)                                                                           \
  Inst *c = instance;                                                                            \
  if (!c) return fmi3Error;                                                                      \
  if (!(c->mode & (allowed)))                                                                    \
    return fail(c, "%s: not allowed in %s (instance \"%s\")", __func__, mode_name(c->mode),      \
                c->name)

static void defaults(Inst *c) {
  memset(c->f, 0, sizeof c->f);
  memset(c->i, 0, sizeof c->i);
  memset(c->b, 0, sizeof c->b);
  memset(c->s, 0, sizeof c->s);
  c->time = 0.0;
  c->ended = false;
  c->next_event = 1;
#if defined(KIND_END3)
  c->f[VR_END] = 0.35;
#elif defined(KIND_FEEDTHROUGH3)
  c->f[VR_GAIN] = 1.0;
  strcpy(c->s[VR_S_IN], "a");
#elif defined(KIND_EARLY3)
  c->f[VR_PERIOD] = 0.25;
#endif
}

/* The outputs from the current inputs and state: the feedthrough happens here, when read. */
static void outputs(Inst *c) {
  c->f[VR_TIME] = c->time;
#if defined(KIND_FEEDTHROUGH3)
  c->f[VR_F_OUT] = c->f[VR_GAIN] * c->f[VR_F_IN];
  c->i[VR_I_OUT] = c->i[VR_I_IN];
  c->b[VR_B_OUT] = c->b[VR_B_IN];
  memcpy(c->s[VR_S_OUT], c->s[VR_S_IN], STRLEN);
#endif
}

/* ---- Inquire the version, log, instantiate, free ---- */

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
  ENTER(ANY);
  if (nCategories == 0) { /* then categories is undefined: not read */
    for (int k = 0; k < NCATS; k++) c->category_on[k] = loggingOn;
    return fmi3OK;
  }
  if (!categories) return fail(c, "fmi3SetDebugLogging: categories is NULL");
  for (size_t n = 0; n < nCategories; n++) {
    int found = -1;
    for (int k = 0; k < NCATS; k++)
      if (categories[n] && strcmp(categories[n], CATEGORIES[k]) == 0) found = k;
    if (found < 0)
      return fail(c, "fmi3SetDebugLogging: unknown log category \"%s\"",
                  categories[n] ? categories[n] : "(NULL)");
  }
  for (size_t n = 0; n < nCategories; n++)
    for (int k = 0; k < NCATS; k++)
      if (strcmp(categories[n], CATEGORIES[k]) == 0) c->category_on[k] = loggingOn;
  return fmi3OK;
}

/* Log an error before there is an instance. */
static void early_error(fmi3InstanceEnvironment env, fmi3LogMessageCallback log, const char *fmt,
                        ...) {
  va_list ap;
  va_start(ap, fmt);
  vlog(env, log, NULL, fmi3Error, fmt, ap);
  va_end(ap);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
  (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible;
  (void)loggingOn;
  early_error(instanceEnvironment, logMessage,
              "fmi3InstantiateModelExchange: this FMU is Co-Simulation only");
  return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) {
  (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible;
  (void)loggingOn; (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
  early_error(instanceEnvironment, logMessage,
              "fmi3InstantiateScheduledExecution: this FMU is Co-Simulation only");
  return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
  /* The resource path may be NULL (this FMU has no resources); intermediateUpdate is never
     called: the FMU provides no intermediate update. */
  (void)resourcePath; (void)visible; (void)requiredIntermediateVariables;
  (void)intermediateUpdate;
  fmi3InstanceEnvironment env = instanceEnvironment;
  bool named = false;
  for (const char *p = instanceName; p && *p; p++)
    if (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') named = true;
  if (!named) {
    early_error(env, logMessage, "fmi3InstantiateCoSimulation: instanceName is NULL or blank");
    return NULL;
  }
  if (!instantiationToken || strcmp(instantiationToken, TOKEN) != 0) {
    early_error(env, logMessage,
                "fmi3InstantiateCoSimulation: instantiationToken %s is not this FMU's %s",
                instantiationToken ? instantiationToken : "(NULL)", TOKEN);
    return NULL;
  }
  if (eventModeUsed) {
    early_error(env, logMessage,
                "fmi3InstantiateCoSimulation: eventModeUsed, but this FMU has no Event Mode "
                "(hasEventMode is false)");
    return NULL;
  }
  if (nRequiredIntermediateVariables > 0) {
    early_error(env, logMessage,
                "fmi3InstantiateCoSimulation: %zu required intermediate variables, but this FMU "
                "provides no intermediate update",
                nRequiredIntermediateVariables);
    return NULL;
  }
  Inst *c = calloc(1, sizeof *c);
  if (!c) {
    early_error(env, logMessage, "fmi3InstantiateCoSimulation: out of memory");
    return NULL;
  }
  c->env = env;
  c->log = logMessage;
  snprintf(c->name, sizeof c->name, "%s", instanceName);
  for (int k = 0; k < NCATS; k++) c->category_on[k] = loggingOn;
  c->early_return_allowed = earlyReturnAllowed;
  c->mode = INSTANTIATED;
  defaults(c);
  return c;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); /* free(NULL) does nothing */ }

/* ---- The state machine ---- */

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  ENTER(INSTANTIATED);
  (void)toleranceDefined; (void)tolerance; /* no solver: the tolerance does not matter */
  if (stopTimeDefined && stopTime < startTime)
    return fail(c, "fmi3EnterInitializationMode: stopTime %g is before startTime %g", stopTime,
                startTime);
  c->start_time = startTime;
  c->time = startTime;
  c->stop_defined = stopTimeDefined;
  c->stop_time = stopTime;
  c->mode = INIT_MODE;
  return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
  ENTER(INIT_MODE);
#if defined(KIND_EARLY3)
  /* The events are counted as whole multiples of the period: not too many for that. */
  if (!(c->f[VR_PERIOD] >= 1e-6 && c->f[VR_PERIOD] <= 1e300))
    return fail(c, "fmi3ExitInitializationMode: period %g is not between 1e-6 and 1e300",
                c->f[VR_PERIOD]);
#endif
  c->mode = STEP_MODE; /* eventModeUsed is false: straight to Step Mode */
  outputs(c);
  return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
  ENTER(STEP_MODE);
  c->mode = TERMINATED;
  return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
  ENTER(ANY);
  defaults(c);
  c->mode = INSTANTIATED;
  return fmi3OK;
}

/* ---- Getting and setting values ---- */

/* Whether a variable may be set in the current state: inputs and (fixed) parameters in
   Instantiated and Initialization Mode, inputs in Step Mode; never the independent variable, an
   output, or anything in Terminated. */
static bool settable(const Inst *c, const Var *v) {
  if (v->causality == INPUT) return c->mode & (INSTANTIATED | INIT_MODE | STEP_MODE);
  if (v->causality == PARAMETER) return c->mode & (INSTANTIATED | INIT_MODE);
  return false;
}

/* Check the arguments of a getter or setter of type `t`: the pointers, one value per value
   reference, a variable of that type behind each, settable for a setter. */
static fmi3Status check(Inst *c, const char *f, const fmi3ValueReference vr[], size_t nvr,
                        const void *values, size_t nValues, Type t, bool set) {
  if (nvr > 0 && !vr) return fail(c, "%s: valueReferences is NULL", f);
  if (nValues > 0 && !values) return fail(c, "%s: values is NULL", f);
  if (nValues != nvr)
    return fail(c, "%s: %zu values for %zu value references (every variable is a scalar)", f,
                nValues, nvr);
  for (size_t k = 0; k < nvr; k++) {
    if (vr[k] >= NVARS || !VARS[vr[k]].name || VARS[vr[k]].type != t)
      return fail(c, "%s: no %s variable has value reference %u", f, TYPE_NAMES[t],
                  (unsigned)vr[k]);
    if (set && !settable(c, &VARS[vr[k]]))
      return fail(c, "%s: %s cannot be set in %s", f, VARS[vr[k]].name, mode_name(c->mode));
  }
  return fmi3OK;
}

#define SETTABLE (INSTANTIATED | INIT_MODE | STEP_MODE)
#define VRS const fmi3ValueReference valueReferences[], size_t nValueReferences

fmi3Status fmi3GetFloat64(fmi3Instance instance, VRS, fmi3Float64 values[], size_t nValues) {
  ENTER(GETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, F64, false))
    return fmi3Error;
  outputs(c);
  for (size_t k = 0; k < nValues; k++) values[k] = c->f[valueReferences[k]];
  return fmi3OK;
}
fmi3Status fmi3GetInt32(fmi3Instance instance, VRS, fmi3Int32 values[], size_t nValues) {
  ENTER(GETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, I32, false))
    return fmi3Error;
  outputs(c);
  for (size_t k = 0; k < nValues; k++) values[k] = c->i[valueReferences[k]];
  return fmi3OK;
}
fmi3Status fmi3GetBoolean(fmi3Instance instance, VRS, fmi3Boolean values[], size_t nValues) {
  ENTER(GETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, BOOL, false))
    return fmi3Error;
  outputs(c);
  for (size_t k = 0; k < nValues; k++) values[k] = c->b[valueReferences[k]];
  return fmi3OK;
}
/* The strings returned live in the instance until the next call that changes them. */
fmi3Status fmi3GetString(fmi3Instance instance, VRS, fmi3String values[], size_t nValues) {
  ENTER(GETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, STR, false))
    return fmi3Error;
  outputs(c);
  for (size_t k = 0; k < nValues; k++) values[k] = c->s[valueReferences[k]];
  return fmi3OK;
}
fmi3Status fmi3SetFloat64(fmi3Instance instance, VRS, const fmi3Float64 values[],
                          size_t nValues) {
  ENTER(SETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, F64, true))
    return fmi3Error;
  for (size_t k = 0; k < nValues; k++) c->f[valueReferences[k]] = values[k];
  return fmi3OK;
}
fmi3Status fmi3SetInt32(fmi3Instance instance, VRS, const fmi3Int32 values[], size_t nValues) {
  ENTER(SETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, I32, true))
    return fmi3Error;
  for (size_t k = 0; k < nValues; k++) c->i[valueReferences[k]] = values[k];
  return fmi3OK;
}
fmi3Status fmi3SetBoolean(fmi3Instance instance, VRS, const fmi3Boolean values[],
                          size_t nValues) {
  ENTER(SETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, BOOL, true))
    return fmi3Error;
  for (size_t k = 0; k < nValues; k++) c->b[valueReferences[k]] = values[k];
  return fmi3OK;
}
/* The strings are copied (the importer may free them after the call); all are checked first, so
   that a refused call changes nothing. */
fmi3Status fmi3SetString(fmi3Instance instance, VRS, const fmi3String values[], size_t nValues) {
  ENTER(SETTABLE);
  if (check(c, __func__, valueReferences, nValueReferences, values, nValues, STR, true))
    return fmi3Error;
  for (size_t k = 0; k < nValues; k++) {
    if (!values[k]) return fail(c, "fmi3SetString: values[%zu] is NULL", k);
    if (!memchr(values[k], '\0', STRLEN))
      return fail(c, "fmi3SetString: values[%zu] is longer than %d bytes", k, STRLEN - 1);
  }
  for (size_t k = 0; k < nValues; k++) strcpy(c->s[valueReferences[k]], values[k]);
  return fmi3OK;
}

/* The types of which the FMU has no variables: a call with value references names unknown
   variables; one without any is legal and does nothing. */
static fmi3Status no_variables(Inst *c, const char *f, const char *type,
                               const fmi3ValueReference vr[], size_t nvr, const void *values,
                               size_t nValues) {
  if (nvr > 0 && !vr) return fail(c, "%s: valueReferences is NULL", f);
  if (nValues > 0 && !values) return fail(c, "%s: values is NULL", f);
  if (nvr > 0) return fail(c, "%s: this FMU has no %s variables (value reference %u)", f, type,
                           (unsigned)vr[0]);
  if (nValues > 0) return fail(c, "%s: %zu values for no value references", f, nValues);
  return fmi3OK;
}
#define NO_GETTER(T, CT)                                                                         \
  fmi3Status fmi3Get##T(fmi3Instance instance, VRS, CT values[], size_t nValues) {               \
    ENTER(GETTABLE);                                                                             \
    return no_variables(c, __func__, #T, valueReferences, nValueReferences, values, nValues);    \
  }
#define NO_SETTER(T, CT)                                                                         \
  fmi3Status fmi3Set##T(fmi3Instance instance, VRS, const CT values[], size_t nValues) {         \
    ENTER(SETTABLE);                                                                             \
    return no_variables(c, __func__, #T, valueReferences, nValueReferences, values, nValues);    \
  }
NO_GETTER(Float32, fmi3Float32)
NO_GETTER(Int8, fmi3Int8)
NO_GETTER(UInt8, fmi3UInt8)
NO_GETTER(Int16, fmi3Int16)
NO_GETTER(UInt16, fmi3UInt16)
NO_GETTER(UInt32, fmi3UInt32)
NO_GETTER(Int64, fmi3Int64)
NO_GETTER(UInt64, fmi3UInt64)
NO_SETTER(Float32, fmi3Float32)
NO_SETTER(Int8, fmi3Int8)
NO_SETTER(UInt8, fmi3UInt8)
NO_SETTER(Int16, fmi3Int16)
NO_SETTER(UInt16, fmi3UInt16)
NO_SETTER(UInt32, fmi3UInt32)
NO_SETTER(Int64, fmi3Int64)
NO_SETTER(UInt64, fmi3UInt64)

fmi3Status fmi3GetBinary(fmi3Instance instance, VRS, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues) {
  ENTER(GETTABLE);
  if (nValues > 0 && !valueSizes) return fail(c, "fmi3GetBinary: valueSizes is NULL");
  return no_variables(c, __func__, "Binary", valueReferences, nValueReferences, values, nValues);
}
fmi3Status fmi3SetBinary(fmi3Instance instance, VRS, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
  ENTER(SETTABLE);
  if (nValues > 0 && !valueSizes) return fail(c, "fmi3SetBinary: valueSizes is NULL");
  return no_variables(c, __func__, "Binary", valueReferences, nValueReferences, values, nValues);
}

/* ---- What the FMU does not support: every call is an error that says why ---- */

#define UNSUPPORTED(why) return fail(c, "%s is not supported: %s", __func__, why)
#define NO_CLOCKS "this FMU has no clocks"

fmi3Status fmi3GetClock(fmi3Instance instance, VRS, fmi3Clock values[]) {
  (void)valueReferences; (void)nValueReferences; (void)values;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3SetClock(fmi3Instance instance, VRS, const fmi3Clock values[]) {
  (void)valueReferences; (void)nValueReferences; (void)values;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, VRS, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
  (void)valueReferences; (void)nValueReferences; (void)intervals; (void)qualifiers;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, VRS, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
  (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
  (void)qualifiers;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, VRS, fmi3Float64 shifts[]) {
  (void)valueReferences; (void)nValueReferences; (void)shifts;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, VRS, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
  (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, VRS, const fmi3Float64 intervals[]) {
  (void)valueReferences; (void)nValueReferences; (void)intervals;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, VRS, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
  (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, VRS, const fmi3Float64 shifts[]) {
  (void)valueReferences; (void)nValueReferences; (void)shifts;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, VRS, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
  (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
  ENTER(ANY);
  UNSUPPORTED(NO_CLOCKS);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
  (void)valueReference; (void)nDependencies;
  ENTER(ANY);
  UNSUPPORTED("providesPerElementDependencies is false");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
  (void)dependent; (void)elementIndicesOfDependent; (void)independents;
  (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
  ENTER(ANY);
  UNSUPPORTED("providesPerElementDependencies is false");
}

#define NO_STATE "canGetAndSetFMUState is false"
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
  (void)FMUState;
  ENTER(ANY);
  UNSUPPORTED(NO_STATE);
}
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
  (void)FMUState;
  ENTER(ANY);
  UNSUPPORTED(NO_STATE);
}
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
  (void)FMUState;
  ENTER(ANY);
  UNSUPPORTED(NO_STATE);
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size) {
  (void)FMUState; (void)size;
  ENTER(ANY);
  UNSUPPORTED("canSerializeFMUState is false");
}
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
  (void)FMUState; (void)serializedState; (void)size;
  ENTER(ANY);
  UNSUPPORTED("canSerializeFMUState is false");
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState) {
  (void)serializedState; (void)size; (void)FMUState;
  ENTER(ANY);
  UNSUPPORTED("canSerializeFMUState is false");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity) {
  (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed;
  (void)sensitivity; (void)nSensitivity;
  ENTER(ANY);
  UNSUPPORTED("providesDirectionalDerivatives is false");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
  (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed;
  (void)sensitivity; (void)nSensitivity;
  ENTER(ANY);
  UNSUPPORTED("providesAdjointDerivatives is false");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
  ENTER(ANY);
  UNSUPPORTED("this FMU has no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
  ENTER(ANY);
  UNSUPPORTED("this FMU has no structural parameters");
}

#define NO_EVENT_MODE "this FMU has no Event Mode (hasEventMode is false)"
fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
  ENTER(ANY);
  UNSUPPORTED(NO_EVENT_MODE);
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
  ENTER(ANY);
  UNSUPPORTED(NO_EVENT_MODE);
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
  (void)discreteStatesNeedUpdate; (void)terminateSimulation;
  (void)nominalsOfContinuousStatesChanged; (void)valuesOfContinuousStatesChanged;
  (void)nextEventTimeDefined; (void)nextEventTime;
  ENTER(ANY);
  UNSUPPORTED(NO_EVENT_MODE);
}
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
  ENTER(ANY);
  UNSUPPORTED(NO_EVENT_MODE);
}
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, VRS, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues) {
  (void)valueReferences; (void)nValueReferences; (void)orders; (void)values; (void)nValues;
  ENTER(ANY);
  UNSUPPORTED("maxOutputDerivativeOrder is 0");
}

/* Model Exchange and Scheduled Execution: an instance of this FMU is never of those types. */
#define NOT_ME UNSUPPORTED("a Model Exchange function, and this instance is Co-Simulation")
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
  (void)noSetFMUStatePriorToCurrentPoint; (void)enterEventMode; (void)terminateSimulation;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
  (void)time;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  (void)continuousStates; (void)nContinuousStates;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
  (void)derivatives; (void)nContinuousStates;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
  (void)eventIndicators; (void)nEventIndicators;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  (void)continuousStates; (void)nContinuousStates;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
  (void)nominals; (void)nContinuousStates;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
  (void)nEventIndicators;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
  (void)nContinuousStates;
  ENTER(ANY);
  NOT_ME;
}
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
  (void)clockReference; (void)activationTime;
  ENTER(ANY);
  UNSUPPORTED("a Scheduled Execution function, and this instance is Co-Simulation");
}

/* ---- Stepping ---- */

/* Compute from t to stop (= t + h); set the FMU's time to where it got. */
static fmi3Status step(Inst *c, double t, double stop, fmi3Boolean *terminate,
                       fmi3Boolean *early) {
  (void)terminate; (void)early;
#if defined(KIND_END3)
  if (c->i[VR_COUNT] == INT32_MAX) return fail(c, "fmi3DoStep: count overflows");
  c->i[VR_COUNT] += 1;
  double end = c->f[VR_END];
  if (end <= stop + tol(stop)) {
    /* Reached end_time in this step: stop there (or at once, if end_time is already past). */
    c->time = end < t ? t : (end < stop ? end : stop);
    c->ended = true;
    *terminate = true;
    say(c, fmi3OK, "end_time %g reached: the simulation ends at %g", end, c->time);
    return fmi3OK;
  }
#elif defined(KIND_EARLY3)
  double period = c->f[VR_PERIOD];
  double next = c->start_time + (double)c->next_event * period;
  if (c->early_return_allowed && next < stop - tol(stop)) {
    /* An event inside the step: return early at it. */
    if (c->i[VR_EVENTS] == INT32_MAX) return fail(c, "fmi3DoStep: events overflows");
    c->i[VR_EVENTS] += 1;
    c->f[VR_LAST] = next;
    c->next_event += 1;
    c->time = next > t ? next : t;
    *early = true;
    say(c, fmi3OK, "event at %g: returning early from the step %g..%g", next, t, stop);
    return fmi3OK;
  }
  /* Every event up to the step's end (within round-off) passed: events at start + k * period
     for k = next_event .. last. */
  double q = (stop + tol(stop) - c->start_time) / period;
  if (q >= 1e15) return fail(c, "fmi3DoStep: more than 1e15 events up to %g", stop);
  int64_t last = q < 0 ? -1 : (int64_t)q; /* q >= 0: the cast truncates, which is floor */
  if (last >= c->next_event) {
    int64_t n = last - c->next_event + 1;
    if (n > (int64_t)INT32_MAX - c->i[VR_EVENTS]) return fail(c, "fmi3DoStep: events overflows");
    c->i[VR_EVENTS] += (int32_t)n;
    c->f[VR_LAST] = c->start_time + (double)last * period;
    c->next_event = last + 1;
  }
#else
  (void)t;
#endif
  c->time = stop;
  return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
  ENTER(STEP_MODE);
  (void)noSetFMUStatePriorToCurrentPoint; /* no states kept for a rollback */
  double t = currentCommunicationPoint, h = communicationStepSize;
  if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
    return fail(c, "fmi3DoStep: an out-argument is NULL");
  if (!(h > 0.0)) return fail(c, "fmi3DoStep: communicationStepSize %g is not > 0", h);
  if (c->ended)
    return fail(c, "fmi3DoStep: the simulation ended at %g (terminateSimulation was returned)",
                c->time);
  if (!(absd(t - c->time) <= tol(c->time)))
    return fail(c, "fmi3DoStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t,
                c->time);
  double stop = t + h;
  if (c->stop_defined && stop > c->stop_time + tol(c->stop_time))
    return fail(c, "fmi3DoStep: the step to %.17g passes stopTime %.17g", stop, c->stop_time);
  *eventHandlingNeeded = false; /* eventModeUsed is false */
  *terminateSimulation = false;
  *earlyReturn = false;
  if (step(c, t, stop, terminateSimulation, earlyReturn) != fmi3OK) return fmi3Error;
  *lastSuccessfulTime = c->time;
  outputs(c);
  return fmi3OK;
}
