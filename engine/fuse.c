/* sprung — engine/fuse.c: the fusion plan both backends share. A body welded to its parent by
 * a fixed joint moves as one rigid body with the nearest body above it that has a DOF (or the
 * root): its group. The plan, computed once per model at compile, gives each body its group's
 * first body (the head), its pose in the head's frame, and at the head the group's mass, COM and
 * inertia (parallel-axis theorem). A backend then carries one body per group; the model keeps
 * every body, so names, frames, meshes and contact points stay, and their world poses follow
 * from the head's pose and the constant member pose. */
#include <string.h>

#include "internal.h"
#include "mathx.h"

void spr__fuse_plan(sprModel* m) {
  struct sprModelPriv* P = m->priv;
  const int nb = m->nbody;
  int* group = P->fuse_group;
  double *Rg = P->fuse_rot, *pg = P->fuse_pos;
  P->nfuse = 0;
  for (int i = 0; i < nb; i++) {
    const int pa = m->body_parent[i];
    const int head = i == 0 || m->jnt_nv[i] > 0;
    group[i] = head ? i : group[pa];
    P->fuse_members[i] = 0;
    if (head) {
      m3_identity(Rg + 9 * i);
      v3_set(pg + 3 * i, 0, 0, 0);
    } else {
      double t[3];
      m3_mul(Rg + 9 * i, Rg + 9 * pa, m->jnt_rot + 9 * i);
      m3_mulv(t, Rg + 9 * pa, m->jnt_pos + 3 * i);
      v3_add(pg + 3 * i, pg + 3 * pa, t);
      P->fuse_members[group[i]]++;
      P->nfuse++;
    }
  }
  // a group of one keeps its body's own numbers, bit for bit
  for (int g = 0; g < nb; g++) {
    P->fuse_mass[g] = group[g] == g ? m->body_mass[g] : 0.0;
    if (group[g] == g && P->fuse_members[g] == 0) {
      v3_copy(P->fuse_com + 3 * g, m->body_com + 3 * g);
      memcpy(P->fuse_inertia + 9 * g, m->body_inertia + 9 * g, 9 * sizeof(double));
    } else {
      v3_set(P->fuse_com + 3 * g, 0, 0, 0);
      memset(P->fuse_inertia + 9 * g, 0, 9 * sizeof(double));
    }
  }
  if (P->nfuse == 0) return;
  // the merged groups: mass and first moment, then the inertia about the group COM
  for (int i = 0; i < nb; i++) {
    const int g = group[i];
    if (P->fuse_members[g] == 0) continue;
    double c[3];
    m3_mulv(c, Rg + 9 * i, m->body_com + 3 * i);
    v3_add(c, c, pg + 3 * i);
    if (i != g) P->fuse_mass[g] += m->body_mass[i];
    v3_addscl(P->fuse_com + 3 * g, c, m->body_mass[i]);
  }
  for (int g = 0; g < nb; g++) {
    if (group[g] != g || P->fuse_members[g] == 0) continue;
    if (P->fuse_mass[g] > 0)
      v3_scale(P->fuse_com + 3 * g, P->fuse_com + 3 * g, 1.0 / P->fuse_mass[g]);
    else
      v3_copy(P->fuse_com + 3 * g, m->body_com + 3 * g); // massless: any point will do
  }
  for (int i = 0; i < nb; i++) {
    const int g = group[i];
    if (P->fuse_members[g] == 0) continue;
    double c[3], d[3], RI[9], Ii[9];
    m3_mulv(c, Rg + 9 * i, m->body_com + 3 * i);
    v3_add(c, c, pg + 3 * i);
    v3_sub(d, c, P->fuse_com + 3 * g);
    m3_mul(RI, Rg + 9 * i, m->body_inertia + 9 * i);
    m3_mult(Ii, RI, Rg + 9 * i);
    const double mi = m->body_mass[i], dd = v3_dot(d, d);
    double* I = P->fuse_inertia + 9 * g;
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < 3; k++) I[3 * r + k] += Ii[3 * r + k] + mi * ((r == k ? dd : 0.0) - d[r] * d[k]);
  }
  // exactly symmetric (Bullet diagonalises it)
  for (int g = 0; g < nb; g++) {
    if (group[g] != g || P->fuse_members[g] == 0) continue;
    double* I = P->fuse_inertia + 9 * g;
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < r; k++) I[3 * r + k] = I[3 * k + r] = 0.5 * (I[3 * r + k] + I[3 * k + r]);
  }
}
