/* The paper's Tables 1-2 indices, eqs. (37)-(38), as src/core/metrics.rs computes them:
 * RMSE = sqrt(sum(e^2) / n) and IAE = sum(|e|) * dt over the samples e_k, summed in order.
 * Shared by examples/c/closed_loop.c and examples/wine/master.c. */
#ifndef QF_METRICS_H
#define QF_METRICS_H

#include <math.h>
#include <stddef.h>
#include <stdio.h>

/* Axes of the tables: x, y, z, psi. */
#define QF_AXES 4
static const char *const QF_AXIS_NAMES[QF_AXES] = {"x", "y", "z", "psi"};

static inline void qf_table_metrics(double *const e[QF_AXES], size_t n, double dt,
                                    double rmse[QF_AXES], double iae[QF_AXES]) {
    for (size_t a = 0; a < QF_AXES; a++) {
        double sq = 0.0, ab = 0.0;
        for (size_t k = 0; k < n; k++) {
            sq += e[a][k] * e[a][k];
            ab += fabs(e[a][k]);
        }
        rmse[a] = n > 0 ? sqrt(sq / (double)n) : 0.0;
        iae[a] = ab * dt;
    }
}

/* One controller's entry of the JSON document {"PPASMC": {"rmse": [..], "iae": [..]}, ...}
 * (axis order x, y, z, psi; 17 significant digits, so every double round-trips). */
static inline void qf_print_metrics(FILE *f, const char *controller, int first,
                                    const double rmse[QF_AXES], const double iae[QF_AXES]) {
    fprintf(f, "%s\n  \"%s\": {\"rmse\": [", first ? "{" : ",", controller);
    for (int a = 0; a < QF_AXES; a++) fprintf(f, "%s%.17g", a ? ", " : "", rmse[a]);
    fprintf(f, "], \"iae\": [");
    for (int a = 0; a < QF_AXES; a++) fprintf(f, "%s%.17g", a ? ", " : "", iae[a]);
    fprintf(f, "]}");
}

#endif /* QF_METRICS_H */
