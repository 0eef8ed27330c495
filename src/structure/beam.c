/* 3-D Euler-Bernoulli beam element: natural deformations (extension,
 * torsion, two bending planes) for the stiffness and for rigid constraints,
 * and a consistent mass with the chordwise cg offset and the section's
 * inertia about the elastic axis. Cubic Hermite bending, linear extension
 * and torsion: the same functions interpolate mode shapes. */
#include <math.h>
#include <string.h>
#include "structure_priv.h"

void tt_beam_natural(const tt_beam *bm, double B[6][12], int type[6], double D[6][6])
{
    double h = bm->L / bm->ne;
    memset(B, 0, 6 * sizeof B[0]);
    memset(D, 0, 6 * sizeof D[0]);
    B[0][0] = -1; B[0][6] = 1;                   /* extension u1b - u1a */
    B[1][3] = -1; B[1][9] = 1;                   /* twist r1b - r1a */
    /* Chordwise plane: end slopes v' = r3 relative to the chord line. */
    B[2][5] = 1;  B[2][1] = 1 / h; B[2][7] = -1 / h;
    B[3][11] = 1; B[3][1] = 1 / h; B[3][7] = -1 / h;
    /* Flap plane: w' = -r2. */
    B[4][4] = -1;  B[4][2] = 1 / h; B[4][8] = -1 / h;
    B[5][10] = -1; B[5][2] = 1 / h; B[5][8] = -1 / h;
    type[0] = TT_DEF_AXIAL; type[1] = TT_DEF_TORSION;
    type[2] = type[3] = TT_DEF_CHORD;
    type[4] = type[5] = TT_DEF_FLAP;
    D[0][0] = bm->EA / h;
    D[1][1] = bm->GJ / h;
    /* Slope-deflection: end moments EI/h (4 phi_a + 2 phi_b). */
    D[2][2] = D[3][3] = 4 * bm->EIc / h; D[2][3] = D[3][2] = 2 * bm->EIc / h;
    D[4][4] = D[5][5] = 4 * bm->EIf / h; D[4][5] = D[5][4] = 2 * bm->EIf / h;
}

void tt_beam_rot12(const tt_beam *bm, double R[12][12])
{
    memset(R, 0, 12 * sizeof R[0]);
    for (int blk = 0; blk < 4; blk++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) R[3 * blk + i][3 * blk + j] = bm->e[i][j];
}

/* Section interpolation N (6 x 12, local): rows u1 u2 u3 r1 r2 r3. */
static void shape(double h, double xi, double N[6][12])
{
    double x2 = xi * xi, x3 = x2 * xi;
    double H1 = 1 - 3 * x2 + 2 * x3, H2 = xi - 2 * x2 + x3, H3 = 3 * x2 - 2 * x3, H4 = -x2 + x3;
    double D1 = -6 * xi + 6 * x2, D2 = 1 - 4 * xi + 3 * x2, D3 = 6 * xi - 6 * x2, D4 = -2 * xi + 3 * x2;
    memset(N, 0, 6 * sizeof N[0]);
    N[0][0] = 1 - xi; N[0][6] = xi;
    N[1][1] = H1; N[1][5] = h * H2; N[1][7] = H3; N[1][11] = h * H4;
    N[2][2] = H1; N[2][4] = -h * H2; N[2][8] = H3; N[2][10] = -h * H4;
    N[3][3] = 1 - xi; N[3][9] = xi;
    N[4][2] = -D1 / h; N[4][4] = D2; N[4][8] = -D3 / h; N[4][10] = D4;
    N[5][1] = D1 / h; N[5][5] = D2; N[5][7] = D3 / h; N[5][11] = D4;
}

void tt_beam_element(const tt_beam *bm, double K[12][12], double M[12][12])
{
    double B[6][12], D[6][6], R[12][12], Kl[12][12], Ml[12][12], T[12][12];
    int type[6];
    double h = bm->L / bm->ne;
    tt_beam_natural(bm, B, type, D);
    memset(Kl, 0, sizeof Kl);
    for (int r = 0; r < 6; r++)
        for (int s = 0; s < 6; s++) {
            if (D[r][s] == 0 || isinf(D[r][s])) continue;
            for (int a = 0; a < 12; a++) {
                if (B[r][a] == 0) continue;
                for (int b = 0; b < 12; b++) Kl[a][b] += B[r][a] * D[r][s] * B[s][b];
            }
        }
    /* Section mass (local): translations m, rotations J = I(e1 e1 + e3 e3)
     * for a thin plate in the e1-e2 plane, coupling m cg [u1 r3: -1, u3 r1: +1]
     * from u . (theta x cg e2). */
    double Ms[6][6] = { { 0 } };
    double mc = bm->m * bm->cg;
    Ms[0][0] = Ms[1][1] = Ms[2][2] = bm->m;
    Ms[3][3] = Ms[5][5] = bm->inertia;
    Ms[0][5] = Ms[5][0] = -mc;
    Ms[2][3] = Ms[3][2] = mc;
    static const double gx[4] = { 0.0694318442029737, 0.3300094782075719,
                                  0.6699905217924281, 0.9305681557970263 };
    static const double gw[4] = { 0.1739274225687269, 0.3260725774312731,
                                  0.3260725774312731, 0.1739274225687269 };
    memset(Ml, 0, sizeof Ml);
    for (int g = 0; g < 4; g++) {
        double N[6][12], MN[6][12];
        shape(h, gx[g], N);
        for (int r = 0; r < 6; r++)
            for (int a = 0; a < 12; a++) {
                double s = 0;
                for (int k = 0; k < 6; k++) s += Ms[r][k] * N[k][a];
                MN[r][a] = s;
            }
        for (int a = 0; a < 12; a++)
            for (int b = 0; b < 12; b++) {
                double s = 0;
                for (int r = 0; r < 6; r++) s += N[r][a] * MN[r][b];
                Ml[a][b] += gw[g] * h * s;
            }
    }
    tt_beam_rot12(bm, R);
    /* Global = R^T A R. */
    for (int pass = 0; pass < 2; pass++) {
        double (*A)[12] = pass ? Ml : Kl, (*G)[12] = pass ? M : K;
        for (int a = 0; a < 12; a++)
            for (int b = 0; b < 12; b++) {
                double s = 0;
                for (int k = 0; k < 12; k++) s += A[a][k] * R[k][b];
                T[a][b] = s;
            }
        for (int a = 0; a < 12; a++)
            for (int b = 0; b < 12; b++) {
                double s = 0;
                for (int k = 0; k < 12; k++) s += R[k][a] * T[k][b];
                G[a][b] = s;
            }
    }
}

void tt_beam_section(const tt_beam *bm, const double q[12], double xi, double u[3],
                     double th[3])
{
    double ql[12], N[6][12], s[6];
    for (int blk = 0; blk < 4; blk++)
        for (int i = 0; i < 3; i++)
            ql[3 * blk + i] = tt_v3_dot(bm->e[i], q + 3 * blk);
    shape(bm->L / bm->ne, xi, N);
    for (int r = 0; r < 6; r++) {
        double v = 0;
        for (int a = 0; a < 12; a++) v += N[r][a] * ql[a];
        s[r] = v;
    }
    for (int k = 0; k < 3; k++) {
        u[k] = s[0] * bm->e[0][k] + s[1] * bm->e[1][k] + s[2] * bm->e[2][k];
        th[k] = s[3] * bm->e[0][k] + s[4] * bm->e[1][k] + s[5] * bm->e[2][k];
    }
}
