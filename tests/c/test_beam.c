/* The structure's C contract as the aero, flutter and UVLM areas use it:
 * phi layout (6 DOF per node, constrained DOF zero), tt_struct_attach by
 * beam or node name, tt_modes_point on beams and nodes, and the quadratic
 * components' rigid-arm term. */
#include <math.h>
#include <string.h>
#include "structure/structure.h"
#include "tap.h"

int main(void)
{
    tt_err err;
    tt_struct *st = tt_struct_alloc();
    tt_beam_def fin = { .name = "fin", .from = { 0.5, 0, 0 }, .to = { 0.5, 0, 6 }, .elements = 6,
                        .EA = INFINITY, .GJ = 1e6, .EI_flap = 1e7, .EI_chord = INFINITY,
                        .chord_axis = { 1, 0, 0 }, .mass = 35, .inertia = 8, .cg = 0.2 };
    tap_ok(tt_struct_add_beam(st, &fin, &err) == TT_OK, "fin beam added");
    int root = tt_struct_find_node(st, "fin.root", &err), tip = tt_struct_find_node(st, "fin.tip", &err);
    tap_ok(root == 0 && tip == 6 && tt_struct_find_node(st, "fin.3", &err) == 3, "node names resolve");
    tap_ok(tt_struct_find_node(st, "fin.7", &err) < 0 && strstr(err.msg, "fin.7"), "unknown node named: %s", err.msg);
    double J[6] = { 1493.3, 52.8, 1546.1, 0, 0, 0 }, cg[3] = { 0.2, 0, 0 };
    tap_ok(tt_struct_add_mass(st, tip, 280, J, cg, &err) == TT_OK, "tip mass added");
    tap_ok(tt_struct_clamp(st, root, 63, &err) == TT_OK, "root clamped");

    tt_modes *md = NULL;
    int rc = tt_modes_compute(st, 3, &md, &err);
    tap_ok(rc == TT_OK && md && md->n == 3 && md->nnodes == 7, "three modes of a 7-node structure");
    if (!md) return tap_done();
    tap_ok(md->phi->rows == 42 && md->phi->cols == 3, "phi is 6*nnodes x n");
    int zero = 1;
    for (int k = 0; k < 6; k++)
        for (int j = 0; j < 3; j++) zero &= TT_AT(md->phi, k, j) == 0;
    tap_ok(zero, "clamped root DOF are zero in phi");
    tap_near(md->freq[0], 1.635, 0.015, "first mode %.4f Hz", md->freq[0]);
    tap_near(md->omega[0], 2 * M_PI * md->freq[0], 1e-12, "omega = 2 pi f");
    tap_near(md->genmass[0], 1.0, 1e-9, "mass-normalised");

    tt_attach ab, an, none = { TT_ATTACH_NONE, 0 };
    tap_ok(tt_struct_attach(st, "fin", &ab, &err) == TT_OK && ab.kind == TT_ATTACH_BEAM && ab.id == 0,
           "attach to the beam by name");
    tap_ok(tt_struct_attach(st, "fin.tip", &an, &err) == TT_OK && an.kind == TT_ATTACH_NODE && an.id == tip,
           "attach to a node by name");
    tap_ok(tt_struct_attach(st, "htp", &an, &err) != TT_OK && strstr(err.msg, "htp"), "unknown attach named");
    tt_struct_attach(st, "fin.tip", &an, &err);

    /* At a node, the beam interpolation equals the node's own motion. */
    double p[3] = { 0.5, 0, 3 }, u[3], th[3];
    tt_modes_point(st, md, 1, ab, p, u, th, &err);
    tap_near(u[1], TT_AT(md->phi, 6 * 3 + 1, 1), 1e-12, "beam point at node 3: uy equals phi");
    tap_near(th[0], TT_AT(md->phi, 6 * 3 + 3, 1), 1e-12, "beam point at node 3: rx equals phi");
    /* An HTP point on the tip node: u = u_tip + theta_tip x d. */
    double q[3] = { 1.5, 4, 6 }, d[3] = { 1.0, 4, 0 };
    tt_modes_point(st, md, 0, an, q, u, th, &err);
    const double *nt = &TT_AT(md->phi, 6 * tip, 0);
    double want = nt[2] + nt[3] * d[1] - nt[4] * d[0];
    tap_near(u[2], want, 1e-12, "rigid arm from the tip node (uz)");
    tt_modes_point(st, md, 0, none, q, u, th, &err);
    tap_ok(u[0] == 0 && u[1] == 0 && u[2] == 0 && th[0] == 0, "a fixed point does not move");
    tap_ok(tt_modes_point(st, md, 3, ab, p, u, th, &err) == TT_EINVAL, "mode index checked");

    /* Quadratic: point minus node is the symmetric rigid-arm term. */
    double psq[3], psn[3];
    tt_modes_quadratic(st, md, 0, 1, an, q, psq, &err);
    double pt[3] = { 0.5, 0, 6 };
    tt_modes_quadratic(st, md, 0, 1, an, pt, psn, &err);
    const double *ti = &TT_AT(md->phi, 6 * tip + 3, 0), *tj = &TT_AT(md->phi, 6 * tip + 3, 1);
    /* 1/2 [ti x (tj x d) + tj x (ti x d)] = 1/2 [tj (ti.d) + ti (tj.d)] - (ti.tj) d */
    double tid = ti[0] * d[0] + ti[1] * d[1] + ti[2] * d[2], tjd = tj[0] * d[0] + tj[1] * d[1] + tj[2] * d[2];
    double tij = ti[0] * tj[0] + ti[1] * tj[1] + ti[2] * tj[2];
    int ok = 1;
    for (int k = 0; k < 3; k++) {
        double w = 0.5 * (tj[k] * tid + ti[k] * tjd) - tij * d[k];
        ok = ok && fabs(psq[k] - psn[k] - w) <= 1e-12 * (fabs(w) + 1e-3);
    }
    tap_ok(ok, "quadratic rigid-arm term");
    double p11[3];
    tt_modes_quadratic(st, md, 1, 1, an, pt, p11, &err);
    tap_ok(p11[2] < 0, "the fin tip drops when the fin bends (foreshortening)");

    /* Editing the structure invalidates the modes. */
    tt_struct_add_mass(st, 3, 1.0, J, cg, &err);
    tap_ok(tt_modes_point(st, md, 0, ab, p, u, th, &err) == TT_EINVAL, "stale modes refused: %s", err.msg);
    tt_modes_free(md);
    tt_struct_free(st);
    return tap_done();
}
