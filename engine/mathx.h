/* sprung — engine/mathx.h: small dense vector, rotation and matrix helpers (private).
 * Rotations are 3x3 row-major arrays; quaternions are (w, x, y, z). */
#ifndef SPRUNG_MATHX_H
#define SPRUNG_MATHX_H

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static inline void v3_set(double* o, double x, double y, double z) {
  o[0] = x;
  o[1] = y;
  o[2] = z;
}
static inline void v3_copy(double* o, const double* a) {
  o[0] = a[0];
  o[1] = a[1];
  o[2] = a[2];
}
static inline void v3_add(double* o, const double* a, const double* b) {
  o[0] = a[0] + b[0];
  o[1] = a[1] + b[1];
  o[2] = a[2] + b[2];
}
static inline void v3_sub(double* o, const double* a, const double* b) {
  o[0] = a[0] - b[0];
  o[1] = a[1] - b[1];
  o[2] = a[2] - b[2];
}
static inline void v3_scale(double* o, const double* a, double s) {
  o[0] = a[0] * s;
  o[1] = a[1] * s;
  o[2] = a[2] * s;
}
static inline void v3_addscl(double* o, const double* a, double s) {
  o[0] += a[0] * s;
  o[1] += a[1] * s;
  o[2] += a[2] * s;
}
static inline double v3_dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double v3_norm(const double* a) { return sqrt(v3_dot(a, a)); }
static inline void v3_cross(double* o, const double* a, const double* b) {
  double t0 = a[1] * b[2] - a[2] * b[1], t1 = a[2] * b[0] - a[0] * b[2], t2 = a[0] * b[1] - a[1] * b[0];
  o[0] = t0;
  o[1] = t1;
  o[2] = t2;
}
static inline int v3_finite(const double* a) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }

// o = R a
static inline void m3_mulv(double* o, const double* R, const double* a) {
  double t0 = R[0] * a[0] + R[1] * a[1] + R[2] * a[2];
  double t1 = R[3] * a[0] + R[4] * a[1] + R[5] * a[2];
  double t2 = R[6] * a[0] + R[7] * a[1] + R[8] * a[2];
  o[0] = t0;
  o[1] = t1;
  o[2] = t2;
}
// o = R^T a
static inline void m3_tmulv(double* o, const double* R, const double* a) {
  double t0 = R[0] * a[0] + R[3] * a[1] + R[6] * a[2];
  double t1 = R[1] * a[0] + R[4] * a[1] + R[7] * a[2];
  double t2 = R[2] * a[0] + R[5] * a[1] + R[8] * a[2];
  o[0] = t0;
  o[1] = t1;
  o[2] = t2;
}
// o = A B (o may not alias)
static inline void m3_mul(double* o, const double* A, const double* B) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) o[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}
// o = A^T B
static inline void m3_tmul(double* o, const double* A, const double* B) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) o[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
}
// o = A B^T
static inline void m3_mult(double* o, const double* A, const double* B) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      o[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}
static inline void m3_identity(double* R) {
  memset(R, 0, 9 * sizeof(double));
  R[0] = R[4] = R[8] = 1.0;
}
static inline void m3_transpose(double* o, const double* R) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) o[3 * i + j] = R[3 * j + i];
}

// URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)
static inline void m3_from_rpy(double* R, const double* rpy) {
  double cr = cos(rpy[0]), sr = sin(rpy[0]), cp = cos(rpy[1]), sp = sin(rpy[1]);
  double cy = cos(rpy[2]), sy = sin(rpy[2]);
  R[0] = cy * cp;
  R[1] = cy * sp * sr - sy * cr;
  R[2] = cy * sp * cr + sy * sr;
  R[3] = sy * cp;
  R[4] = sy * sp * sr + cy * cr;
  R[5] = sy * sp * cr - cy * sr;
  R[6] = -sp;
  R[7] = cp * sr;
  R[8] = cp * cr;
}

// rotation by angle about a unit axis (Rodrigues)
static inline void m3_from_axis_angle(double* R, const double* a, double ang) {
  double c = cos(ang), s = sin(ang), t = 1.0 - c;
  double x = a[0], y = a[1], z = a[2];
  R[0] = t * x * x + c;
  R[1] = t * x * y - s * z;
  R[2] = t * x * z + s * y;
  R[3] = t * x * y + s * z;
  R[4] = t * y * y + c;
  R[5] = t * y * z - s * x;
  R[6] = t * x * z - s * y;
  R[7] = t * y * z + s * x;
  R[8] = t * z * z + c;
}

static inline void quat_to_m3(double* R, const double* q) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z);
  R[1] = 2 * (x * y - w * z);
  R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);
  R[4] = 1 - 2 * (x * x + z * z);
  R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);
  R[7] = 2 * (y * z + w * x);
  R[8] = 1 - 2 * (x * x + y * y);
}

// Shepperd's method, robust for all rotations
static inline void m3_to_quat(double* q, const double* R) {
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = sqrt(tr + 1.0) * 2;
    q[0] = 0.25 * s;
    q[1] = (R[7] - R[5]) / s;
    q[2] = (R[2] - R[6]) / s;
    q[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = sqrt(1.0 + R[0] - R[4] - R[8]) * 2;
    q[0] = (R[7] - R[5]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[1] + R[3]) / s;
    q[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = sqrt(1.0 + R[4] - R[0] - R[8]) * 2;
    q[0] = (R[2] - R[6]) / s;
    q[1] = (R[1] + R[3]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[5] + R[7]) / s;
  } else {
    double s = sqrt(1.0 + R[8] - R[0] - R[4]) * 2;
    q[0] = (R[3] - R[1]) / s;
    q[1] = (R[2] + R[6]) / s;
    q[2] = (R[5] + R[7]) / s;
    q[3] = 0.25 * s;
  }
}

static inline void quat_mul(double* o, const double* a, const double* b) {
  double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  o[0] = w;
  o[1] = x;
  o[2] = y;
  o[3] = z;
}

static inline void quat_normalize(double* q) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0) {
    q[0] /= n;
    q[1] /= n;
    q[2] /= n;
    q[3] /= n;
  }
}

// q <- exp(w h / 2) q for a world-frame angular velocity w
static inline void quat_integrate_world(double* q, const double* w, double h) {
  double th = v3_norm(w) * h;
  double dq[4];
  if (th < 1e-12) {
    dq[0] = 1.0;
    dq[1] = 0.5 * h * w[0];
    dq[2] = 0.5 * h * w[1];
    dq[3] = 0.5 * h * w[2];
  } else {
    double s = sin(0.5 * th) / v3_norm(w);
    dq[0] = cos(0.5 * th);
    dq[1] = s * w[0];
    dq[2] = s * w[1];
    dq[3] = s * w[2];
  }
  double r[4];
  quat_mul(r, dq, q);
  quat_normalize(r);
  memcpy(q, r, sizeof r);
}

// eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi: A = V diag(l) V^T,
// the columns of V (row-major) are the eigenvectors; V is a proper rotation
static inline void m3_sym_eig(const double* A, double* l, double* V) {
  double a[9];
  memcpy(a, A, sizeof a);
  m3_identity(V);
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
    if (off < 1e-30 * (a[0] * a[0] + a[4] * a[4] + a[8] * a[8]) || off == 0.0) break;
    static const int P[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 3; k++) {
      int p = P[k][0], q = P[k][1];
      double apq = a[3 * p + q];
      if (fabs(apq) < 1e-300) continue;
      double theta = (a[3 * q + q] - a[3 * p + p]) / (2 * apq);
      double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
      double c = 1 / sqrt(t * t + 1), s = t * c;
      for (int r = 0; r < 3; r++) { // a <- a J
        double arp = a[3 * r + p], arq = a[3 * r + q];
        a[3 * r + p] = c * arp - s * arq;
        a[3 * r + q] = s * arp + c * arq;
      }
      for (int r = 0; r < 3; r++) { // a <- J^T a
        double apr = a[3 * p + r], aqr = a[3 * q + r];
        a[3 * p + r] = c * apr - s * aqr;
        a[3 * q + r] = s * apr + c * aqr;
      }
      for (int r = 0; r < 3; r++) { // V <- V J
        double vrp = V[3 * r + p], vrq = V[3 * r + q];
        V[3 * r + p] = c * vrp - s * vrq;
        V[3 * r + q] = s * vrp + c * vrq;
      }
    }
  }
  l[0] = a[0];
  l[1] = a[4];
  l[2] = a[8];
  // make V a proper rotation
  double det =
      V[0] * (V[4] * V[8] - V[5] * V[7]) - V[1] * (V[3] * V[8] - V[5] * V[6]) + V[2] * (V[3] * V[7] - V[4] * V[6]);
  if (det < 0) {
    V[2] = -V[2];
    V[5] = -V[5];
    V[8] = -V[8];
  }
}

// solve A x = b in place by Gaussian elimination with partial pivoting (A n x n row-major,
// destroyed). Returns 0 on success, -1 if singular.
static inline int lin_solve(double* A, double* b, int n) {
  for (int c = 0; c < n; c++) {
    int p = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(A[r * n + c]) > fabs(A[p * n + c])) p = r;
    if (fabs(A[p * n + c]) < 1e-300) return -1;
    if (p != c) {
      for (int k = 0; k < n; k++) {
        double t = A[c * n + k];
        A[c * n + k] = A[p * n + k];
        A[p * n + k] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = A[r * n + c] / A[c * n + c];
      if (f == 0.0) continue;
      for (int k = c; k < n; k++) A[r * n + k] -= f * A[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; r--) {
    double sum = b[r];
    for (int k = r + 1; k < n; k++) sum -= A[r * n + k] * b[k];
    b[r] = sum / A[r * n + r];
  }
  return 0;
}

#endif
