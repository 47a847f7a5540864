/* The fmi2CallbackLogger the master hands to FMUs: formats the printf-style message with its
 * arguments and passes the finished text to the Rust side. Stable Rust cannot define a C variadic
 * function, hence this shim. The types are spelled out to match fmi2FunctionTypes.h. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void cosim_log_sink(void *env, const char *instance, int status, const char *category,
                           const char *message);

void cosim_logger(void *env, const char *instance, int status, const char *category,
                  const char *format, ...) {
    char small[512];
    va_list args;
    if (format == NULL) {
        cosim_log_sink(env, instance, status, category, "(null message)");
        return;
    }
    va_start(args, format);
    int n = vsnprintf(small, sizeof small, format, args);
    va_end(args);
    if (n < 0) {
        cosim_log_sink(env, instance, status, category, "(message could not be formatted)");
        return;
    }
    if ((size_t)n < sizeof small) {
        cosim_log_sink(env, instance, status, category, small);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (big == NULL) {
        cosim_log_sink(env, instance, status, category, small);
        return;
    }
    va_start(args, format);
    vsnprintf(big, (size_t)n + 1, format, args);
    va_end(args);
    cosim_log_sink(env, instance, status, category, big);
    free(big);
}
