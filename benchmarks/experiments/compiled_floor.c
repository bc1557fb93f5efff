/* What the closed loop's per-step work costs in compiled code: an experiment for the question of
 * issue 5 (can the controller cost <= 1 physics step?), not part of contourwalk.
 *
 * Replays a recorded closed-loop run (ctrl of every step, the weld switches) through MuJoCo:
 *   mode 0: mj_step1 + mj_step2 only (physics alone);
 *   mode 1: the same, and between the two the work of contourwalk's controller and loop done in C:
 *           the 3 mj_jacSite + 3 mj_jacDot calls, the products of the same sizes as the fast path's
 *           (GG q̇ 47x17, T G 17x25x17, T W 17x25x3, K lin 28x51, λᵀ J_st 6x17), a 17x17 LU solve
 *           with partial pivoting, mj_mulM, and after mj_step2 mj_getState, mj_rnePostConstraint and
 *           a 92-element gather.  The results are not applied (the recorded ctrl is), so both modes
 *           integrate the same trajectory.
 * Built and run by compiled_floor.py (gcc against the MuJoCo wheel's headers and library).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>
#include <mujoco/mujoco.h>

static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }

static void matmul(double* c, const double* a, const double* b, int n, int k, int m) {
  for (int i = 0; i < n; i++) for (int j = 0; j < m; j++) {
    double s = 0; for (int l = 0; l < k; l++) s += a[i*k+l] * b[l*m+j]; c[i*m+j] = s; }
}
static void matvec(double* y, const double* a, const double* x, int n, int k) {
  for (int i = 0; i < n; i++) { double s = 0; for (int l = 0; l < k; l++) s += a[i*k+l] * x[l]; y[i] = s; }
}
static int lu_solve(double* A, double* b, int n) {  /* in place, partial pivoting; b becomes x */
  for (int c = 0; c < n; c++) {
    int p = c; double best = fabs(A[c*n+c]);
    for (int r = c+1; r < n; r++) if (fabs(A[r*n+c]) > best) { best = fabs(A[r*n+c]); p = r; }
    if (best == 0) return 1;
    if (p != c) { for (int j = 0; j < n; j++) { double t = A[c*n+j]; A[c*n+j] = A[p*n+j]; A[p*n+j] = t; }
                  double t = b[c]; b[c] = b[p]; b[p] = t; }
    for (int r = c+1; r < n; r++) { double f = A[r*n+c] / A[c*n+c]; A[r*n+c] = f;
      for (int j = c+1; j < n; j++) A[r*n+j] -= f * A[c*n+j];
      b[r] -= f * b[c]; }
  }
  for (int r = n-1; r >= 0; r--) { double s = b[r]; for (int j = r+1; j < n; j++) s -= A[r*n+j] * b[j]; b[r] = s / A[r*n+r]; }
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 5) { fprintf(stderr, "usage: compiled_floor model.mjb run.bin mode reps\n"); return 2; }
  mjModel* m = mj_loadModel(argv[1], NULL);
  if (!m) { fprintf(stderr, "cannot load %s\n", argv[1]); return 2; }
  FILE* f = fopen(argv[2], "rb");
  int n, nev, sites[6], bodies[3];  /* sites: tt, sole L, sole R, ...; bodies: trunk, foot L, foot R */
  if (fread(&n, 4, 1, f) != 1 || fread(&nev, 4, 1, f) != 1 || fread(sites, 4, 6, f) != 6 || fread(bodies, 4, 3, f) != 3) return 2;
  double* q0 = malloc(sizeof(double) * (m->nq + m->nv + m->neq + 7 * m->nmocap));
  if (fread(q0, sizeof(double), m->nq + m->nv + m->neq + 7 * m->nmocap, f) == 0) return 2;
  double* u = malloc(sizeof(double) * n * m->nu);
  if (fread(u, sizeof(double), (size_t)n * m->nu, f) != (size_t)n * m->nu) return 2;
  int* ev_step = malloc(4 * (nev + 1)); double* ev = malloc(sizeof(double) * (nev + 1) * (m->neq + 7 * m->nmocap));
  for (int e = 0; e < nev; e++) {
    if (fread(ev_step + e, 4, 1, f) != 1 || fread(ev + e * (m->neq + 7 * m->nmocap), sizeof(double), m->neq + 7 * m->nmocap, f) == 0) return 2;
  }
  fclose(f);
  int mode = atoi(argv[3]), reps = atoi(argv[4]), nv = m->nv;
  double GG[47*17], w[47], T[17*25], Gx[25*17], A[17*17], W[25*3], lin[17*3], K[28*51], vb[28], lam[6], JtL[17];
  double tau[17], x[17], state[200], raw[92], sink = 0;
  for (int i = 0; i < 17*25; i++) T[i] = 0.01 * (i % 7 + 1);
  for (int i = 0; i < 28*51; i++) K[i] = 0.001 * (i % 5);
  mjData* d = mj_makeData(m);
  double best = 1e9;
  for (int r = 0; r < reps; r++) {
    mj_resetData(m, d);
    int k = 0;
    mju_copy(d->qpos, q0, m->nq); mju_copy(d->qvel, q0 + m->nq, nv);
    for (int j = 0; j < m->neq; j++) d->eq_active[j] = (mjtByte)q0[m->nq + nv + j];
    mju_copy(d->mocap_pos, q0 + m->nq + nv + m->neq, 3 * m->nmocap);
    mju_copy(d->mocap_quat, q0 + m->nq + nv + m->neq + 3 * m->nmocap, 4 * m->nmocap);
    double t0 = now();
    for (int i = 0; i < n; i++) {
      while (k < nev && ev_step[k] == i) {
        double* e = ev + k * (m->neq + 7 * m->nmocap);
        for (int j = 0; j < m->neq; j++) d->eq_active[j] = (mjtByte)e[j];
        mju_copy(d->mocap_pos, e + m->neq, 3 * m->nmocap); mju_copy(d->mocap_quat, e + m->neq + 3 * m->nmocap, 4 * m->nmocap);
        k++;
      }
      mj_step1(m, d);
      if (mode == 1) {
        for (int s = 0; s < 3; s++) mj_jacSite(m, d, GG + 17 * 3 * s, s ? GG + 17 * (9 + 3 * s) : NULL, sites[s]);
        for (int s = 0; s < 3; s++) mj_jacDot(m, d, GG + 17 * (25 + 3 * s), s ? GG + 17 * (34 + 3 * s) : NULL,
                                               d->site_xpos + 3 * sites[s], bodies[s]);
        matvec(w, GG, d->qvel, 47, 17);
        memcpy(Gx, GG, sizeof(double) * 22 * 17);
        matmul(A, T, Gx, 17, 25, 17);
        for (int j = 0; j < 25; j++) { W[3*j] = j == 24; W[3*j+1] = j < 22 ? w[j] : j == 22; W[3*j+2] = j < 22 ? w[25+j] : j == 23; }
        matmul(lin, T, W, 17, 25, 3);
        matvec(vb, K, lin, 28, 51);
        memcpy(x, vb + 11, sizeof(double) * 17);
        double LU[17*17]; memcpy(LU, A, sizeof(LU));
        for (int j = 0; j < 17; j++) LU[j*17+j] += 1.0;  /* (the stand-in matrix kept regular) */
        lu_solve(LU, x, 17);
        mj_mulM(m, d, tau, x);
        for (int j = 0; j < 6; j++) lam[j] = tau[j] + d->qfrc_bias[j];
        for (int j = 0; j < 17; j++) { double s = 0; for (int l = 0; l < 6; l++) s += lam[l] * A[l*17+j]; JtL[j] = s; }
        sink += JtL[7] + x[3];
        mj_getState(m, d, state, mjSTATE_TIME | mjSTATE_QPOS | mjSTATE_QVEL | mjSTATE_CTRL);
      }
      mju_copy(d->ctrl, u + (size_t)i * m->nu, m->nu);
      mj_step2(m, d);
      if (mode == 1) {
        mj_rnePostConstraint(m, d);
        for (int j = 0; j < 92; j++) raw[j] = d->xpos[(j * 7) % (3 * m->nbody)];
        sink += raw[5];
      }
    }
    double dt = (now() - t0) / n;
    if (dt < best) best = dt;
  }
  printf("%.3f %.6g %.9g\n", best * 1e6, sink, d->qpos[0]);
  mj_deleteData(d); mj_deleteModel(m);
  return 0;
}
