/* The rolling part's body, written once for the scalar part (contact/parts.h: tb_rolling_viscous)
 * and both vector widths (engine/pairs_general.inc): the same operations in the same order on
 * every path, so the bits agree (tests/test_golden.c, tests/test_contact_parts.c). Not a header:
 * included inside a function body. The includer defines its arithmetic (VD, VM, MUL, ADD, SUB,
 * SQRT, MIN, NEG, GT, BLEND, MASKZ_DIV, zero, one) and the inputs
 *   rstar        R* = R_i R_j / (R_i + R_j) (R_i for a wall),
 *   dwx dwy dwz  the relative rotation w_i - w_j (w_i - W for a wall turning at W),
 *   nx ny nz     the unit normal from j (or the wall) to i,
 *   fn           the normal force, clamped (>= 0),
 *   RMU RGR      the pair's rolling friction mu_r and viscosity g_r;
 * and gets trx, try_, trz: the torque on i (on j: minus it).
 *
 * The model (contact.rolling_friction > 0; off by default): the rolling velocity
 * v_r = R* (w_i - w_j) x n (Wang et al. 2015, eq. 31; LAMMPS granular's), the "rolling force"
 * F_r = -min(g_r |v_r|, mu_r F_n) v_r / |v_r| and the torque R* n x F_r on i, -R* n x F_r on j:
 * a constant torque mu_r R* F_n against the rolling (Zhou et al. 1999's model A), regularised by a
 * viscosity below the limit as the paper's tangential dashpot regularises Coulomb's law. It is
 * LAMMPS's `rolling sds` in its sliding (plastic) regime, the one a rolling grain is in. */
const VD rvlx = MUL(rstar, SUB(MUL(dwy, nz), MUL(dwz, ny)));
const VD rvly = MUL(rstar, SUB(MUL(dwz, nx), MUL(dwx, nz)));
const VD rvlz = MUL(rstar, SUB(MUL(dwx, ny), MUL(dwy, nx)));
const VD rvl = SQRT(ADD(ADD(MUL(rvlx, rvlx), MUL(rvly, rvly)), MUL(rvlz, rvlz)));
const VD rcap = MUL(RMU, fn), rvisc = MUL(RGR, rvl);
const VM rmoving = GT(rvl, zero);
const VD rfov = MASKZ_DIV(rmoving, MIN(rvisc, rcap), BLEND(rmoving, one, rvl));
/* R* n x F_r = -R* (F_r / v_r) n x v_r */
const VD rk = MUL(NEG(rfov), rstar);
const VD trx = MUL(rk, SUB(MUL(ny, rvlz), MUL(nz, rvly)));
const VD try_ = MUL(rk, SUB(MUL(nz, rvlx), MUL(nx, rvlz)));
const VD trz = MUL(rk, SUB(MUL(nx, rvly), MUL(ny, rvlx)));
