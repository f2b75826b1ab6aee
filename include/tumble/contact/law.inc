/* The body of a composed law (contact/parts.h), written once for the scalar composition
 * (tb_law_compose) and both vector widths (engine/pairs_general.inc): the same IEEE operations in
 * the same order on every path, which is what keeps one set of golden sums for every build
 * (tests/test_golden.c) and the engine's pairs equal to the scalar law bit for bit
 * (tests/test_contact_parts.c). Not a header: included inside a function or loop body.
 *
 * The includer defines its arithmetic: VD (a value: double, or a vector of them), VM (a
 * condition), zero, one, vdt (dt), MUL ADD SUB DIV SQRT MAX MIN NEG, GT NEQ MAND, BLEND(k, a, b)
 * (k ? b : a), MASKZ_DIV(k, a, b) (k ? a / b : 0); the parts, HERTZ (the Hertz normal part, else
 * the linear one) and SPRING (the tangential spring: Mindlin's with HERTZ, else the constant one;
 * else the paper's dashpot), constants of the inlined copy; and the inputs
 *   nx ny nz delta    the unit normal from j to i and the overlap,
 *   vrx vry vrz       v_i - v_j and cwx cwy cwz R_i w_i + R_j w_j at the predicted velocities,
 *   CK CKH CGN CCH CMU CGT CKT CKTH CGTS CGTH   the pair's coefficients (tb_law_coef's),
 *   LAW_SPRING_INPUTS a declaration of hx hy hz (the spring's displacement) and urx ury urz,
 *                     uwx uwy uwz (the same velocities at the half step), read only with SPRING.
 * It declares fn (the normal force, clamped at 0), ftx fty ftz (the tangential force on i),
 * tx ty tz (F_t x n: the torque on i is R_i t, on j R_j t) and ox oy oz (the spring's new
 * displacement; zero without a spring), and the kinematics sd = sqrt(delta), qd = sqrt(sd), vn.
 *
 * The parts:
 *   normal, linear: F_n = k delta - gamma_n vn    (LAMMPS granular: hooke k gamma_n, damping
 *                   velocity)
 *   normal, hertz:  F_n = kh sqrt(d) d - ch d^(1/4) vn  (hertz/material E e nu, damping ~ Tsuji's;
 *                   ch from the dimensionless impact so that the rebound is e exactly, laws.c)
 *   tangential, dashpot: F_t = -min(g_t |vs|, mu F_n) vs / |vs|  (the paper's; LAMMPS
 *                   linear_nohistory; no history)
 *   tangential, spring: Cundall-Strack, F_t = -kt xi - gts vs (linear_history kt gts/gamma_n mu;
 *                   3 doubles); Mindlin's with kt = kth sqrt(d), damping gth d^(1/4) (mindlin NULL
 *                   x mu). The displacement is first turned into the current tangent plane at its
 *                   length, then incremented by dt u_t, and set onto the Coulomb limit when it
 *                   slides (xi = -(F_t + g vs) / kt).
 * vs is the contact point's tangential relative velocity (v_i - v_j - (R_i w_i + R_j w_j) x n, its
 * normal part vn removed), u the same at the half step (the drift's: the spring's increment). */
const VD sd = SQRT(delta); /* dead vector lanes: NaN, unused */
const VD qd = SQRT(sd);
const VD sx = SUB(vrx, SUB(MUL(cwy, nz), MUL(cwz, ny)));
const VD sy = SUB(vry, SUB(MUL(cwz, nx), MUL(cwx, nz)));
const VD sz = SUB(vrz, SUB(MUL(cwx, ny), MUL(cwy, nx)));
const VD vn = ADD(ADD(MUL(sx, nx), MUL(sy, ny)), MUL(sz, nz));
const VD vsx = SUB(sx, MUL(vn, nx)), vsy = SUB(sy, MUL(vn, ny)), vsz = SUB(sz, MUL(vn, nz));
/* the normal part, clamped: max(a, 0) is a > 0 ? a : 0 (0 for a NaN or -0) */
const VD fn = HERTZ ? MAX(SUB(MUL(MUL(CKH, sd), delta), MUL(MUL(CCH, qd), vn)), zero)
                    : MAX(SUB(MUL(CK, delta), MUL(CGN, vn)), zero);
const VD cap = MUL(CMU, fn);
VD ftx, fty, ftz, ox = zero, oy = zero, oz = zero;
if (!SPRING) { /* the dashpot */
  const VD vs = SQRT(ADD(ADD(MUL(vsx, vsx), MUL(vsy, vsy)), MUL(vsz, vsz)));
  const VD visc = MUL(CGT, vs);
  const VM moving = GT(vs, zero);
  const VD fovs = MASKZ_DIV(moving, MIN(visc, cap), BLEND(moving, one, vs));
  ftx = MUL(NEG(fovs), vsx), fty = MUL(NEG(fovs), vsy), ftz = MUL(NEG(fovs), vsz);
} else { /* the spring: Mindlin's with Hertz, else the constant one */
  LAW_SPRING_INPUTS
  const VD kt = HERTZ ? MUL(CKTH, sd) : CKT;
  const VD gt = HERTZ ? MUL(CGTH, qd) : CGTS;
  const VD xn = ADD(ADD(MUL(hx, nx), MUL(hy, ny)), MUL(hz, nz));
  const VD old2 = ADD(ADD(MUL(hx, hx), MUL(hy, hy)), MUL(hz, hz));
  VD ex = SUB(hx, MUL(xn, nx)), ey = SUB(hy, MUL(xn, ny)), ez = SUB(hz, MUL(xn, nz));
  const VD new2 = ADD(ADD(MUL(ex, ex), MUL(ey, ey)), MUL(ez, ez));
  const VM turn = MAND(GT(new2, zero), NEQ(new2, old2));
  const VD r = BLEND(turn, one, SQRT(DIV(old2, BLEND(GT(new2, zero), one, new2))));
  ex = MUL(ex, r), ey = MUL(ey, r), ez = MUL(ez, r);
  const VD ux = SUB(urx, SUB(MUL(uwy, nz), MUL(uwz, ny)));
  const VD uy = SUB(ury, SUB(MUL(uwz, nx), MUL(uwx, nz)));
  const VD uz = SUB(urz, SUB(MUL(uwx, ny), MUL(uwy, nx)));
  const VD un = ADD(ADD(MUL(ux, nx), MUL(uy, ny)), MUL(uz, nz));
  ex = ADD(ex, MUL(vdt, SUB(ux, MUL(un, nx))));
  ey = ADD(ey, MUL(vdt, SUB(uy, MUL(un, ny))));
  ez = ADD(ez, MUL(vdt, SUB(uz, MUL(un, nz))));
  const VD nkt = NEG(kt);
  ftx = SUB(MUL(nkt, ex), MUL(gt, vsx));
  fty = SUB(MUL(nkt, ey), MUL(gt, vsy));
  ftz = SUB(MUL(nkt, ez), MUL(gt, vsz));
  const VD f2 = ADD(ADD(MUL(ftx, ftx), MUL(fty, fty)), MUL(ftz, ftz));
  const VD c2 = MUL(cap, cap);
  const VM slide = GT(f2, c2);
  const VD qq = BLEND(slide, one, DIV(cap, SQRT(BLEND(slide, one, f2))));
  ftx = MUL(ftx, qq), fty = MUL(fty, qq), ftz = MUL(ftz, qq);
  const VM pos = GT(kt, zero);
  const VD ik = MASKZ_DIV(pos, one, BLEND(pos, one, kt));
  ox = BLEND(slide, ex, MUL(NEG(ADD(ftx, MUL(gt, vsx))), ik));
  oy = BLEND(slide, ey, MUL(NEG(ADD(fty, MUL(gt, vsy))), ik));
  oz = BLEND(slide, ez, MUL(NEG(ADD(ftz, MUL(gt, vsz))), ik));
}
const VD tx = SUB(MUL(fty, nz), MUL(ftz, ny));
const VD ty = SUB(MUL(ftz, nx), MUL(ftx, nz));
const VD tz = SUB(MUL(ftx, ny), MUL(fty, nx));
