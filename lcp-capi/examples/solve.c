/* Solves two small LCPs through the C ABI of lcp-capi, then shows how bad
 * input is reported. Build (from the repository root):
 *   cargo build --release -p lcp-capi
 *   cc lcp-capi/examples/solve.c -Ilcp-capi/include \
 *      target/release/liblcp_capi.a -lm -lpthread -ldl -o solve
 *   ./solve
 */
#include <math.h>
#include <stdio.h>

#include "lcp.h"

static void print_vector(const char *label, const double *v, size_t n) {
  printf(" %s=", label);
  for (size_t i = 0; i < n; i++) printf(i ? ",%.17g" : "%.17g", v[i]);
}

int main(void) {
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
  return 0;
}
