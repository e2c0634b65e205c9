/* Solves two small LCPs through the C ABI of lcp-capi, shows how bad
 * input is reported, and, given a file, solves a Siconos LCP file.
 * Build (from the repository root):
 *   cargo build --release -p lcp-capi
 *   cc lcp-capi/examples/solve.c -Ilcp-capi/include \
 *      target/release/liblcp_capi.a -lm -lpthread -ldl -o solve
 *   ./solve [lcp/tests/data/siconos/lcp_deudeu.dat]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "lcpsolve.h"

static void print_vector(const char *label, const double *v, size_t n) {
  printf(" %s=", label);
  for (size_t i = 0; i < n; i++) printf(i ? ",%.17g" : "%.17g", v[i]);
}

/* Reads a Siconos file (size first, then the data) and solves it. */
static int solve_file(const char *path) {
  size_t n = 0;
  if (lcp_read_siconos(path, &n, NULL, NULL, 0) != LCP_OK) {
    printf("file error=%s\n", lcp_last_error());
    return 1;
  }
  double *m = malloc(n * n * sizeof *m);
  double *q = malloc(n * sizeof *q);
  double *z = malloc(n * sizeof *z);
  if (!m || !q || !z) return 1;
  int status = lcp_read_siconos(path, &n, m, q, n);
  if (status == LCP_OK) {
    LcpResult r = {0};
    r.z = z;
    status = lcp_solve(n, m, q, NULL, &r);
    printf("file n=%zu status=%s method=%s residual=%g", n,
           lcp_status_name(status), r.method, r.residual);
    print_vector("z", z, n);
    printf("\n");
  } else {
    printf("file error=%s\n", lcp_last_error());
  }
  free(m);
  free(q);
  free(z);
  return 0;
}

int main(int argc, char **argv) {
  printf("version %s\n", lcp_version());

  /* 2x2, default options (NULL): z = (4/3, 7/3), w = 0. */
  double m2[4] = {2, 1, 1, 2}; /* row-major */
  double q2[2] = {-5, -6};
  double z2[2], w2[2];
  LcpResult r = {0};
  r.z = z2;
  r.w = w2;
  int status = lcp_solve(2, m2, q2, NULL, &r);
  printf("2x2 status=%s method=%s", lcp_status_name(status), r.method);
  print_vector("z", z2, 2);
  print_vector("w", w2, 2);
  printf(" residual=%g\n", r.residual);

  /* 3x3 with Lemke and a tolerance: z = (0.25, 0, 0.75). */
  double m3[9] = {4, 1, 0, 1, 4, 1, 0, 1, 4};
  double q3[3] = {-1, 2, -3};
  double z3[3];
  LcpOptions options = {0};
  options.method = LCP_METHOD_LEMKE;
  options.tolerance = 1e-10;
  LcpResult r3 = {0};
  r3.z = z3; /* w not wanted: r3.w stays NULL */
  status = lcp_solve(3, m3, q3, &options, &r3);
  printf("3x3 status=%s method=%s pivots=%zu", lcp_status_name(status),
         r3.method, r3.pivots);
  print_vector("z", z3, 3);
  printf("\n");

  /* Bad input: a NaN in q, an unknown method, a NULL result. */
  double q_nan[2] = {-5, NAN};
  status = lcp_solve(2, m2, q_nan, NULL, &r);
  printf("nan status=%s code=%d error=%s\n", lcp_status_name(status), status,
         lcp_last_error());
  options.method = 42;
  status = lcp_solve(2, m2, q2, &options, &r);
  printf("method42 status=%s error=%s\n", lcp_status_name(status),
         lcp_last_error());
  status = lcp_solve(2, m2, q2, NULL, NULL);
  printf("null status=%s error=%s\n", lcp_status_name(status),
         lcp_last_error());
  if (argc > 1) return solve_file(argv[1]);
  return 0;
}
